// bench_bus_chain: one-way latency of the control chain over trackpilot's bus (tp::bus Bus /
// Writer / Reader, the QoS classes of deploy/dds/trackpilot.xml, the real message types) beside a
// bare Fast DDS chain of the same hops, types and reliabilities, measured in the same run with
// samples interleaved (one sample in flight at a time, the variant order alternating).
//
// Each hop is its own process, as in the real system:
//   source (the plant/driver side, this process) --YawRate--> fusion relay --NavState-->
//   guidance relay --GuidanceReference--> control relay --TrackSpeedCommand--> motor_io relay
//   --MotorDrive--> sink (this process again).
// Every relay forwards at once when data is available, so this measures the bus, not the
// services' periodic rates. tp relays wake their loop thread through the Bus notifier and take()
// there (as trackpilot services do); bare relays take and write inside on_data_available.
// Timestamps are CLOCK_MONOTONIC: hdr.stamp_ns is the sender's time just before write(); the
// sample id and the source stamp ride in payload fields.
//
// --secure adds a fourth chain, the tp one under DDS Security (a keystore made at start from
// deploy/security/deployment.yaml; each relay runs as the service of its hop, the source as
// motor_io and the sink as the plant, so every endpoint is one its permissions allow), measured
// in the same interleaved run. Every chain's time to connect (start of the relays to the first
// sample through all hops) is printed too.
//
//   bench_bus_chain [--samples N] [--gap-us U] [--secure] [--out FILE.md]
//   bench_bus_chain --secure-only   (connect the secured chain only, print the time; exit 1 when
//                                    it does not connect in 120 s, logs kept)
#include <fastrtps/config.h>
#include <CLI/CLI.hpp>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include "cli/cli.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>

#include "bench_common.hpp"
#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "security/documents.hpp"
#include "security/keystore.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
namespace msg = tp::msg;
using tp::bench::mono_ns;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

// ---- the chain ------------------------------------------------------------------------------

struct Hop {
  const char* name;   // what is sent
  const char* route;  // from -> to
  const char* topic;
  const char* qos;  // trackpilot QoS class
  bool reliable;    // as that class in trackpilot.xml
  int depth;        // KEEP_LAST depth of that class
};

constexpr int kHops = 5;
// The enclave each relay of the secured chain runs as (the service that reads hop k and writes
// hop k + 1), and those of the source (writes YawRate) and the sink (reads MotorDrive).
constexpr std::array<const char*, 4> kRelayIdentity{"vehicle/fusion", "vehicle/guidance",
                                                    "vehicle/control", "vehicle/motor_io"};
constexpr const char* kSourceIdentity = "vehicle/motor_io";
constexpr const char* kSinkIdentity = "vehicle/plant";
const std::array<Hop, kHops> kChain{{
    {"YawRate", "sensor -> fusion", tp::bus::topic::kYawRate, tp::bus::qos::kSensors, false, 100},
    {"NavState", "fusion -> guidance", tp::bus::topic::kNavState, tp::bus::qos::kState, false, 5},
    {"GuidanceReference", "guidance -> control", tp::bus::topic::kGuidanceReference,
     tp::bus::qos::kState, false, 5},
    {"TrackSpeedCommand", "control -> motor_io", tp::bus::topic::kTrackSpeedCommand,
     tp::bus::qos::kCommands, true, 5},
    {"MotorDrive", "motor_io -> driver", tp::bus::topic::kMotorDrive, tp::bus::qos::kCommands, true,
     5},
}};

// Sample id and source stamp carried in payload fields (doubles hold both exactly enough:
// integers below 2^53; CLOCK_MONOTONIC ns since boot).
struct Carry {
  double id;
  std::int64_t origin_ns;
};
Carry get(const msg::YawRate& m) {
  return {m.rate_rad_s(), m.hdr().stamp_ns()};
}
Carry get(const msg::NavState& m) {
  return {m.pose().x_m(), static_cast<std::int64_t>(m.pose().y_m())};
}
Carry get(const msg::GuidanceReference& m) {
  return {m.speed_m_s(), static_cast<std::int64_t>(m.heading_rad())};
}
Carry get(const msg::TrackSpeedCommand& m) {
  return {m.left_rad_s(), static_cast<std::int64_t>(m.right_rad_s())};
}
Carry get(const msg::MotorDrive& m) {
  return {m.left_rad_s(), static_cast<std::int64_t>(m.right_rad_s())};
}
void put(msg::NavState& m, const Carry& c) {
  m.pose().x_m(c.id);
  m.pose().y_m(static_cast<double>(c.origin_ns));
  m.valid(true);
}
void put(msg::GuidanceReference& m, const Carry& c) {
  m.speed_m_s(c.id);
  m.heading_rad(static_cast<double>(c.origin_ns));
  m.active(true);
}
void put(msg::TrackSpeedCommand& m, const Carry& c) {
  m.left_rad_s(c.id);
  m.right_rad_s(static_cast<double>(c.origin_ns));
  m.active(true);
}
void put(msg::MotorDrive& m, const Carry& c) {
  m.left_rad_s(c.id);
  m.right_rad_s(static_cast<double>(c.origin_ns));
  m.enable(true);
}

