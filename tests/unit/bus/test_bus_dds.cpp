// tp::bus over real Fast DDS, in one process: two participants from the repo's XML profile on a
// domain of their own, typed writer/reader on the "state" class, transient-local "mission"
// delivery to a late reader, and BusClock. Every wait is on a matched/data event with a deadline.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bus/bus.hpp"
#include "bus/bus_clock.hpp"
#include "bus/mission_convert.hpp"
#include "bus/topics.hpp"

using namespace std::chrono_literals;
using tp::bus::Bus;
using tp::bus::BusOptions;

namespace {

constexpr auto kMatchTimeout = 5000ms;
constexpr auto kDataTimeout = 3000ms;

int test_domain() {
  return 150 + static_cast<int>(::getpid() % 50);
}

std::string profile_file() {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return d ? std::string(d) + "/deploy/dds/trackpilot.xml" : "";
}

BusOptions options(const std::string& vehicle_id, const std::string& name) {
  BusOptions o;
  o.domain_id = test_domain();
  o.profile_file = profile_file();
  o.vehicle_id = vehicle_id;
  o.name = name;
  return o;
}

/// Two participants on the test's domain. Writers, readers and clocks are locals declared after
/// this, so they are destroyed first: each deletes its DDS entity through its Bus's publisher or
/// subscriber, which must still exist then.
struct Buses {
  std::unique_ptr<Bus> a = std::make_unique<Bus>(options("tpA", "test_a"));
  std::unique_ptr<Bus> b = std::make_unique<Bus>(options("tpB", "test_b"));
};

/// Takes from `r` until something arrives or the deadline passes (woken by the bus notifier).
template <class T>
std::vector<T> take_within(Bus& bus, tp::bus::Reader<T>& r, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint64_t seen = bus.notifier().generation();
  while (true) {
    auto got = r.take();
    if (!got.empty()) return got;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left <= 0ms) return {};
    seen = bus.notifier().wait(seen, std::min(left, 100ms));
  }
}

tp::msg::NavState nav(double x) {
  tp::msg::NavState n;
  n.pose().x_m(x);
  n.pose().y_m(1.75);
  n.pose().yaw_rad(-0.5);
  n.speed_m_s(0.1);
  n.yaw_rate_rad_s(0.02);
  n.slip_left(0.03);
  n.slip_right(0.035);
  n.cov()[0] = 1e-4;
  n.cov()[8] = 2e-3;
  n.since_fix_s(0.25);
  n.valid(true);
  return n;
}

class BusDds : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(profile_file().empty()) << "TP_SOURCE_DIR is not set (run through ctest)";
  }
};

}  // namespace

TEST_F(BusDds, MissingProfileFileIsABusError) {
  BusOptions o = options("tpX", "bad");
  o.profile_file = "/nonexistent/trackpilot.xml";
  EXPECT_THROW(Bus bus(o), tp::bus::BusError);
}

