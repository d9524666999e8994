#include "recorder/replay.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "recorder/codec.hpp"
#include "recorder/topic_table.hpp"

namespace tp::recorder {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

bool is_command_topic(const std::string& topic, const std::string& recorded_qos_class) {
  auto commanding = [](const std::string& qos) {
    return qos == bus::qos::kCommands || qos == bus::qos::kMission;
  };
  for (const auto& t : trackpilot_topics()) {
    if (t.name == topic) return commanding(t.qos_class) || commanding(recorded_qos_class);
  }
  return commanding(recorded_qos_class);
}

TopicSelection select_replay_topics(
    const std::vector<std::pair<std::string, std::string>>& recorded,
    const std::vector<std::string>& requested, bool include_commands) {
  std::set<std::string> wanted(requested.begin(), requested.end());
  for (const auto& name : wanted) {
    bool found = false;
    for (const auto& [n, qos] : recorded) {
      if (n != name) continue;
      found = true;
      if (!include_commands && is_command_topic(n, qos))
        throw std::invalid_argument(
            "topic '" + name + "' commands the vehicle; replaying it needs --include-commands");
    }
    if (!found) throw std::invalid_argument("topic '" + name + "' was not recorded");
  }
  TopicSelection out;
  for (const auto& [name, qos] : recorded) {
    if (!wanted.empty() && !wanted.count(name)) continue;
    (include_commands || !is_command_topic(name, qos) ? out.replay : out.skipped).push_back(name);
  }
  return out;
}

std::string check_replay_domain(const std::optional<int>& domain, bool allow_production) {
  if (!domain) {
    return "--domain is required: name the DDS domain to replay onto (never the vehicle's "
           "production domain " +
           std::to_string(kProductionDomain) + " without --allow-production-domain)";
  }
  if (*domain == kProductionDomain && !allow_production) {
    return "domain " + std::to_string(kProductionDomain) +
           " is the production domain of the vehicle and station (deploy/hosts/*/host.env); "
           "replaying onto it would feed recorded data to a live vehicle. Use another domain, or "
           "--allow-production-domain if the vehicle is not there";
  }
  return "";
}

void ReplayOptions::validate() const {
  if (!(rate > 0 && rate <= 1000)) {
    std::ostringstream o;
    o << "--rate must be in (0, 1000], not " << rate;
    throw std::invalid_argument(o.str());
  }
  if (!(wait_timeout_s > 0 && std::isfinite(wait_timeout_s)))
    throw std::invalid_argument("--wait-timeout must be > 0 s");
  if (!(start_delay_s >= 0 && std::isfinite(start_delay_s)))
    throw std::invalid_argument("--start-delay must be >= 0 s");
  if (!(progress_period_s > 0)) throw std::invalid_argument("progress period must be > 0 s");
}

// A DataWriter that publishes recorded samples as they are. tp::bus::Writer::publish stamps
// vehicle id, sequence and time itself, which a lossless replay must not do; so the replay
// makes its own writers on the bus's participant, from the same XML QoS profiles.
class Replayer::Republisher {
 public:
  virtual ~Republisher() = default;
  /// Decodes `data` and writes it; false when it does not decode or DDS refuses it.
  virtual bool publish(const std::vector<std::uint8_t>& data) = 0;
  virtual int matched() const = 0;
  /// Waits (up to `timeout`) until reliable readers acknowledged everything written.
  virtual void wait_acknowledged(std::chrono::milliseconds timeout) = 0;
  const std::string& topic() const { return topic_; }

