// System tests: every process started separately over Fast DDS on loopback (own domain id)
// against the simulated plant, faster than real time. Waits are on matched endpoints and on
// bus data, with wall-clock limits only as a safety net.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "stack.hpp"
#include "stack_bus.hpp"

using namespace std::chrono_literals;
using tp::systest::Stack;

namespace {

std::string mission_file(const std::string& name) {
  return tp::systest::source_dir() + "/deploy/missions/" + name + ".yaml";
}

std::string logs(Stack& s) {
  std::string out;
  for (const char* n : {"station", "plant", "motor_io", "fusion", "guidance", "control"}) {
    out += std::string(n) + ":\n" + Stack::tail(s.dir() + "/" + n + ".log", 8);
  }
  return out;
}

/// Takes samples from `r` until `pred` holds for one or the wall limit passes.
template <class T, class Pred>
std::optional<T> wait_for(tp::bus::Bus& bus, tp::bus::Reader<T>& r, Pred pred,
                          std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  auto seen = bus.notifier().generation();
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& m : r.take()) {
      if (pred(m)) return m;
    }
    seen = bus.notifier().wait(seen, 50ms);
  }
  return std::nullopt;
}

}  // namespace

// The lane change of Fig. 12, uploaded and flown by the operator tool. Bound: the in-process
// (SIL) bound of 0.02 m plus 0.01 m for what the bus changes (up to one period of extra
// latency per hop, and scheduling on a loaded 2-core machine).
TEST(SystemStack, LaneChangeMissionCompletesOverFastDds) {
  const std::string m = mission_file("lane_change_0p1");
  Stack s("lane_change", m, 5.0);
  const int rc = s.station({"run", m, "--out", s.dir() + "/run"}, 240s);
  ASSERT_EQ(rc, 0) << logs(s);
  std::ifstream f(s.dir() + "/run/summary.json");
  ASSERT_TRUE(f.good()) << logs(s);
  const auto j = nlohmann::json::parse(f);
  std::cout << "lane change over Fast DDS: max " << j["max_cross_track_m"] << " m, RMS "
            << j["rms_cross_track_m"] << " m, speed RMS " << j["rms_speed_error_m_s"] << " m/s\n";
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_LT(j["max_cross_track_m"].get<double>(), 0.03) << logs(s);
  EXPECT_LT(j["rms_cross_track_m"].get<double>(), 0.01) << logs(s);
  EXPECT_LT(j["rms_speed_error_m_s"].get<double>(), 0.015) << logs(s);
  EXPECT_GT(j["duration_s"].get<double>(), 30.0);  // it really drove the 4.9 m path
  EXPECT_TRUE(std::ifstream(s.dir() + "/run/trajectory.png").good());
  EXPECT_TRUE(s.dead().empty()) << logs(s);
}

// Bad input from another process is rejected with a reason, and nothing crashes.
TEST(SystemStack, MalformedMessagesAreRejectedAndNothingCrashes) {
  const std::string m = mission_file("lane_change_0p1");
  Stack s("malformed", m, 2.0);
  tp::bus::Bus bus(tp::systest::bus_options(s, "systest"));
  auto mission_w = bus.writer<tp::msg::Mission>(tp::bus::topic::kMission, tp::bus::qos::kMission);
  auto cmd_w =
      bus.writer<tp::msg::MissionCommand>(tp::bus::topic::kMissionCommand, tp::bus::qos::kCommands);
  // Stronger than control (command authority, bus/topics.hpp): a forger claiming the topic is
  // heard, so motor_io's own checks are what stop it.
  auto speed_w = bus.writer<tp::msg::TrackSpeedCommand>(tp::bus::topic::kTrackSpeedCommand,
                                                        tp::bus::qos::kCommands, 1000000);
  auto status_r =
      bus.reader<tp::msg::PathStatus>(tp::bus::topic::kPathStatus, tp::bus::qos::kState);
  auto truth_r = bus.reader<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth, tp::bus::qos::kState);
  auto health_r = bus.reader<tp::msg::Health>(tp::bus::topic::kHealth, tp::bus::qos::kDiagnostics);
  ASSERT_TRUE(mission_w->wait_matched(1, 20s)) << logs(s);
  ASSERT_TRUE(cmd_w->wait_matched(1, 20s)) << logs(s);  // guidance (motor_io follows its status)
  ASSERT_TRUE(speed_w->wait_matched(1, 20s)) << logs(s);

  auto rejected = [&](const std::string& id, const std::string& why) {
    return wait_for(
        bus, *status_r,
        [&](const tp::msg::PathStatus& st) {
          const std::string r = st.reason().to_string();
          return r.find("mission '" + id + "' rejected") != std::string::npos &&
                 r.find(why) != std::string::npos;
        },
        20s);
  };
  // A way point with NaN.
  tp::msg::Mission bad;
  bad.mission_id("nan_point");
  bad.los_k(1.0);
  bad.vehicle_length_m(0.9);
  bad.accept_radius_m(0.05);
  bad.link_loss_timeout_s(5);
  tp::msg::Waypoint w;
  w.x_m(1.0);
  w.y_m(1.0);
  w.speed_m_s(0.1);
  bad.waypoints().push_back(w);
  w.x_m(std::nan(""));
  bad.waypoints().push_back(w);
  mission_w->publish(bad, 0);
  EXPECT_TRUE(rejected("nan_point", "")) << logs(s);
  // One way point only; an unknown law value.
  tp::msg::Mission one = bad;
  one.mission_id("one_point");
  one.waypoints().resize(1);
  mission_w->publish(one, 0);
  EXPECT_TRUE(rejected("one_point", "")) << logs(s);
  tp::msg::Mission law = bad;
  law.mission_id("bad_law");
  law.waypoints()[1].x_m(3.0);
  law.law(42);
  mission_w->publish(law, 0);
  EXPECT_TRUE(rejected("bad_law", "law")) << logs(s);
  // An unknown command value.
  tp::msg::MissionCommand c;
  c.command(99);
  c.command_id(77);
  cmd_w->publish(c, 0);
  EXPECT_TRUE(wait_for(
      bus, *status_r,
      [](const tp::msg::PathStatus& st) {
        return st.last_command_id() == 77 && !st.last_command_accepted() &&
               st.reason().to_string().find("unknown command") != std::string::npos;
      },
      20s))
      << logs(s);

  // Arm a real mission, then flood motor_io with NaN and huge track speed commands.
  ASSERT_EQ(s.station({"upload", m}, 60s), 0) << logs(s);
  ASSERT_EQ(s.station({"command", "arm"}, 60s), 0) << logs(s);
  for (int i = 0; i < 200; ++i) {
    tp::msg::TrackSpeedCommand k;
    k.active(true);
    k.left_rad_s(i % 2 ? std::nan("") : 1e9);
    k.right_rad_s(i % 3 ? -std::numeric_limits<double>::infinity() : 1e9);
    speed_w->publish(k, 0);
    std::this_thread::sleep_for(2ms);
  }
  // The plant never saw a non-finite or out-of-limit speed; motor_io said why it refused.
  int checked = 0;
  bool reported = false;
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& h : health_r->take()) {
      reported |= h.service().to_string() == "motor_io" &&
                  h.last_error().to_string().find("rejected tp/control/track_speed_command") !=
                      std::string::npos;
    }
    for (const auto& t : truth_r->take()) {
      ASSERT_TRUE(std::isfinite(t.left_rad_s()) && std::isfinite(t.right_rad_s()));
      EXPECT_LE(std::abs(t.left_rad_s()), 10.0 + 1e-9);
      EXPECT_LE(std::abs(t.right_rad_s()), 10.0 + 1e-9);
      ++checked;
    }
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(checked, 10);
  EXPECT_TRUE(reported) << "motor_io did not report the rejected commands\n" << logs(s);
  EXPECT_TRUE(s.dead().empty()) << logs(s);
}