/// Serialized size [bytes, with the 4-byte encapsulation] of a sample of T.
template <class T>
std::uint32_t wire_size() {
  T m;
  m.vehicle_id(eprosima::fastrtps::fixed_string<32>("tp1"));
  typename tp::bus::TypeSupportOf<T>::type ts;
  return ts.getSerializedSizeProvider(&m)();
}

// One record per sample a process received: id, hop latency (receive - sender's stamp), latency
// from the source stamp, time inside the relay (receive -> next write).
struct Record {
  double id;
  std::int64_t hop_ns, e2e_ns, resid_ns;
};

void save(const std::string& path, const std::vector<Record>& rec) {
  std::ofstream f(path);
  for (const auto& r : rec)
    f << r.id << " " << r.hop_ns << " " << r.e2e_ns << " " << r.resid_ns << "\n";
}

std::vector<Record> load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("relay left no records in " + path + " (see its log)");
  std::vector<Record> out;
  Record r{};
  while (f >> r.id >> r.hop_ns >> r.e2e_ns >> r.resid_ns) out.push_back(r);
  return out;
}

// ---- bare Fast DDS ----------------------------------------------------------------------------

/// A participant with Fast DDS's built-in defaults (never the XML default profile), no listener.
struct BareParticipant {
  dds::DomainParticipant* p = nullptr;
  dds::Publisher* pub = nullptr;
  dds::Subscriber* sub = nullptr;
  explicit BareParticipant(int domain, const std::string& name) {
    dds::DomainParticipantQos q;  // library defaults: built-in transports (SHM + UDPv4)
    q.name(name);
    p = dds::DomainParticipantFactory::get_instance()->create_participant(domain, q, nullptr,
                                                                          dds::StatusMask::none());
    if (!p) throw std::runtime_error("bare: cannot create participant");
    pub = p->create_publisher(dds::PublisherQos());
    sub = p->create_subscriber(dds::SubscriberQos());
    if (!pub || !sub) throw std::runtime_error("bare: cannot create publisher/subscriber");
  }
  ~BareParticipant() {
    p->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
  template <class T>
  dds::Topic* topic(const Hop& h) {
    dds::TypeSupport ts(new typename tp::bus::TypeSupportOf<T>::type());
    if (p->find_type(ts.get_type_name()).empty()) ts.register_type(p);
    auto* t = p->create_topic(h.topic, ts.get_type_name(), dds::TopicQos());
    if (!t) throw std::runtime_error(std::string("bare: cannot create topic ") + h.topic);
    return t;
  }
  template <class T>
  dds::DataWriter* writer(const Hop& h) {
    dds::DataWriterQos q;
    q.reliability().kind =
        h.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = h.depth;
    auto* w = pub->create_datawriter(topic<T>(h), q, nullptr, dds::StatusMask::none());
    if (!w) throw std::runtime_error(std::string("bare: cannot create writer ") + h.topic);
    return w;
  }
  template <class T>
  dds::DataReader* reader(const Hop& h, dds::DataReaderListener* l) {
    dds::DataReaderQos q;
    q.reliability().kind =
        h.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = h.depth;
    auto* r = sub->create_datareader(topic<T>(h), q, l, dds::StatusMask::data_available());
    if (!r) throw std::runtime_error(std::string("bare: cannot create reader ") + h.topic);
    return r;
  }
};

template <class In, class Out>
struct BareRelayListener : dds::DataReaderListener {
  dds::DataWriter* w = nullptr;
  std::uint32_t seq = 0;
  std::vector<Record> rec;
  void on_data_available(dds::DataReader* r) override {
    In s;
    dds::SampleInfo info;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t t = mono_ns();
      const Carry c = get(s);
      Out o;
      o.vehicle_id(eprosima::fastrtps::fixed_string<32>("tp1"));
      o.hdr().seq(++seq);
      put(o, c);
      const std::int64_t ts = mono_ns();
      o.hdr().stamp_ns(ts);
      w->write(&o);
      rec.push_back({c.id, t - s.hdr().stamp_ns(), t - c.origin_ns, ts - t});
    }
  }
};