 protected:
  std::string topic_;
};

namespace {

template <class T>
class TypedRepublisher final : public Replayer::Republisher {
 public:
  TypedRepublisher(dds::DomainParticipant* p, dds::Publisher* pub, const TopicInfo& t)
      : participant_(p), publisher_(pub) {
    topic_ = t.name;
    dds::TypeSupport ts(new typename bus::TypeSupportOf<T>::type());
    const std::string type = ts.get_type_name();
    if (p->find_type(type).empty() && ts.register_type(p) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register type " + type);
    if (auto* d = p->lookup_topicdescription(t.name)) {
      dds_topic_ = dynamic_cast<dds::Topic*>(d);
      if (!dds_topic_ || d->get_type_name() != type)
        throw std::runtime_error("topic " + t.name + " exists with another type");
    } else {
      dds_topic_ = p->create_topic(t.name, type, dds::TOPIC_QOS_DEFAULT);
      own_topic_ = true;
    }
    if (!dds_topic_) throw std::runtime_error("cannot create topic " + t.name);
    listener_.owner = this;
    // The topic's own QoS too (a command authority topic is EXCLUSIVE, or nothing would match
    // it), with the lowest strength: a replay never outranks a live controller.
    dds::DataWriterQos q;
    if (pub->get_datawriter_qos_from_profile(t.qos_class + ".writer", q) !=
        ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no DDS profile " + t.qos_class + ".writer for " + t.name);
    bus::apply_topic_qos(t.name, q);
    writer_ =
        pub->create_datawriter(dds_topic_, q, &listener_, dds::StatusMask::publication_matched());
    if (!writer_)
      throw std::runtime_error("cannot create writer for " + t.name + " (profile " + t.qos_class +
                               ".writer)");
  }
  ~TypedRepublisher() override {
    if (writer_) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
    }
    if (own_topic_) participant_->delete_topic(dds_topic_);
  }
  bool publish(const std::vector<std::uint8_t>& data) override {
    try {
      codec_.decode(data, sample_);
    } catch (const BagError&) {
      return false;
    }
    return writer_->write(&sample_);
  }
  int matched() const override { return matched_.load(); }
  void wait_acknowledged(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
        static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1000000)));
  }

 private:
  struct Listener : dds::DataWriterListener {
    TypedRepublisher* owner = nullptr;
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
      owner->matched_.store(s.current_count);
    }
  };
  dds::DomainParticipant* participant_;
  dds::Publisher* publisher_;
  dds::Topic* dds_topic_ = nullptr;
  bool own_topic_ = false;
  Codec<T> codec_;
  T sample_;
  std::atomic<int> matched_{0};
  Listener listener_;
  dds::DataWriter* writer_ = nullptr;
};

/// Sleeps until `t` in short slices; false when stopped first.
bool sleep_until(Clock::time_point t, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    const auto now = Clock::now();
    if (now >= t) return true;
    std::this_thread::sleep_for(std::min<Clock::duration>(t - now, std::chrono::milliseconds(50)));
  }
  return false;
}

}  // namespace

Replayer::Replayer(bus::Bus& bus, const BagReader& bag, const ReplayOptions& options,
                   std::ostream& log)
    : bag_(bag), opt_(options), log_(log) {
  opt_.validate();
  std::set<std::string> wanted(opt_.topics.begin(), opt_.topics.end());
  for (const auto& name : wanted) {
    if (!bag_.topic(name)) throw BagError("topic '" + name + "' is not in " + bag_.path());
  }
  std::vector<std::pair<std::string, std::string>> recorded;
  for (const auto& t : bag_.topics()) recorded.emplace_back(t.name, t.qos_class);
  TopicSelection sel;
  try {
    sel = select_replay_topics(recorded, opt_.topics, opt_.include_commands);
  } catch (const std::invalid_argument& e) {
    throw BagError(e.what());
  }
  for (const auto& name : sel.skipped) {
    log_ << "replay: skipping " << name
         << ": it commands the vehicle (replay it with --include-commands)\n";
  }
  wanted = std::set<std::string>(sel.replay.begin(), sel.replay.end());
  for (const auto& name : opt_.wait_for) {
    if (!bag_.topic(name))
      throw BagError("--wait-for topic '" + name + "' is not in " + bag_.path());
  }
  // The Bus owns the participant; the replay adds a publisher of its own to it.
  participant_ = dds::DomainParticipantFactory::get_instance()->lookup_participant(bus.domain_id());
  if (!participant_) throw std::runtime_error("no DDS participant on the replay domain");
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  if (!publisher_) throw std::runtime_error("cannot create a DDS publisher for the replay");
  for (const auto& t : bag_.topics()) {
    if (!wanted.count(t.name)) continue;
    const bool known = visit_type(t.type, [&](auto* tag) {
      using T = std::remove_pointer_t<decltype(tag)>;
      pubs_[t.id] = std::make_unique<TypedRepublisher<T>>(participant_, publisher_, t);
    });
    if (!known) log_ << "replay: skipping " << t.name << ": unknown type " << t.type << "\n";
  }
}

