// tp-fault-forge: a hostile or broken participant on the vehicle's bus, for the fault tests.
// Every sample carries the victim's vehicle id (--vehicle-id).
//
//   tp-fault-forge running --duration 6    a forged RUNNING PathStatus (answering command 1 as
//                                          accepted) and 2 rad/s TrackSpeedCommands at 20 Hz,
//                                          with no guidance or operator behind them
//   tp-fault-forge poison                  on every topic a vehicle service reads, one sample
//                                          stamped a day ahead, then one per double field with
//                                          NaN, +inf and -inf in it (one every 10 ms); prints
//                                          "forged N samples" at the end
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <thread>
#include <vector>

#include "bus/service.hpp"
#include "bus/topics.hpp"

namespace {

namespace msg = tp::msg;
namespace topic = tp::bus::topic;
namespace qos = tp::bus::qos;
using tp::time::Nanos;

constexpr Nanos kDay = 86400LL * 1'000'000'000LL;
// Above any controller's control.ownership_strength: a hostile writer claims command authority.
constexpr int kForgerStrength = 1'000'000;

/// One forged topic: a plausible sample and setters for each of its double fields.
template <class T>
struct Target {
  const char* topic;
  const char* qos;
  std::function<void(T&)> base;
  std::vector<std::function<void(T&, double)>> fields;
};

template <class T>
int forge(tp::bus::ServiceContext& ctx, const Target<T>& t, const std::atomic<bool>& stop) {
  auto w = ctx.bus.writer<T>(t.topic, t.qos, kForgerStrength);
  w->wait_matched(1, std::chrono::seconds(3));
  int n = 0;
  auto send = [&](T& m, Nanos stamp) {
    if (stop.load()) return;
    w->publish(m, stamp);
    ++n;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  T m;
  t.base(m);
  send(m, ctx.clock.now() + kDay);
  // Room for the readers to take it: a keep-last reader would otherwise see only the newest of
  // the burst below.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const auto& set : t.fields) {
    for (double v : bad) {
      T x;
      t.base(x);
      set(x, v);
      send(x, ctx.clock.now());
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let reliable samples go out
  std::cout << "forge: " << t.topic << ": " << n << " samples\n" << std::flush;
  return n;
}

template <class T>
std::function<void(T&, double)> pose_field(int which) {
  return [which](T& m, double v) {
    if (which == 0) m.pose().x_m(v);
    if (which == 1) m.pose().y_m(v);
    if (which == 2) m.pose().yaw_rad(v);
  };
}

int poison(tp::bus::ServiceContext& ctx) {
  const auto& stop = ctx.stop;
  int n = 0;
  n += forge<msg::PoseFix>(
      ctx,
      {topic::kPoseFix,
       qos::kSensors,
       [](msg::PoseFix& m) {
         m.pose().x_m(1.0);
         m.pose().y_m(1.0);
         m.cov()[0] = m.cov()[4] = 1e-4;
         m.cov()[8] = 1e-4;
         m.source(msg::FIX_SIMULATED);
       },
       {pose_field<msg::PoseFix>(0), pose_field<msg::PoseFix>(1), pose_field<msg::PoseFix>(2),
        [](msg::PoseFix& m, double v) { m.cov()[0] = v; },
        [](msg::PoseFix& m, double v) { m.cov()[4] = v; },
        [](msg::PoseFix& m, double v) { m.cov()[8] = v; },
        [](msg::PoseFix& m, double v) { m.latency_s(v); }}},
      stop);
  n += forge<msg::NavState>(
      ctx,
      {topic::kNavState,
       qos::kState,
       [](msg::NavState& m) {
         m.pose().x_m(1.0);
         m.pose().y_m(1.0);
         m.valid(true);
       },
       {pose_field<msg::NavState>(0), pose_field<msg::NavState>(1), pose_field<msg::NavState>(2),
        [](msg::NavState& m, double v) { m.speed_m_s(v); },
        [](msg::NavState& m, double v) { m.yaw_rate_rad_s(v); },
        [](msg::NavState& m, double v) { m.slip_left(v); },
        [](msg::NavState& m, double v) { m.slip_right(v); },
        [](msg::NavState& m, double v) { m.gyro_bias_rad_s(v); },
        [](msg::NavState& m, double v) { m.cov()[0] = v; },
        [](msg::NavState& m, double v) { m.since_fix_s(v); }}},
      stop);
  n += forge<msg::TrackOdometry>(ctx,
                                 {topic::kTrackOdometry,
                                  qos::kSensors,
                                  [](msg::TrackOdometry&) {},
                                  {[](msg::TrackOdometry& m, double v) { m.left_rad_s(v); },
                                   [](msg::TrackOdometry& m, double v) { m.right_rad_s(v); },
                                   [](msg::TrackOdometry& m, double v) { m.left_rad(v); },
                                   [](msg::TrackOdometry& m, double v) { m.right_rad(v); },
                                   [](msg::TrackOdometry& m, double v) { m.cmd_left_rad_s(v); },
                                   [](msg::TrackOdometry& m, double v) { m.cmd_right_rad_s(v); }}},
                                 stop);
  n += forge<msg::YawRate>(
      ctx, {topic::kYawRate, qos::kSensors, [](msg::YawRate&) {}, {[](msg::YawRate& m, double v) {
              m.rate_rad_s(v);
            }}},
      stop);
  n += forge<msg::GyroSample>(ctx,
                              {topic::kGyroSample,
                               qos::kSensors,
                               [](msg::GyroSample&) {},
                               {[](msg::GyroSample& m, double v) { m.rate_rad_s(v); }}},
                              stop);
  n += forge<msg::DriveFeedback>(ctx,
                                 {topic::kDriveFeedback,
                                  qos::kSensors,
                                  [](msg::DriveFeedback& m) { m.counts_per_rev(4096); },
                                  {[](msg::DriveFeedback& m, double v) { m.left_rad_s(v); },
                                   [](msg::DriveFeedback& m, double v) { m.right_rad_s(v); }}},
                                 stop);
  n += forge<msg::TrackSpeedCommand>(
      ctx,
      {topic::kTrackSpeedCommand,
       qos::kCommands,
       [](msg::TrackSpeedCommand& m) { m.active(true); },
       {[](msg::TrackSpeedCommand& m, double v) { m.left_rad_s(v); },
        [](msg::TrackSpeedCommand& m, double v) { m.right_rad_s(v); },
        [](msg::TrackSpeedCommand& m, double v) { m.slip_left(v); },
        [](msg::TrackSpeedCommand& m, double v) { m.slip_right(v); }}},
      stop);
  n += forge<msg::GuidanceReference>(
      ctx,
      {topic::kGuidanceReference,
       qos::kState,
       [](msg::GuidanceReference& m) { m.active(false); },
       {[](msg::GuidanceReference& m, double v) { m.speed_m_s(v); },
        [](msg::GuidanceReference& m, double v) { m.heading_rad(v); },
        [](msg::GuidanceReference& m, double v) { m.heading_rate_rad_s(v); }}},
      stop);
  n += forge<msg::PathStatus>(ctx,
                              {topic::kPathStatus,
                               qos::kState,
                               [](msg::PathStatus& m) { m.state(msg::MS_IDLE); },
                               {[](msg::PathStatus& m, double v) { m.u(v); },
                                [](msg::PathStatus& m, double v) { m.cross_track_m(v); },
                                [](msg::PathStatus& m, double v) { m.along_track_m(v); },
                                [](msg::PathStatus& m, double v) { m.progress(v); },
                                [](msg::PathStatus& m, double v) { m.remaining_m(v); },
                                [](msg::PathStatus& m, double v) { m.los_point().x_m(v); },
                                [](msg::PathStatus& m, double v) { m.los_point().y_m(v); }}},
                              stop);
  n += forge<msg::MissionCommand>(ctx,
                                  {topic::kMissionCommand,
                                   qos::kCommands,
                                   [](msg::MissionCommand& m) {
                                     m.command(msg::CMD_ARM);
                                     m.command_id(4242);
                                   },
                                   {}},
                                  stop);
  n += forge<msg::Mission>(ctx,
                           {topic::kMission,
                            qos::kMission,
                            [](msg::Mission& m) {
                              m.mission_id("forged");
                              msg::Waypoint a, b;
                              a.x_m(1.0);
                              a.y_m(1.0);
                              a.speed_m_s(0.1);
                              b.x_m(2.0);
                              b.y_m(1.0);
                              b.speed_m_s(0.1);
                              m.waypoints({a, b});
                              m.los_k(1.5);
                              m.vehicle_length_m(0.9);
                              m.accept_radius_m(0.1);
                              m.link_loss_timeout_s(5.0);
                            },
                            {[](msg::Mission& m, double v) { m.waypoints()[1].x_m(v); },
                             [](msg::Mission& m, double v) { m.waypoints()[1].y_m(v); },
                             [](msg::Mission& m, double v) { m.waypoints()[0].speed_m_s(v); },
                             [](msg::Mission& m, double v) { m.los_k(v); },
                             [](msg::Mission& m, double v) { m.vehicle_length_m(v); },
                             [](msg::Mission& m, double v) { m.accept_radius_m(v); },
                             [](msg::Mission& m, double v) { m.link_loss_timeout_s(v); }}},
                           stop);
  n += forge<msg::Clock>(ctx,
                         {topic::kClock,
                          qos::kClock,
                          [](msg::Clock& m) { m.real_time_factor(1.0); },
                          {[](msg::Clock& m, double v) { m.real_time_factor(v); }}},
                         stop);
  return n;
}

void running(tp::bus::ServiceContext& ctx, double duration_s) {
  auto status = ctx.bus.writer<msg::PathStatus>(topic::kPathStatus, qos::kState);
  auto cmd = ctx.bus.writer<msg::TrackSpeedCommand>(topic::kTrackSpeedCommand, qos::kCommands,
                                                    kForgerStrength);
  cmd->wait_matched(1, std::chrono::seconds(3));
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  int n = 0;
  while (!ctx.stop.load() && std::chrono::steady_clock::now() < until) {
    msg::PathStatus s;
    s.mission_id("forged");
    s.state(msg::MS_RUNNING);
    s.last_command_id(1);
    s.last_command_accepted(true);
    status->publish(s, ctx.clock.now());
    msg::TrackSpeedCommand c;
    c.left_rad_s(2.0);
    c.right_rad_s(2.0);
    c.active(true);
    cmd->publish(c, ctx.clock.now());
    ++n;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::cout << "forge: " << n << " RUNNING statuses and track commands\n";
}

}  // namespace

int main(int argc, char** argv) {
  tp::params::Registry reg;
  std::string mode;
  double duration_s = 6.0;
  tp::bus::ServiceSpec spec{
      "fault_forge", "forged inputs for the fault tests", {}, [&](CLI::App& app) {
        app.add_option("mode", mode, "running | poison")
            ->required()
            ->check(CLI::IsMember({"running", "poison"}));
        app.add_option("--duration", duration_s, "running: seconds");
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    if (mode == "running") {
      running(ctx, duration_s);
    } else {
      const int n = poison(ctx);
      std::cout << "forged " << n << " samples\n";
    }
  });
}