template <class In, class Out>
int bare_relay(int hop, int domain, const std::string& rec_file) {
  BareParticipant bp(domain, "bench_bare_relay" + std::to_string(hop));
  BareRelayListener<In, Out> l;
  l.w = bp.writer<Out>(kChain[hop + 1]);
  auto* r = bp.reader<In>(kChain[hop], &l);
  while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  r->set_listener(nullptr);
  bp.sub->delete_datareader(r);
  save(rec_file, l.rec);
  return 0;
}

// ---- trackpilot bus -----------------------------------------------------------------------------

/// `in_listener` false: the listener wakes the loop thread through the Bus notifier and the loop
/// take()s and publishes (as the services do). True: Reader::take() and Writer::publish() inside
/// the listener (the Reader hook), to separate the wrapper's cost from the thread hand-off.
/// `keystore` non-empty: secured, as the service of this hop.
tp::bus::BusOptions tp_options(int domain, const std::string& profile, const std::string& name,
                               const std::string& keystore, const std::string& identity) {
  tp::bus::BusOptions bo;
  bo.domain_id = domain;
  bo.profile_file = profile;
  bo.name = name;
  // Another participant profile of the file for every tp endpoint, relays included (their
  // environment is this one's): e.g. trackpilot_udp, UDP on loopback without shared memory.
  if (const char* p = std::getenv("TP_BENCH_PARTICIPANT_PROFILE"); p && *p)
    bo.participant_profile = p;
  if (!keystore.empty()) {
    bo.security.keystore = keystore;
    bo.security.identity = identity;
  }
  return bo;
}

template <class In, class Out>
int tp_relay(int hop, int domain, const std::string& profile, const std::string& rec_file,
             bool in_listener, const std::string& keystore) {
  tp::bus::Bus bus(tp_options(domain, profile, "bench_tp_relay" + std::to_string(hop), keystore,
                              kRelayIdentity[hop]));
  std::vector<Record> rec;
  {
    auto w = bus.writer<Out>(kChain[hop + 1].topic, kChain[hop + 1].qos);
    std::atomic<tp::bus::Reader<In>*> rp{nullptr};
    auto forward = [&](tp::bus::Reader<In>& r) {
      for (const auto& s : r.take()) {
        const std::int64_t t = mono_ns();
        const Carry c = get(s);
        Out o;
        put(o, c);
        const std::int64_t ts = mono_ns();
        w->publish(o, ts);
        rec.push_back({c.id, t - s.hdr().stamp_ns(), t - c.origin_ns, ts - t});
      }
    };
    std::function<void(dds::DataReader*)> hook;
    if (in_listener) {
      hook = [&](dds::DataReader*) {
        if (auto* r = rp.load()) forward(*r);
      };
    }
    auto r = bus.reader<In>(kChain[hop].topic, kChain[hop].qos, !in_listener, hook);
    rp = r.get();
    std::uint64_t seen = bus.notifier().generation();
    while (!g_stop.load()) {
      if (in_listener) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      seen = bus.notifier().wait(seen, std::chrono::milliseconds(100));
      forward(*r);
    }
    r.reset();  // no callback after this
  }
  save(rec_file, rec);
  return 0;
}

