// System test of the command authority (bus/topics.hpp, authority): a standby tp-control with a
// lower control.ownership_strength runs beside the primary; motor_io follows only the primary
// while both live, and the standby within 0.5 s of the primary's SIGKILL, without a stop.
//
// Which controller wrote a command is told by its publication handle (the writer's GUID) as an
// EXCLUSIVE reader of the test sees it: that reader, like motor_io's, hears only the owner. The
// primary's handle is the only one before the standby starts; the standby's is the new one after
// the kill. Real time (rtf 1): the handover is wall-clock DDS liveliness, and motor_io's command
// timeout is 0.5 s of wall time at any rtf, so at rtf 1 the figure is the vehicle's.
#include <gtest/gtest.h>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "stack.hpp"
#include "stack_bus.hpp"

using namespace std::chrono_literals;
using tp::systest::Process;
using tp::systest::Stack;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

std::string logs(Stack& s) {
  std::string out;
  for (const char* n : {"station", "plant", "motor_io", "guidance", "control", "standby"}) {
    out += std::string(n) + ":\n" + Stack::tail(s.dir() + "/" + n + ".log", 8);
  }
  return out;
}

/// A short mission (about 2.6 m at 0.1 m/s with one gentle turn, ~30 s): real time keeps the
/// test near a minute. Same limits and law as deploy/missions/lane_change_0p1.yaml.
std::string write_mission() {
  const std::string path = "/tmp/tp-systest-standby-" + std::to_string(getpid()) + ".yaml";
  std::ofstream f(path);
  f << "id: standby_handover\n"
       "description: \"a straight and a gentle turn, for the standby controller test\"\n"
       "law: tangent_los\n"
       "los_k: 1.0\n"
       "vehicle_length_m: 0.9\n"
       "accept_radius_m: 0.05\n"
       "link_loss: {policy: stop, timeout_s: 5}\n"
       "start: {x_m: 0.7, y_m: 1.35, yaw_rad: 0.0}\n"
       "waypoints:\n"
       "  - [0.7, 1.35, 0.1]\n"
       "  - [2.0, 1.35, 0.1]\n"
       "  - [3.2, 1.75, 0.1]\n";
  return path;
}

struct Heard {
  Clock::time_point at;          // when the test's reader took it [wall]
  tp::time::Nanos stamp_ns = 0;  // the command's stamp [bus clock]
  tp::bus::dds::InstanceHandle_t writer;
  bool active = false;
};

}  // namespace

