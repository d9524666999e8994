// Fast DDS statistics for monitoring tools: when switched on, a trackpilot participant
// publishes the statistics topics (here "_fastdds_statistics_publication_throughput": per user
// DataWriter, samples per second) and a monitor on the domain receives them; when off
// (the default) there is no such writer and nothing arrives.
//
// The monitor side is written against the wire, not against trackpilot or Fast DDS's
// statistics headers (Debian ships only their idl): a raw reader of the type
// "eprosima::fastdds::statistics::EntityData" decodes the CDR itself (GUID_s guid; float data).
// Switches tested: participant profile "trackpilot_statistics" on a real tp-plant, Fast DDS's
// environment variable FASTDDS_STATISTICS, and BusOptions::statistics in-process.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/statistics/topic_names.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "bus/topics.hpp"
#include "monitor_util.hpp"

using namespace std::chrono_literals;
using tp::systest::Process;
namespace tb = tp::bus;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr int kDomain = 227;

/// A sample kept as its serialized bytes (encapsulation included).
struct RawSample {
  std::vector<std::uint8_t> bytes;
};

/// Type support that copies payloads: the key is the first 16 bytes (the GUID, as for every
/// statistics type whose key is one GUID_s: CDR of octets, the same in either endianness).
class RawType : public fdds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 1024;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    auto* s = static_cast<RawSample*>(data);
    if (s->bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
    payload->length = static_cast<std::uint32_t>(s->bytes.size());
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<RawSample*>(data);
    s->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, rtps::InstanceHandle_t* handle, bool) override {
    auto* s = static_cast<RawSample*>(data);
    if (s->bytes.size() < 20) return false;
    for (int i = 0; i < 16; ++i) handle->value[i] = s->bytes[4 + i];
    return true;
  }
};

struct Throughput {
  std::array<std::uint8_t, 12> prefix{};  ///< GUID prefix of the DataWriter measured
  std::uint8_t entity_kind = 0;           ///< last octet of its entity id
  float samples_per_s = 0;
  std::array<std::uint8_t, 12> writer_prefix{};  ///< GUID prefix of the statistics writer
};

/// A monitor: one participant with a raw reader of the publication throughput topic.
class ThroughputMonitor {
 public:
  ThroughputMonitor() {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    f->load_XML_profiles_file(tp::montest::profile_file());
    fdds::DomainParticipantQos q;
    f->get_participant_qos_from_profile("trackpilot", q);
    q.name("throughput-monitor");
    participant_ = f->create_participant(kDomain, q);
    if (!participant_) return;
    fdds::TypeSupport ts(new RawType("eprosima::fastdds::statistics::EntityData"));
    ts.register_type(participant_);
    topic_ = participant_->create_topic(eprosima::fastdds::statistics::PUBLICATION_THROUGHPUT_TOPIC,
                                        "eprosima::fastdds::statistics::EntityData",
                                        fdds::TOPIC_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // matches any writer
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 100;
    reader_ = subscriber_->create_datareader(topic_, rq);
  }
  ~ThroughputMonitor() {
    if (participant_) {
      participant_->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
  }
  bool ok() const { return reader_ != nullptr; }
  int matched() const {
    fdds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  /// Samples received so far (decoded), oldest first.
  std::vector<Throughput> take() {
    std::vector<Throughput> out;
    RawSample s;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || s.bytes.size() < 24) continue;
      Throughput t;
      std::copy(s.bytes.begin() + 4, s.bytes.begin() + 16, t.prefix.begin());
      t.entity_kind = s.bytes[19];
      const bool little = s.bytes[1] == 0x01;  // encapsulation CDR_LE / CDR_BE
      std::array<std::uint8_t, 4> f{};
      for (int i = 0; i < 4; ++i) f[i] = s.bytes[20 + (little ? i : 3 - i)];
      std::memcpy(&t.samples_per_s, f.data(), 4);
      const auto& wp = info.sample_identity.writer_guid().guidPrefix.value;
      std::copy(wp, wp + 12, t.writer_prefix.begin());
      out.push_back(t);
    }
    return out;
  }
  std::array<std::uint8_t, 12> own_prefix() const {
    std::array<std::uint8_t, 12> p{};
    const auto& v = participant_->guid().guidPrefix.value;
    std::copy(v, v + 12, p.begin());
    return p;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

/// Samples from other participants within `limit`, returning once `want` arrived.
std::vector<Throughput> collect(ThroughputMonitor& m, std::size_t want,
                                std::chrono::milliseconds limit,
                                const std::function<void()>& tick = {}) {
  std::vector<Throughput> out;
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until && out.size() < want) {
    if (tick) tick();
    for (const auto& t : m.take())
      if (t.writer_prefix != m.own_prefix()) out.push_back(t);
    std::this_thread::sleep_for(20ms);
  }
  return out;
}

void expect_sane(const std::vector<Throughput>& got) {
  bool positive = false;
  for (const auto& t : got) {
    // The statistics writer belongs to the participant whose DataWriter it measures.
    EXPECT_EQ(t.prefix, t.writer_prefix);
    EXPECT_TRUE(t.entity_kind == 0x02 || t.entity_kind == 0x03)
        << "not a user DataWriter: entity kind " << int(t.entity_kind);
    EXPECT_TRUE(std::isfinite(t.samples_per_s) && t.samples_per_s >= 0) << t.samples_per_s;
    positive = positive || t.samples_per_s > 0;
  }
  EXPECT_TRUE(positive) << "no DataWriter with a throughput above zero";
}

class MonitorStatistics : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("FASTDDS_STATISTICS");  // the "off" cases must not inherit a developer's setting
    dir_ = tp::montest::test_dir("statistics");
  }
  /// Waits until the plant publishes its clock: it is up and writing.
  void wait_plant_running(Process& plant) {
    tb::Bus bus(tp::montest::bus_options(kDomain, "trackpilot", "tpstat", "statistics-test"));
    auto clock_r = bus.reader<tp::msg::Clock>(tb::topic::kClock, tb::qos::kClock);
    const auto until = std::chrono::steady_clock::now() + 15s;
    while (std::chrono::steady_clock::now() < until && clock_r->take().empty())
      std::this_thread::sleep_for(20ms);
    ASSERT_TRUE(clock_r->last().has_value()) << "the plant publishes no clock:\n"
                                             << tp::systest::Stack::tail(plant.log());
  }
  std::string dir_;
};

}  // namespace

