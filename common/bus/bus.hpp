// tp::bus — the only code that uses Fast DDS directly (besides the generated types).
//
// A Bus is one DomainParticipant created from the XML profile file; it hands out typed Writers
// and Readers whose QoS come from the profile's per-class data_writer/data_reader profiles.
// Lifetime: every Writer, Reader and BusClock must be destroyed before the Bus that made it
// (declare the Bus first); each deletes its own DDS entity.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bus/topics.hpp"
#include "bus/types.hpp"
#include "time/clock.hpp"

namespace tp::bus {

namespace dds = eprosima::fastdds::dds;

struct BusError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// DDS Security of a participant (README, "DDS Security"). A profile that sets the participant
/// property tp.security=required (deploy/dds/vehicle.xml, surface.xml) refuses to run without it
/// unless `insecure` is set; the simulation profile runs plain unless a keystore is given.
struct SecurityOptions {
  /// Keystore folder (security/keystore.hpp; enclaves/HOST/NAME). Empty: the TP_KEYSTORE
  /// environment variable, else the profile's tp.security.keystore property, if any.
  std::string keystore;
  /// The enclave, HOST/NAME. Empty: <host>/<BusOptions::name>, the host from the TP_HOST
  /// environment variable, else the profile's tp.security.host property.
  std::string identity;
  /// Run without DDS Security although the profile requires it: Health warns all the time.
  /// The environment variable TP_INSECURE=1 (host.env) does the same.
  bool insecure = false;
};

/// What a Bus runs as: shown in every Health sample.
struct SecurityStatus {
  bool secured = false;
  std::string identity;          ///< HOST/NAME, or empty when not secured
  std::string subject;           ///< the certificate's subject
  std::int64_t not_after_s = 0;  ///< end of the certificate's validity [s since epoch, UTC]
  /// Non-empty when running without the security the profile asks for (--insecure).
  std::string warning;
};

/// Thrown for a security set-up the operator must fix (no keystore, a missing or broken
/// enclave): a service exits with code 2 for it, as for any configuration error.
struct SecurityConfigError : BusError {
  using BusError::BusError;
};

/// What DDS Security refused in this process, for Health and the log: participants whose
/// handshake failed (with the identity they claim and Fast DDS's reason) and permission errors.
/// Filled from the participant's authentication callback and Fast DDS's SECURITY log
/// (a Log consumer the first secured Bus installs).
class SecurityEvents {
 public:
  static SecurityEvents& instance();
  /// Records an event (printed to stderr once per distinct text).
  void add(const std::string& text);
  /// Events after `seen` (updated); the newest last.
  std::vector<std::string> since(std::uint64_t& seen);
  /// The latest reason Fast DDS's security plugins logged ("certificate has expired", ...).
  std::string last_reason();
  void note_reason(const std::string& reason);
  std::uint64_t count();
  /// The program name printed before each event (the first Bus sets it).
  void set_program(const std::string& name);