TEST_F(BusDds, StateWriterToReaderCarriesValuesSeqAndVehicleId) {
  Buses buses;
  auto w = buses.a->writer<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState);
  auto r = buses.b->reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState);
  ASSERT_TRUE(w->wait_matched(1, kMatchTimeout));
  ASSERT_TRUE(r->wait_matched(1, kMatchTimeout));
  EXPECT_EQ(w->matched(), 1);
  EXPECT_EQ(r->matched(), 1);

  auto m1 = nav(2.5);
  ASSERT_TRUE(w->publish(m1, 1'000'000'000));
  auto got = take_within(*buses.b, *r, kDataTimeout);
  ASSERT_EQ(got.size(), 1u);
  const tp::msg::NavState s1 = got[0];
  EXPECT_EQ(s1.vehicle_id(), "tpA") << "the writer's bus vehicle id";
  EXPECT_EQ(s1.hdr().stamp_ns(), 1'000'000'000);
  EXPECT_EQ(s1.pose().x_m(), 2.5);
  EXPECT_EQ(s1.pose().y_m(), 1.75);
  EXPECT_EQ(s1.pose().yaw_rad(), -0.5);
  EXPECT_EQ(s1.speed_m_s(), 0.1);
  EXPECT_EQ(s1.yaw_rate_rad_s(), 0.02);
  EXPECT_EQ(s1.slip_left(), 0.03);
  EXPECT_EQ(s1.slip_right(), 0.035);
  EXPECT_EQ(s1.cov()[0], 1e-4);
  EXPECT_EQ(s1.cov()[8], 2e-3);
  EXPECT_EQ(s1.since_fix_s(), 0.25);
  EXPECT_TRUE(s1.valid());
  EXPECT_EQ(s1.hdr().seq(), 1u) << "seq starts at 1";
  ASSERT_TRUE(r->last().has_value());
  EXPECT_EQ(r->last()->pose().x_m(), 2.5);

  auto m2 = nav(3.0);
  ASSERT_TRUE(w->publish(m2, 1'050'000'000));
  EXPECT_EQ(m2.hdr().seq(), 2u) << "publish fills the header of the caller's message";
  EXPECT_EQ(m2.vehicle_id(), "tpA");
  got = take_within(*buses.b, *r, kDataTimeout);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].hdr().seq(), s1.hdr().seq() + 1);
  EXPECT_EQ(got[0].pose().x_m(), 3.0);
  EXPECT_EQ(got[0].hdr().stamp_ns(), 1'050'000'000);
  EXPECT_EQ(r->last()->pose().x_m(), 3.0);
}

TEST_F(BusDds, LateMissionReaderGetsTheLastMission) {
  Buses buses;
  auto w = buses.a->writer<tp::msg::Mission>(tp::bus::topic::kMission, tp::bus::qos::kMission);
  tp::guidance::Mission m;
  m.id = "first";
  m.waypoints = {{0.5, 1.0, 0.1}, {2.5, 1.0, 0.1}};
  auto first = tp::bus::to_msg(m);
  ASSERT_TRUE(w->publish(first, 10));
  m.id = "second";
  m.waypoints[1].x_m = 4.5;
  auto second = tp::bus::to_msg(m);
  ASSERT_TRUE(w->publish(second, 20));
  EXPECT_EQ(w->matched(), 0) << "nobody was listening when it was published";

  // Created after both were written: transient local (depth 1) hands over the last one.
  auto r = buses.b->reader<tp::msg::Mission>(tp::bus::topic::kMission, tp::bus::qos::kMission);
  ASSERT_TRUE(r->wait_matched(1, kMatchTimeout));
  auto got = take_within(*buses.b, *r, kDataTimeout);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].mission_id(), "second");
  EXPECT_EQ(got[0].hdr().seq(), 2u);
  EXPECT_EQ(got[0].vehicle_id(), "tpA");
  const auto back = tp::bus::from_msg(got[0]);
  ASSERT_EQ(back.waypoints.size(), 2u);
  EXPECT_EQ(back.waypoints[1].x_m, 4.5);
}

TEST_F(BusDds, BusClockFollowsClockSamplesAndWaitUntilReturnsAtTheTarget) {
  Buses buses;
  // The clock follows only its own vehicle's plant: a third participant of vehicle tpA.
  Bus c(options("tpA", "test_c"));
  auto w = buses.a->writer<tp::msg::Clock>(tp::bus::topic::kClock, tp::bus::qos::kClock);
  auto foreign = buses.b->writer<tp::msg::Clock>(tp::bus::topic::kClock, tp::bus::qos::kClock);
  tp::bus::BusClock clock(c);
  // A probe on the clock's own bus tells when a sample has been delivered there.
  auto probe = c.reader<tp::msg::Clock>(tp::bus::topic::kClock, tp::bus::qos::kClock);
  EXPECT_EQ(clock.now(), -1) << "no clock sample yet";
  ASSERT_TRUE(w->wait_matched(2, kMatchTimeout));
  ASSERT_TRUE(foreign->wait_matched(2, kMatchTimeout));
  ASSERT_TRUE(probe->wait_matched(1, kMatchTimeout));

  // Best effort: the first samples may go before the reader side has matched, so a sample is
  // re-sent until the probe has it (bounded by a deadline, not a sleep).
  auto send_from = [&](tp::bus::Writer<tp::msg::Clock>& from, tp::time::Nanos stamp, double rtf) {
    const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      tp::msg::Clock m;
      m.real_time_factor(rtf);
      from.publish(m, stamp);
      for (const auto& s : take_within(c, *probe, 50ms)) {
        if (s.hdr().stamp_ns() == stamp) return true;
      }
    }
    return false;
  };
  auto send = [&](tp::time::Nanos stamp, double rtf) { return send_from(*w, stamp, rtf); };

  const tp::time::Nanos target = 2'000'000'000;
  std::atomic<bool> stop{false};
  auto waiting = std::async(std::launch::async, [&] { return clock.wait_until(target, stop); });

  ASSERT_TRUE(send(1'000'000'000, 2.0));
  EXPECT_EQ(clock.now(), 1'000'000'000);
  EXPECT_EQ(clock.real_time_factor(), 2.0);
  EXPECT_EQ(waiting.wait_for(0ms), std::future_status::timeout) << "1 s < the 2 s target";

  ASSERT_TRUE(send(target, 2.0));
  ASSERT_EQ(waiting.wait_for(kDataTimeout), std::future_status::ready);
  EXPECT_TRUE(waiting.get());
  EXPECT_EQ(clock.now(), target);

  // A late (older) sample does not move time back, nor change the real-time factor.
  ASSERT_TRUE(send(1'500'000'000, 9.0));
  EXPECT_EQ(clock.now(), target);
  EXPECT_EQ(clock.real_time_factor(), 2.0);
  // Time already reached returns at once.
  EXPECT_TRUE(clock.wait_until(1'999'000'000, stop));
  // Newer samples still move it on.
  ASSERT_TRUE(send(3'000'000'000, 4.0));
  EXPECT_EQ(clock.now(), 3'000'000'000);
  EXPECT_EQ(clock.real_time_factor(), 4.0);
  EXPECT_DOUBLE_EQ(clock.future_tolerance_s(), 0.5 + 0.5 * 4.0) << "follows the spread at 4x";
  EXPECT_EQ(clock.rejected(), 0u);

  // Another vehicle's clock is not followed, and counted.
  ASSERT_TRUE(send_from(*foreign, 4'000'000'000, 1.0));
  EXPECT_EQ(clock.now(), 3'000'000'000);
  EXPECT_GE(clock.rejected(), 1u);
  // One sample a day ahead would freeze every waiting service: rejected, time stays.
  const auto before = clock.rejected();
  ASSERT_TRUE(send(3'000'000'000 + 86'400'000'000'000LL, 1.0));
  EXPECT_EQ(clock.now(), 3'000'000'000);
  EXPECT_GT(clock.rejected(), before);
  // A non-finite real-time factor is rejected too; the next good sample moves time on.
  ASSERT_TRUE(send(3'100'000'000, std::nan("")));
  EXPECT_EQ(clock.now(), 3'000'000'000);
  ASSERT_TRUE(send(3'200'000'000, 4.0));
  EXPECT_EQ(clock.now(), 3'200'000'000);
  // After an outage (the plant 60 s further on), a run of consecutive samples is followed.
  const tp::time::Nanos back = 63'200'000'000;
  for (int i = 0; i < tp::bus::BusClock::kConfirmSamples - 1; ++i) {
    ASSERT_TRUE(send(back + i * 10'000'000, 4.0));
    EXPECT_EQ(clock.now(), 3'200'000'000) << "not yet confirmed after " << i + 1 << " samples";
  }
  ASSERT_TRUE(send(back + 100'000'000, 4.0));
  EXPECT_EQ(clock.now(), back + 100'000'000);
}

TEST_F(BusDds, BusClockWaitUntilReturnsFalseWhenStopped) {
  Buses buses;
  tp::bus::BusClock clock(*buses.b);
  std::atomic<bool> stopped{true};
  EXPECT_FALSE(clock.wait_until(0, stopped)) << "stop already set: returns at once";

  std::atomic<bool> stop{false};
  auto waiting =
      std::async(std::launch::async, [&] { return clock.wait_until(1'000'000'000, stop); });
  EXPECT_EQ(waiting.wait_for(100ms), std::future_status::timeout) << "no clock: keeps waiting";
  stop = true;
  ASSERT_EQ(waiting.wait_for(2000ms), std::future_status::ready);
  EXPECT_FALSE(waiting.get());
}

TEST_F(BusDds, MakeClock) {
  Buses buses;
  auto sys = tp::bus::make_clock(*buses.a, "system");
  // The vehicle's clock is the monotonic one (a wall-clock step must change nothing).
  const auto mono = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  const auto before = mono();
  const auto t = sys->now();
  EXPECT_GE(t, before);
  EXPECT_LE(t, mono());
  EXPECT_DOUBLE_EQ(sys->future_tolerance_s(), 0.5);
  EXPECT_THROW(tp::bus::make_clock(*buses.a, "wall"), tp::bus::BusError);
}