TEST_F(MonitorStatistics, OffByDefaultNothingArrives) {
  ThroughputMonitor mon;
  ASSERT_TRUE(mon.ok());
  Process plant("plant", tp::montest::plant_argv(kDomain, "trackpilot", "tpstat"),
                dir_ + "/plant_off.log");
  wait_plant_running(plant);
  if (HasFatalFailure()) return;
  const auto got = collect(mon, 1, 3s);
  EXPECT_TRUE(got.empty()) << got.size() << " statistics samples with statistics off";
  EXPECT_EQ(mon.matched(), 0) << "a statistics writer exists with statistics off";
}

TEST_F(MonitorStatistics, ProfileTrackpilotStatisticsPublishesThroughput) {
  ThroughputMonitor mon;
  ASSERT_TRUE(mon.ok());
  Process plant("plant", tp::montest::plant_argv(kDomain, "trackpilot_statistics", "tpstat"),
                dir_ + "/plant_profile.log");
  const auto got = collect(mon, 20, 15s);
  ASSERT_FALSE(got.empty()) << "no statistics sample from tp-plant:\n"
                            << tp::systest::Stack::tail(plant.log());
  EXPECT_GE(mon.matched(), 1);
  std::cout << got.size() << " publication throughput samples; last: " << got.back().samples_per_s
            << " samples/s\n";
  expect_sane(got);
}

TEST_F(MonitorStatistics, EnvironmentVariableSwitchesItOnForAnyProfile) {
  ThroughputMonitor mon;
  ASSERT_TRUE(mon.ok());
  setenv("FASTDDS_STATISTICS", "PUBLICATION_THROUGHPUT_TOPIC", 1);
  Process plant("plant", tp::montest::plant_argv(kDomain, "trackpilot", "tpstat"),
                dir_ + "/plant_env.log");
  unsetenv("FASTDDS_STATISTICS");
  const auto got = collect(mon, 20, 15s);
  ASSERT_FALSE(got.empty()) << "no statistics sample from tp-plant:\n"
                            << tp::systest::Stack::tail(plant.log());
  expect_sane(got);
}

TEST_F(MonitorStatistics, BusOptionSwitchesItOnAndRejectsUnknownTopics) {
  ThroughputMonitor mon;
  ASSERT_TRUE(mon.ok());
  {
    auto o = tp::montest::bus_options(kDomain, "trackpilot", "tpstat", "statistics-bus");
    o.statistics = " PUBLICATION_THROUGHPUT_TOPIC; _fastdds_statistics_data_count ";
    tb::Bus bus(o);
    auto w = bus.writer<tp::msg::Clock>(tb::topic::kClock, tb::qos::kClock);
    tp::time::Nanos t = 0;
    const auto got = collect(mon, 10, 15s, [&] {
      tp::msg::Clock c;
      c.real_time_factor(1.0);
      w->publish(c, t += 20'000'000);
    });
    ASSERT_FALSE(got.empty()) << "no statistics sample from a Bus with statistics set";
    expect_sane(got);
  }
  auto bad = tp::montest::bus_options(kDomain, "trackpilot", "tpstat", "statistics-bad");
  bad.statistics = "PUBLICATION_THROUGHPUT_TOPIC;NOT_A_TOPIC";
  try {
    tb::Bus bus(bad);
    FAIL() << "an unknown statistics topic was accepted";
  } catch (const tb::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("NOT_A_TOPIC"), std::string::npos) << e.what();
  }
}