// A controller that dies mid-run: motor I/O sees its commands go stale and stops the tracks.
TEST(SystemStack, KilledControllerStopsTheTracks) {
  const std::string m = mission_file("lane_change_0p1");
  Stack s("failsafe", m, 2.0);
  tp::bus::Bus bus(tp::systest::bus_options(s, "systest"));
  auto truth_r = bus.reader<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth, tp::bus::qos::kState);
  ASSERT_TRUE(truth_r->wait_matched(1, 20s)) << logs(s);
  ASSERT_EQ(s.station({"upload", m}, 60s), 0) << logs(s);
  ASSERT_EQ(s.station({"command", "arm"}, 60s), 0) << logs(s);
  ASSERT_EQ(s.station({"command", "start"}, 60s), 0) << logs(s);
  const auto moving = wait_for(
      bus, *truth_r, [](const tp::msg::PlantTruth& t) { return t.vx_m_s() > 0.08; }, 30s);
  ASSERT_TRUE(moving) << "the vehicle never got going\n" << logs(s);
  s.proc("control").kill_now();
  const auto killed_at = moving->hdr().stamp_ns();
  // Command timeout 0.5 s + ramp-down at 10 rad/s^2 from ~2 rad/s: stopped within 1.5 s of
  // bus time; give it 3 s.
  const auto stopped = wait_for(
      bus, *truth_r,
      [&](const tp::msg::PlantTruth& t) {
        return std::abs(t.left_rad_s()) < 1e-3 && std::abs(t.right_rad_s()) < 1e-3;
      },
      30s);
  ASSERT_TRUE(stopped) << logs(s);
  EXPECT_LT(tp::time::to_seconds(stopped->hdr().stamp_ns() - killed_at), 3.0);
  auto dead = s.dead();
  EXPECT_EQ(dead, std::vector<std::string>{"control"}) << logs(s);
}

// The operator aborts a running mission: guidance disarms, motor I/O ramps the tracks to zero.
TEST(SystemStack, AbortStopsTheTracks) {
  const std::string m = mission_file("lane_change_0p1");
  Stack s("abort", m, 2.0);
  tp::bus::Bus bus(tp::systest::bus_options(s, "systest"));
  auto truth_r = bus.reader<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth, tp::bus::qos::kState);
  ASSERT_TRUE(truth_r->wait_matched(1, 20s)) << logs(s);
  ASSERT_EQ(s.station({"upload", m}, 60s), 0) << logs(s);
  ASSERT_EQ(s.station({"command", "arm"}, 60s), 0) << logs(s);
  ASSERT_EQ(s.station({"command", "start"}, 60s), 0) << logs(s);
  ASSERT_TRUE(wait_for(
      bus, *truth_r, [](const tp::msg::PlantTruth& t) { return t.vx_m_s() > 0.08; }, 30s))
      << logs(s);
  // Disarming a running vehicle is refused (pause or abort first); abort is accepted.
  EXPECT_NE(s.station({"command", "disarm"}, 60s), 0) << logs(s);
  ASSERT_EQ(s.station({"command", "abort"}, 60s), 0) << logs(s);
  const auto stopped = wait_for(
      bus, *truth_r,
      [](const tp::msg::PlantTruth& t) {
        return std::abs(t.left_rad_s()) < 1e-3 && std::abs(t.right_rad_s()) < 1e-3 &&
               std::abs(t.vx_m_s()) < 0.005;
      },
      30s);
  EXPECT_TRUE(stopped) << logs(s);
  EXPECT_TRUE(s.dead().empty()) << logs(s);
}