TEST(SystemStandby, StandbyControllerTakesOverWithinHalfASecondOfThePrimarysSigkill) {
  const auto t0 = Clock::now();
  const std::string m = write_mission();
  Stack s("standby", m, 1.0);
  tp::bus::Bus bus(tp::systest::bus_options(s, "systest"));
  // EXCLUSIVE like motor_io's (the bus sets it for this topic): it hears only the owner.
  auto cmd_r = bus.reader<tp::msg::TrackSpeedCommand>(tp::bus::topic::kTrackSpeedCommand,
                                                      tp::bus::qos::kCommands);
  auto odo_r =
      bus.reader<tp::msg::TrackOdometry>(tp::bus::topic::kTrackOdometry, tp::bus::qos::kSensors);
  auto truth_r = bus.reader<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth, tp::bus::qos::kState);

  std::vector<Heard> heard;
  auto take = [&] {
    tp::msg::TrackSpeedCommand c;
    tp::bus::dds::SampleInfo info;
    while (cmd_r->raw()->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data)
        heard.push_back({Clock::now(), c.hdr().stamp_ns(), info.publication_handle, c.active()});
    }
  };
  auto alive_writers = [&] {
    tp::bus::dds::LivelinessChangedStatus st;
    cmd_r->raw()->get_liveliness_changed_status(st);
    return st.alive_count;
  };
  // Polls the readers until `done` or the wall limit; returns whether `done` held.
  auto pump = [&](const std::function<bool()>& done, std::chrono::seconds limit) {
    const auto until = Clock::now() + limit;
    auto seen = bus.notifier().generation();
    while (Clock::now() < until) {
      take();
      if (done()) return true;
      seen = bus.notifier().wait(seen, 5ms);
    }
    return false;
  };

  // The primary alone: its handle.
  ASSERT_TRUE(pump([&] { return !heard.empty(); }, 30s)) << logs(s);
  const auto primary = heard.back().writer;

  // The standby beside it, strength 5 < 10, until both are matched and live (writing).
  std::vector<std::string> argv{tp::systest::bin_dir() + "/tp-control"};
  for (const auto& a : s.common_args()) argv.push_back(a);
  argv.insert(argv.end(), {"--set", "control.ownership_strength=5"});
  Process standby("standby", argv, s.dir() + "/standby.log");
  ASSERT_TRUE(pump([&] { return cmd_r->matched() >= 2 && alive_writers() >= 2; }, 30s))
      << "the standby never wrote\n"
      << logs(s);
  const std::size_t both_from = heard.size();

  // The station flies the mission; the primary is killed once the vehicle has driven a while.
  auto station = std::async(std::launch::async, [&] {
    return s.station({"run", m, "--out", s.dir() + "/run"}, std::chrono::seconds(120));
  });
  int latched = 0, stale = 0;
  double vx = 0;
  tp::time::Nanos moving_since = -1, truth_ns = -1;
  auto watch = [&] {
    for (const auto& o : odo_r->take()) {
      latched += o.latched() && o.stop_cause() != tp::msg::DRIVE_STOP_STARTUP;
      stale += o.gate_state() == tp::msg::GATE_STALE;
    }
    for (const auto& t : truth_r->take()) {
      vx = t.vx_m_s();
      truth_ns = t.hdr().stamp_ns();
      if (moving_since < 0 && vx > 0.08) moving_since = truth_ns;
    }
  };
  auto station_done = [&] { return station.wait_for(0ms) == std::future_status::ready; };
  // 8 s of driving (about 0.8 m, on the straight) with both controllers live.
  ASSERT_TRUE(pump(
      [&] {
        watch();
        return station_done() ||
               (moving_since >= 0 && truth_ns - moving_since > tp::time::from_seconds(8.0));
      },
      60s))
      << "the vehicle never got going\n"
      << logs(s);
  ASSERT_FALSE(station_done()) << "tp-station ended before the kill (exit " << station.get()
                               << "; 127: not started)\n"
                               << logs(s);
  ASSERT_EQ(alive_writers(), 2) << logs(s);
  const std::size_t kill_at = heard.size();
  const auto killed = Clock::now();
  s.proc("control").kill_now();

  // (a) While both lived, every command heard came from the primary.
  std::set<std::string> other;
  int from_primary = 0, active_from_primary = 0;
  for (std::size_t i = both_from; i < kill_at; ++i) {
    if (heard[i].writer == primary) {
      ++from_primary;
      active_from_primary += heard[i].active;
    } else {
      other.insert(std::to_string(i));
    }
  }
  EXPECT_TRUE(other.empty()) << other.size() << " commands from another writer while the "
                             << "primary lived\n"
                             << logs(s);
  EXPECT_GT(active_from_primary, 100);  // 8 s of driving at 20 Hz: the primary really drove

  // (b) The standby's first command after the kill.
  ASSERT_TRUE(pump(
      [&] {
        watch();
        for (std::size_t i = kill_at; i < heard.size(); ++i)
          if (heard[i].writer != primary) return true;
        return false;
      },
      10s))
      << "the standby never took over\n"
      << logs(s);
  std::size_t first = kill_at;
  while (heard[first].writer == primary) ++first;
  const Heard& took = heard[first];
  // The primary's last command heard (its last before the kill, or one in flight).
  tp::time::Nanos last_primary_ns = -1;
  for (std::size_t i = 0; i < first; ++i)
    if (heard[i].writer == primary) last_primary_ns = heard[i].stamp_ns;
  const double handover_wall_s = seconds(took.at - killed);
  const double command_gap_s = tp::time::to_seconds(took.stamp_ns - last_primary_ns);
  std::printf(
      "standby handover: first standby command %.3f s (wall) after the SIGKILL; gap between the "
      "primary's last and the standby's first command %.3f s (bus clock, rtf 1); lease %.2f s; "
      "%d primary commands while both lived, 0 from the standby\n",
      handover_wall_s, command_gap_s, tp::bus::authority::kLease_s, from_primary);
  EXPECT_LT(handover_wall_s, 0.5) << logs(s);
  EXPECT_LT(command_gap_s, 0.5) << logs(s);
  EXPECT_TRUE(took.active) << "the standby's first command was not an active one";
  // Only the standby from here on.
  ASSERT_TRUE(pump(
      [&] {
        watch();
        return Clock::now() - killed > 2s;
      },
      5s));
  for (std::size_t i = first; i < heard.size(); ++i) EXPECT_FALSE(heard[i].writer == primary);

  // (c) The mission completes under the standby, and motor_io never stopped or latched.
  ASSERT_TRUE(pump(
      [&] {
        watch();
        return station_done();
      },
      100s))
      << logs(s);
  ASSERT_EQ(station.get(), 0) << logs(s);
  EXPECT_EQ(latched, 0) << "motor_io latched a stop\n" << logs(s);
  EXPECT_EQ(stale, 0) << "motor_io saw the commands go stale\n" << logs(s);
  std::ifstream f(s.dir() + "/run/summary.json");
  ASSERT_TRUE(f.good()) << logs(s);
  const auto j = nlohmann::json::parse(f);
  std::cout << "mission under the standby: " << j["outcome"] << ", max cross-track "
            << j["max_cross_track_m"] << " m, " << j["duration_s"] << " s; test "
            << seconds(Clock::now() - t0) << " s wall\n";
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_LT(j["max_cross_track_m"].get<double>(), 0.05) << logs(s);
  EXPECT_TRUE(standby.alive()) << logs(s);
  std::remove(m.c_str());
}