 private:
  std::mutex m_;
  std::vector<std::string> events_;
  std::uint64_t total_ = 0;
  std::string reason_, program_ = "trackpilot";
  std::vector<std::string> printed_;
};

/// Resolves `options` against the participant QoS from the profile and, when secured, adds the
/// builtin plugins' properties (PKI-DH, Access-Permissions, AES-GCM-GMAC) for the enclave.
SecurityStatus configure_security(const SecurityOptions& options, const std::string& name,
                                  dds::DomainParticipantQos& pqos);

/// The participant listener of a secured Bus (handshake results into SecurityEvents); the first
/// call also routes Fast DDS's log through SecurityEvents.
std::unique_ptr<dds::DomainParticipantListener> make_security_listener(const std::string& program);

struct BusOptions {
  int domain_id = 0;
  std::string profile_file;  ///< DDS XML profile file; empty: the FASTRTPS_DEFAULT_PROFILES_FILE
  std::string participant_profile = "trackpilot";
  std::string vehicle_id = "tp1";
  std::string name = "trackpilot";  ///< participant name shown by monitoring tools
  /// Fast DDS statistics topics this participant publishes for monitoring tools (Fast DDS
  /// Monitor, tests/system_monitor): ';'-separated aliases such as
  /// "HISTORY_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC" or full names
  /// ("_fastdds_statistics_...") of fastdds/statistics/topic_names.hpp. Empty (the default): none
  /// from here. It is added to the participant property "fastdds.statistics"; the same switch
  /// without code: participant profile "trackpilot_statistics" of deploy/dds/trackpilot.xml
  /// (--participant-profile), or Fast DDS's own environment variable FASTDDS_STATISTICS.
  /// An unknown name is a BusError. Costs: one extra writer per topic, and their samples.
  std::string statistics;
  SecurityOptions security;
};

/// Wakes a waiting service loop when data arrives or time moves.
class Notifier {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lk(m_);
      ++gen_;
    }
    cv_.notify_all();
  }
  /// Wait until notified after `seen` (returns the new generation) or the timeout elapses.
  std::uint64_t wait(std::uint64_t seen, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait_for(lk, timeout, [&] { return gen_ != seen; });
    return gen_;
  }
  std::uint64_t generation() {
    std::lock_guard<std::mutex> lk(m_);
    return gen_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t gen_ = 0;
};

class Bus;

/// The topic's own QoS on top of its class profile: on a topic of `authority::owned`, EXCLUSIVE
/// ownership with `ownership_strength` and MANUAL_BY_TOPIC liveliness with authority::kLease_s
/// (topics.hpp); other topics are left as they are. For code that makes DDS endpoints itself
/// (tp-replay); Bus::writer and Bus::reader apply it already.
void apply_topic_qos(const std::string& topic_name, dds::DataWriterQos& qos,
                     int ownership_strength = authority::kDefaultStrength);
void apply_topic_qos(const std::string& topic_name, dds::DataReaderQos& qos);

/// Counts matched peers and lets a caller wait for them (tests wait on this, never on sleeps).
class MatchCounter {
 public:
  void set(int n) {
    {
      std::lock_guard<std::mutex> lk(m_);
      n_ = n;
    }
    cv_.notify_all();
  }
  int get() const {
    std::lock_guard<std::mutex> lk(m_);
    return n_;
  }
  bool wait_at_least(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(m_);
    return cv_.wait_for(lk, timeout, [&] { return n_ >= n; });
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  int n_ = 0;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// Deletes the DDS writer before its listener, so no callback reaches a freed listener.
  ~Writer() {
    if (writer_) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
    }
  }
  /// Publish `msg`, filling vehicle_id, the next seq and `stamp_ns` [ns, bus clock].
  bool publish(T& msg, time::Nanos stamp_ns) {
    msg.vehicle_id(vehicle_id_);
    msg.hdr().seq(++seq_);
    msg.hdr().stamp_ns(stamp_ns);
    return writer_->write(&msg);
  }
  int matched() const { return matches_->get(); }
  bool wait_matched(int n, std::chrono::milliseconds timeout) {
    return matches_->wait_at_least(n, timeout);
  }

 private:
  friend class Bus;
  struct Listener : dds::DataWriterListener {
    std::shared_ptr<MatchCounter> m;
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
      m->set(s.current_count);
    }
  };
  dds::DataWriter* writer_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  std::string vehicle_id_;
  std::uint32_t seq_ = 0;
  std::shared_ptr<MatchCounter> matches_ = std::make_shared<MatchCounter>();
  std::unique_ptr<Listener> listener_;
};