int relay_main(const std::string& variant, int hop, int domain, const std::string& profile,
               const std::string& rec_file, const std::string& keystore) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tp = variant != "bare", li = variant == "tp_listener";
  const std::string ks = variant == "tp_secure" ? keystore : "";
  switch (hop) {
    case 0:
      return tp ? tp_relay<msg::YawRate, msg::NavState>(hop, domain, profile, rec_file, li, ks)
                : bare_relay<msg::YawRate, msg::NavState>(hop, domain, rec_file);
    case 1:
      return tp ? tp_relay<msg::NavState, msg::GuidanceReference>(hop, domain, profile, rec_file,
                                                                  li, ks)
                : bare_relay<msg::NavState, msg::GuidanceReference>(hop, domain, rec_file);
    case 2:
      return tp ? tp_relay<msg::GuidanceReference, msg::TrackSpeedCommand>(hop, domain, profile,
                                                                           rec_file, li, ks)
                : bare_relay<msg::GuidanceReference, msg::TrackSpeedCommand>(hop, domain, rec_file);
    case 3:
      return tp ? tp_relay<msg::TrackSpeedCommand, msg::MotorDrive>(hop, domain, profile, rec_file,
                                                                    li, ks)
                : bare_relay<msg::TrackSpeedCommand, msg::MotorDrive>(hop, domain, rec_file);
    default:
      std::cerr << "bench_bus_chain: no relay for hop " << hop << "\n";
      return 2;
  }
}

// ---- the source/sink ----------------------------------------------------------------------------

/// Where the sink puts what arrived; the source waits on it.
struct Arrivals {
  std::mutex m;
  std::condition_variable cv;
  std::map<double, Record> got;
  void add(const Record& r) {
    {
      std::lock_guard<std::mutex> lk(m);
      got[r.id] = r;
    }
    cv.notify_all();
  }
  bool wait_for(double id, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(m);
    return cv.wait_for(lk, timeout, [&] { return got.count(id) > 0; });
  }
};

/// One variant's end points in this process: send a YawRate with id, receive its MotorDrive.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  virtual void send(double id) = 0;
  Arrivals arrivals;
};

class TpEndpoint final : public Endpoint {
 public:
  /// `in_listener`: the sink takes inside the listener (Reader hook), else on its own thread.
  /// `keystore` non-empty: secured, the source and the sink as two participants (motor_io and
  /// the plant), each with only what its permissions allow.
  TpEndpoint(int domain, const std::string& profile, bool in_listener,
             const std::string& keystore = "")
      : bus_(tp_options(domain, profile, "bench_tp_source", keystore, kSourceIdentity)) {
    if (!keystore.empty())
      sink_bus_ = std::make_unique<tp::bus::Bus>(
          tp_options(domain, profile, "bench_tp_sink", keystore, kSinkIdentity));
    tp::bus::Bus& sink_bus = sink_bus_ ? *sink_bus_ : bus_;
    w_ = bus_.writer<msg::YawRate>(kChain[0].topic, kChain[0].qos);
    std::function<void(dds::DataReader*)> hook;
    if (in_listener) {
      hook = [this](dds::DataReader*) {
        if (auto* r = rp_.load()) take(*r);
      };
    }
    r_ = sink_bus.reader<msg::MotorDrive>(kChain[4].topic, kChain[4].qos, !in_listener, hook);
    rp_ = r_.get();
    if (!in_listener) sink_ = std::thread([this] { sink(); });
  }
  ~TpEndpoint() override {
    stop_ = true;
    if (sink_.joinable()) sink_.join();
    r_.reset();
    w_.reset();
    sink_bus_.reset();
  }
  void send(double id) override {
    msg::YawRate y;
    y.rate_rad_s(id);
    w_->publish(y, mono_ns());
  }

 private:
  void take(tp::bus::Reader<msg::MotorDrive>& r) {
    for (const auto& s : r.take()) {
      const std::int64_t t = mono_ns();
      const Carry c = get(s);
      arrivals.add({c.id, t - s.hdr().stamp_ns(), t - c.origin_ns, 0});
    }
  }
  void sink() {
    auto& n = (sink_bus_ ? *sink_bus_ : bus_).notifier();
    std::uint64_t seen = n.generation();
    while (!stop_) {
      seen = n.wait(seen, std::chrono::milliseconds(50));
      take(*r_);
    }
  }
  tp::bus::Bus bus_;
  std::unique_ptr<tp::bus::Bus> sink_bus_;
  std::unique_ptr<tp::bus::Writer<msg::YawRate>> w_;
  std::unique_ptr<tp::bus::Reader<msg::MotorDrive>> r_;
  std::atomic<tp::bus::Reader<msg::MotorDrive>*> rp_{nullptr};
  std::atomic<bool> stop_{false};
  std::thread sink_;
};