Replayer::~Replayer() {
  pubs_.clear();
  if (publisher_) participant_->delete_publisher(publisher_);
}

bool Replayer::wait_readers(const std::atomic<bool>& stop) {
  if (opt_.wait_for.empty()) {
    return sleep_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(opt_.start_delay_s)),
                       stop);
  }
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(opt_.wait_timeout_s));
  for (const auto& name : opt_.wait_for) {
    const Republisher* p = nullptr;
    for (const auto& [id, pub] : pubs_) {
      if (pub->topic() == name) p = pub.get();
    }
    if (!p) continue;  // not selected by --topics or unknown type: nothing to wait for
    while (p->matched() < 1) {
      if (stop.load()) return false;
      if (Clock::now() >= until) {
        log_ << "replay: no reader of " << name << " after " << opt_.wait_timeout_s << " s\n";
        waited_ok_ = false;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return true;
}

ReplayResult Replayer::run(const std::atomic<bool>& stop) {
  ReplayResult res;
  if (!wait_readers(stop)) {
    res.stopped = stop.load();
    return res;
  }
  std::vector<std::int64_t> ids;
  for (const auto& [id, pub] : pubs_) ids.push_back(id);
  if (ids.empty()) return res;
  std::int64_t total = 0;
  for (const auto& [id, c] : bag_.counts()) {
    if (pubs_.count(id)) total += c.messages;
  }
  if (total == 0) {
    log_ << "replay: no messages to replay\n";
    return res;
  }
  std::set<std::int64_t> warned;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(opt_.progress_period_s));
  do {
    ++res.passes;
    std::int64_t first_ns = 0, done = 0;
    Clock::time_point wall0, next_progress;
    bool first = true;
    bag_.for_each(
        [&](const Message& m) {
          if (first) {
            first_ns = m.recv_ns;
            wall0 = Clock::now();
            next_progress = wall0 + period;
            first = false;
          }
          const double dt_s = (m.recv_ns - first_ns) * 1e-9 / opt_.rate;
          const auto at = wall0 + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(dt_s));
          if (!sleep_until(at, stop)) return false;
          auto& pub = *pubs_.at(m.topic_id);
          if (pub.publish(m.data)) {
            ++res.published;
          } else {
            ++res.failed;
            if (warned.insert(m.topic_id).second)
              log_ << "replay: a recorded " << pub.topic()
                   << " sample does not decode or was refused; such samples are skipped\n";
          }
          ++done;
          if (Clock::now() >= next_progress) {
            log_ << "replay: pass " << res.passes << "  " << done << "/" << total << " msgs ("
                 << std::fixed << std::setprecision(0)
                 << 100.0 * done / std::max<std::int64_t>(total, 1) << " %), run time "
                 << std::setprecision(1) << (m.recv_ns - first_ns) * 1e-9 << " s" << std::endl;
            next_progress += period;
          }
          return true;
        },
        ids);
  } while (opt_.loop && !stop.load());
  res.stopped = stop.load();
  // Reliable readers get what was written before the writers go away.
  for (auto& [id, pub] : pubs_) pub->wait_acknowledged(std::chrono::milliseconds(1000));
  return res;
}

}  // namespace tp::recorder