/// A typed reader. Samples are taken by the owner's loop (take()), so node logic runs on one
/// thread; the listener only counts, optionally calls a hook, and wakes the loop.
template <class T>
class Reader {
 public:
  Reader() = default;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  /// Deletes the DDS reader before its listener, so no callback reaches a freed listener.
  ~Reader() {
    if (reader_) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }
  /// All samples received since the last take(), oldest first.
  std::vector<T> take() {
    std::vector<T> out;
    T sample;
    dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
    }
    if (!out.empty()) {
      last_ = out.back();
    }
    return out;
  }
  /// The newest sample seen by take() so far, if any.
  const std::optional<T>& last() const { return last_; }
  int matched() const { return matches_->get(); }
  bool wait_matched(int n, std::chrono::milliseconds timeout) {
    return matches_->wait_at_least(n, timeout);
  }
  dds::DataReader* raw() { return reader_; }

 private:
  friend class Bus;
  struct Listener : dds::DataReaderListener {
    std::shared_ptr<MatchCounter> m;
    Notifier* notifier = nullptr;
    std::function<void(dds::DataReader*)> hook;
    void on_data_available(dds::DataReader* r) override {
      if (hook) hook(r);
      if (notifier) notifier->notify();
    }
    void on_subscription_matched(dds::DataReader*,
                                 const dds::SubscriptionMatchedStatus& s) override {
      m->set(s.current_count);
    }
  };
  dds::DataReader* reader_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::optional<T> last_;
  std::shared_ptr<MatchCounter> matches_ = std::make_shared<MatchCounter>();
  std::unique_ptr<Listener> listener_;
};

class Bus {
 public:
  explicit Bus(const BusOptions& options);
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  const std::string& vehicle_id() const { return options_.vehicle_id; }
  int domain_id() const { return options_.domain_id; }
  const SecurityStatus& security() const { return security_; }
  Notifier& notifier() { return notifier_; }

  /// `ownership_strength`: on a topic with one command authority (authority::owned), the
  /// strongest live writer is the one readers hear; ignored on other topics.
  template <class T>
  std::unique_ptr<Writer<T>> writer(const std::string& topic_name, const std::string& qos_class,
                                    int ownership_strength = authority::kDefaultStrength) {
    auto w = std::make_unique<Writer<T>>();
    w->vehicle_id_ = options_.vehicle_id;
    w->publisher_ = publisher_;
    w->listener_ = std::make_unique<typename Writer<T>::Listener>();
    w->listener_->m = w->matches_;
    w->writer_ = create_writer(topic(topic_name, &make_type_support<T>), topic_name, qos_class,
                               ownership_strength, w->listener_.get());
    return w;
  }

  /// `wake` (default true): arriving samples wake the service loop through notifier().
  template <class T>
  std::unique_ptr<Reader<T>> reader(const std::string& topic_name, const std::string& qos_class,
                                    bool wake = true,
                                    std::function<void(dds::DataReader*)> hook = {}) {
    auto r = std::make_unique<Reader<T>>();
    r->subscriber_ = subscriber_;
    r->listener_ = std::make_unique<typename Reader<T>::Listener>();
    r->listener_->m = r->matches_;
    r->listener_->notifier = wake ? &notifier_ : nullptr;
    r->listener_->hook = std::move(hook);
    r->reader_ = create_reader(topic(topic_name, &make_type_support<T>), topic_name, qos_class,
                               r->listener_.get());
    return r;
  }

 private:
  // The typed templates above stay thin: QoS, topics and endpoints are made here, out of line
  // (bus.cpp), so a service with a dozen topic types does not compile Fast DDS's QoS code once
  // per type.
  template <class T>
  static dds::TopicDataType* make_type_support() {
    return new typename TypeSupportOf<T>::type();
  }
  /// The topic `name`, created with the type `make()` supports on first use. Throws BusError.
  dds::Topic* topic(const std::string& name, dds::TopicDataType* (*make)());
  /// Throws BusError (naming the profile, and the permissions on a secured bus).
  dds::DataWriter* create_writer(dds::Topic* t, const std::string& topic_name,
                                 const std::string& qos_class, int ownership_strength,
                                 dds::DataWriterListener* listener);
  dds::DataReader* create_reader(dds::Topic* t, const std::string& topic_name,
                                 const std::string& qos_class, dds::DataReaderListener* listener);
  /// ": not permitted to IDENTITY?" on a secured bus (a refused endpoint is the usual cause).
  std::string not_permitted() const;

  BusOptions options_;
  SecurityStatus security_;
  std::unique_ptr<dds::DomainParticipantListener> participant_listener_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
  std::mutex m_;
  Notifier notifier_;
};

}  // namespace tp::bus