class BareEndpoint final : public Endpoint, dds::DataReaderListener {
 public:
  explicit BareEndpoint(int domain) : bp_(domain, "bench_bare_source") {
    w_ = bp_.writer<msg::YawRate>(kChain[0]);
    r_ = bp_.reader<msg::MotorDrive>(kChain[4], this);
  }
  ~BareEndpoint() override {
    r_->set_listener(nullptr);
    bp_.sub->delete_datareader(r_);
  }
  void send(double id) override {
    msg::YawRate y;
    y.vehicle_id(eprosima::fastrtps::fixed_string<32>("tp1"));
    y.hdr().seq(++seq_);
    y.rate_rad_s(id);
    y.hdr().stamp_ns(mono_ns());
    w_->write(&y);
  }

 private:
  void on_data_available(dds::DataReader* r) override {
    msg::MotorDrive s;
    dds::SampleInfo info;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t t = mono_ns();
      const Carry c = get(s);
      arrivals.add({c.id, t - s.hdr().stamp_ns(), t - c.origin_ns, 0});
    }
  }
  BareParticipant bp_;
  dds::DataWriter* w_ = nullptr;
  dds::DataReader* r_ = nullptr;
  std::uint32_t seq_ = 0;
};

struct VariantResult {
  std::array<std::vector<double>, kHops> hop_us;  // per hop
  std::vector<double> e2e4_us, e2e5_us;           // source -> motor_io, source -> driver
  std::vector<double> resid_us;                   // summed time inside the 4 relays
  int lost = 0;
  double connect_s = -1;                    // relays started -> first sample through every hop
  double cpu_connect_s = 0, cpu_run_s = 0;  // the 4 relays' CPU: start -> connected, the run
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"control-chain latency: trackpilot bus vs bare Fast DDS, one process per hop"};
  int samples = 3000, warmup = 200, gap_us = 1000, domain_tp = 221, domain_bare = 222,
      domain_tpl = 223, domain_tps = 224;
  bool secure = false;
  std::string keystore;
  std::string out, profile = std::string(TP_SOURCE_DIR) + "/deploy/dds/trackpilot.xml";
  std::string relay_variant, rec_file;
  int relay_hop = -1;
  app.add_option("--samples", samples, "measured samples per variant")
      ->check(CLI::Range(10, 1000000));
  app.add_option("--warmup", warmup, "samples per variant sent first and not counted")
      ->check(CLI::Range(10, 100000));
  app.add_option("--gap-us", gap_us, "pause after each sample's round [us]")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--domain-tp", domain_tp, "DDS domain of the trackpilot chain")
      ->check(CLI::Range(1, 232));
  app.add_option("--domain-bare", domain_bare, "DDS domain of the bare chain")
      ->check(CLI::Range(1, 232));
  app.add_option("--domain-tp-listener", domain_tpl,
                 "DDS domain of the trackpilot chain that forwards inside the listener")
      ->check(CLI::Range(1, 232));
  app.add_option("--domain-tp-secure", domain_tps,
                 "DDS domain of the secured trackpilot chain (a simulation domain of "
                 "deploy/security/deployment.yaml)")
      ->check(CLI::Range(1, 232));
  app.add_flag("--secure", secure, "add the trackpilot chain under DDS Security");
  bool secure_only = false;
  app.add_flag("--secure-only", secure_only,
               "only the secured chain (to repeat its connection; TP_DDS_LOG=warning prints "
               "Fast DDS's warnings into the relays' logs)");
  app.add_option("--profile", profile, "trackpilot DDS profile")->check(CLI::ExistingFile);
  app.add_option("--out", out, "write a Markdown fragment with the table and settings");
  // Internal: the relay roles this program starts itself in.
  app.add_option("--relay-variant", relay_variant)->group("");
  app.add_option("--relay-hop", relay_hop)->group("");
  app.add_option("--relay-records", rec_file)->group("");
  app.add_option("--relay-keystore", keystore)->group("");
  TP_CLI_PARSE(app, argc, argv);
  const std::map<std::string, int> domains{{"tp", domain_tp},
                                           {"tp_listener", domain_tpl},
                                           {"bare", domain_bare},
                                           {"tp_secure", domain_tps}};
  if (std::set<int>{domain_tp, domain_tpl, domain_bare, domain_tps}.size() != 4) {
    std::cerr << "bench_bus_chain: the chains need different domains\n";
    return 2;
  }
  // The bare side must see Fast DDS's own defaults, not a profile file from the environment.
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (!relay_variant.empty()) {
    try {
      if (!domains.count(relay_variant)) throw std::runtime_error("unknown variant");
      return relay_main(relay_variant, relay_hop, domains.at(relay_variant), profile, rec_file,
                        keystore);
    } catch (const std::exception& e) {
      std::cerr << "bench_bus_chain relay " << relay_variant << "/" << relay_hop << ": " << e.what()
                << "\n";
      return 1;
    }
  }

  const std::string dir =
      std::filesystem::temp_directory_path().string() + "/tp-bench-bus-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  if (secure_only) secure = true;
  std::vector<std::string> variants{"tp", "tp_listener", "bare"};
  if (secure_only) variants.clear();
  if (secure) variants.push_back("tp_secure");
  const int nv = static_cast<int>(variants.size());
  const std::string load_before = tp::bench::loadavg();
  std::map<std::string, VariantResult> res;
  try {
    if (secure) {
      // A keystore of the project's deployment, valid from now (tp-keys init does the same).
      keystore = dir + "/keys";
      tp::security::Keystore ks(keystore);
      ks.init(tp::security::load_deployment(std::string(TP_SOURCE_DIR) +
                                            "/deploy/security/deployment.yaml"),
              std::time(nullptr));
    }
    const std::int64_t t_start = mono_ns();
    std::vector<std::unique_ptr<tp::bench::Child>> relays;
    for (const auto& v : variants)
      for (int k = 0; k < 4; ++k)
        relays.push_back(std::make_unique<tp::bench::Child>(
            "relay_" + v + "_" + std::to_string(k),
            std::vector<std::string>{
                tp::bench::self_exe(), "--relay-variant", v, "--relay-hop", std::to_string(k),
                "--relay-records", dir + "/" + v + "_" + std::to_string(k) + ".rec", "--domain-tp",
                std::to_string(domain_tp), "--domain-bare", std::to_string(domain_bare),
                "--domain-tp-listener", std::to_string(domain_tpl), "--domain-tp-secure",
                std::to_string(domain_tps), "--profile", profile, "--relay-keystore", keystore},
            dir + "/" + v + "_" + std::to_string(k) + ".log"));
    std::map<std::string, std::unique_ptr<Endpoint>> ep;
    ep["tp"] = std::make_unique<TpEndpoint>(domain_tp, profile, false);
    ep["tp_listener"] = std::make_unique<TpEndpoint>(domain_tpl, profile, true);
    ep["bare"] = std::make_unique<BareEndpoint>(domain_bare);
    if (secure)
      ep["tp_secure"] = std::make_unique<TpEndpoint>(domain_tps, profile, false, keystore);

    // Discovery: ping every chain in turn (negative ids) until each has answered 20 in a row;
    // the first answer times its connection.
    {
      const int limit_s = secure ? 120 : 30;
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(limit_s);
      std::map<std::string, int> in_row;
      double id = -1;
      for (bool all = false; !all; id -= 1) {
        all = true;
        for (const auto& v : variants) {
          if (in_row[v] >= 20) continue;
          all = false;
          if (std::chrono::steady_clock::now() > until)
            throw std::runtime_error("chain '" + v + "' did not connect in " +
                                     std::to_string(limit_s) + " s (logs in " + dir + ")");
          ep[v]->send(id);
          const bool back = ep[v]->arrivals.wait_for(id, std::chrono::milliseconds(50));
          if (back && res[v].connect_s < 0) res[v].connect_s = (mono_ns() - t_start) * 1e-9;
          in_row[v] = back ? in_row[v] + 1 : 0;
        }
      }
    }
    // The relays' CPU: what connecting cost, then what the interleaved run costs.
    auto relay_cpu = [&](const std::string& v) {
      double sum = 0;
      for (int k = 0; k < 4; ++k)
        for (const auto& r : relays)
          if (r->name() == "relay_" + v + "_" + std::to_string(k))
            sum += std::max(0.0, tp::bench::cpu_s(r->pid()));
      return sum;
    };
    for (const auto& v : variants) res[v].cpu_connect_s = relay_cpu(v);
    if (secure_only) {
      std::cout << "tp_secure connected in " << tp::bench::fmt("%.2f", res["tp_secure"].connect_s)
                << " s (relay CPU " << tp::bench::fmt("%.2f", res["tp_secure"].cpu_connect_s)
                << " s)\n";
      for (auto& r : relays) r->stop();
      ep.clear();
      std::filesystem::remove_all(dir);
      return 0;
    }
    std::cout << "chains connected; " << warmup << " warm-up + " << samples
              << " samples per variant, interleaved\n";
    // Warm-up ids -1e6 - i, measured ids 0 .. samples-1; each sample completes (or times out)
    // before the next is sent; the variant order alternates.
    for (int i = -warmup; i < samples; ++i) {
      const double id = i < 0 ? -1e6 + i : i;
      for (int j = 0; j < nv; ++j) {
        const auto& v = variants[(i + j + warmup) % nv];
        ep[v]->send(id);
        if (!ep[v]->arrivals.wait_for(id, std::chrono::milliseconds(200)) && i >= 0) ++res[v].lost;
        if (gap_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(gap_us));
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (const auto& v : variants) res[v].cpu_run_s = relay_cpu(v) - res[v].cpu_connect_s;
    for (auto& r : relays) r->stop();
    for (const auto& v : variants) {
      std::array<std::map<double, Record>, kHops> by_hop;
      for (int k = 0; k < 4; ++k)
        for (const auto& r : load(dir + "/" + v + "_" + std::to_string(k) + ".rec"))
          by_hop[k][r.id] = r;
      {
        std::lock_guard<std::mutex> lk(ep[v]->arrivals.m);
        by_hop[4] = ep[v]->arrivals.got;
      }
      auto& R = res[v];
      for (const auto& [id, sink] : by_hop[4]) {
        if (id < 0) continue;
        bool complete = true;
        for (int k = 0; k < 4; ++k) complete = complete && by_hop[k].count(id);
        if (!complete) continue;
        double resid = 0;
        for (int k = 0; k < 4; ++k) {
          R.hop_us[k].push_back(by_hop[k][id].hop_ns * 1e-3);
          resid += by_hop[k][id].resid_ns * 1e-3;
        }
        R.hop_us[4].push_back(sink.hop_ns * 1e-3);
        R.e2e4_us.push_back(by_hop[3][id].e2e_ns * 1e-3);
        R.e2e5_us.push_back(sink.e2e_ns * 1e-3);
        R.resid_us.push_back(resid);
      }
    }
    ep.clear();
  } catch (const std::exception& e) {
    std::cerr << "bench_bus_chain: " << e.what() << "\n";
    return 1;
  }
  std::filesystem::remove_all(dir);

  const std::array<std::uint32_t, kHops> sizes{
      wire_size<msg::YawRate>(), wire_size<msg::NavState>(), wire_size<msg::GuidanceReference>(),
      wire_size<msg::TrackSpeedCommand>(), wire_size<msg::MotorDrive>()};
  tp::bench::Table t;
  t.head = {"path",        "QoS",           "bytes",         "tp p50 us",     "tp p99 us",
            "tp max us",   "tp-lis p50 us", "tp-lis p99 us", "tp-lis max us", "bare p50 us",
            "bare p99 us", "bare max us",   "tp/bare p50",   "tp/bare p99",   "tp-lis/bare p50"};
  if (secure)
    for (const char* h : {"sec p50 us", "sec p99 us", "sec max us", "sec/tp p50", "sec/tp p99"})
      t.head.push_back(h);
  bool finite = true;
  auto row = [&](const std::string& path, const std::string& qos, const std::string& bytes,
                 std::vector<double> VariantResult::*field, int hop) {
    auto pick = [&](const std::string& v) {
      return tp::bench::percentiles(hop >= 0 ? res[v].hop_us[hop] : res[v].*field);
    };
    const auto a = pick("tp"), l = pick("tp_listener"), b = pick("bare");
    finite =
        finite && std::isfinite(a.p50) && std::isfinite(l.p50) && std::isfinite(b.p50) && b.p50 > 0;
    std::vector<std::string> r{path, qos, bytes};
    for (const auto* p : {&a, &l, &b})
      for (double x : {p->p50, p->p99, p->max}) r.push_back(tp::bench::fmt("%.1f", x));
    r.push_back(tp::bench::fmt("%.2f", a.p50 / b.p50));
    r.push_back(tp::bench::fmt("%.2f", a.p99 / b.p99));
    r.push_back(tp::bench::fmt("%.2f", l.p50 / b.p50));
    if (secure) {
      const auto c = pick("tp_secure");
      finite = finite && std::isfinite(c.p50);
      for (double x : {c.p50, c.p99, c.max}) r.push_back(tp::bench::fmt("%.1f", x));
      r.push_back(tp::bench::fmt("%.2f", c.p50 / a.p50));
      r.push_back(tp::bench::fmt("%.2f", c.p99 / a.p99));
    }
    t.rows.push_back(r);
  };
  for (int k = 0; k < kHops; ++k) {
    const auto& h = kChain[k];
    row(std::string("hop ") + std::to_string(k + 1) + ": " + h.name + " (" + h.route + ")",
        std::string(h.qos) + (h.reliable ? ", reliable" : ", best effort") + ", depth " +
            std::to_string(h.depth),
        std::to_string(sizes[k]), nullptr, k);
  }
  row("**sensor -> motor_io, 4 hops** (YawRate stamp -> TrackSpeedCommand taken)", "", "",
      &VariantResult::e2e4_us, -1);
  row("sensor -> driver, 5 hops (YawRate stamp -> MotorDrive taken)", "", "",
      &VariantResult::e2e5_us, -1);
  row("time inside the 4 relays (take -> next write), summed", "", "", &VariantResult::resid_us,
      -1);

  std::ostringstream settings;
  settings << "- machine: " << tp::bench::machine() << "; Fast DDS " << FASTRTPS_VERSION_STR
           << "; all processes on one host, default scheduling, shared with other work (load "
              "averages 1/5/15 min at the start: "
           << load_before << ")\n"
           << "- one process per hop (source/sink + 4 relays per variant, 13 processes); relays "
              "forward at once on data available (this measures the bus, not the services' "
              "periodic rates)\n"
           << "- tp: tp::bus Bus/Writer/Reader, profile deploy/dds/trackpilot.xml (SHM 8 MiB "
              "segment + UDPv4), QoS classes as in the table; relays wake their loop thread via "
              "the Bus notifier and take() there, as the services do (domain "
           << domain_tp << ")\n"
           << "- tp-lis: the same tp::bus chain, but Reader::take() + Writer::publish() inside the "
              "listener (Reader hook): the wrapper without the thread hand-off (domain "
           << domain_tpl << ")\n"
           << "- bare: DomainParticipant with Fast DDS defaults (built-in SHM + UDPv4), "
              "StatusMask::none(), DataWriter/DataReader with the same reliability, VOLATILE, "
              "KEEP_LAST of the same depth, same generated types; take + write inside "
              "on_data_available (domain "
           << domain_bare << ")\n"
           << "- data sharing: off in all (the types have a string key, so they are not plain)\n";
  if (secure)
    settings << "- sec: the tp chain under DDS Security (domain " << domain_tps
             << "): a keystore made at start from deploy/security/deployment.yaml, each relay "
                "as its hop's service (fusion, guidance, control, motor_io), the source as "
                "motor_io and the sink as the plant; deploy/security governance (RTPS messages "
                "signed; YawRate, NavState, GuidanceReference, TrackSpeedCommand and MotorDrive "
                "payloads encrypted, submessages signed)\n";
  settings << "- time to connect (relays started -> first sample through every hop, the chains "
              "pinged in turn):";
  for (const auto& v : variants)
    settings << " " << v << " " << tp::bench::fmt("%.2f", res[v].connect_s) << " s";
  settings << "\n- CPU of the 4 relays (utime + stime, 10 ms ticks): to connect /"
              " per sample of the run [us]:";
  for (const auto& v : variants)
    settings << " " << v << " " << tp::bench::fmt("%.2f", res[v].cpu_connect_s) << " s / "
             << tp::bench::fmt("%.0f", res[v].cpu_run_s * 1e6 / (samples + warmup));
  settings << "\n"
           << "- samples: " << samples << " per variant after " << warmup
           << " warm-up, one in flight at a time, variants interleaved (order rotating), " << gap_us
           << " us pause after each; complete / lost (no answer in 200 ms):";
  for (const auto& v : variants)
    settings << " " << v << " " << res[v].e2e5_us.size() << " / " << res[v].lost;
  settings << "\n"
           << "- clock: CLOCK_MONOTONIC; hop latency = receiver's time after take - sender's "
              "time just before write (hdr.stamp_ns); ratios are of the same percentile\n";
  std::cout << "\none-way latency [us]\n" << t.text() << "\n" << settings.str();
  return tp::bench::finish("bench_bus_chain", out,
                           "### Bus latency: control chain, trackpilot bus vs bare Fast DDS\n\n" +
                               t.markdown() + "\n" + settings.str(),
                           finite, " (no complete samples?)");
}
