// tp-drive-schedule: an open-loop track-speed source for test-rig runs (the straight runs of
// the slip-curve identification, Hong et al. Section 5; the open-loop runs of Section 4). It
// publishes the sprocket speeds of a schedule (sim/model/open_loop.hpp format) as MotorDrive,
// enabled, on the bus clock, then stops the tracks and exits. It takes motor_io's place: do not
// run both; on a vehicle only on a test bed, with the drives' own watchdog armed.
//
//   tp-drive-schedule --schedule deploy/missions/open_loop_straight.yaml --domain N
//                     [--wait-readers 2] [--rate 50]
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <thread>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "sim/model/open_loop.hpp"

int main(int argc, char** argv) {
  tp::params::Registry reg;
  std::string file;
  int wait_readers = 1;
  double rate_hz = 50.0, wait_s = 30.0, settle_s = 0.5;
  std::optional<tp::sim::OpenLoopSchedule> schedule;
  tp::bus::ServiceSpec spec{
      "drive_schedule", "publishes an open-loop sprocket-speed schedule as MotorDrive",
      [&] { schedule = tp::sim::OpenLoopSchedule::load_file(file); },
      [&](CLI::App& app) {
        app.add_option("--schedule", file, "schedule file (t_s, left_rad_s, right_rad_s)")
            ->required()
            ->check(CLI::ExistingFile);
        app.add_option("--rate", rate_hz, "MotorDrive rate [Hz] of bus time")
            ->check(CLI::Range(1.0, 1000.0));
        app.add_option("--wait-readers", wait_readers,
                       "start when this many MotorDrive readers matched (drives, recorders)")
            ->check(CLI::Range(0, 100));
        app.add_option("--wait-timeout", wait_s, "give up waiting for them after this [s]")
            ->check(CLI::Range(0.1, 3600.0));
        app.add_option("--settle", settle_s,
                       "wall time [s] after matching before the start (other topics discover)")
            ->check(CLI::Range(0.0, 60.0));
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    auto w =
        ctx.bus.writer<tp::msg::MotorDrive>(tp::bus::topic::kMotorDrive, tp::bus::qos::kCommands);
    if (wait_readers > 0 &&
        !w->wait_matched(wait_readers, std::chrono::milliseconds(static_cast<int>(wait_s * 1e3)))) {
      throw std::runtime_error("only " + std::to_string(w->matched()) + " of " +
                               std::to_string(wait_readers) + " MotorDrive readers after " +
                               std::to_string(wait_s) + " s (is the plant/driver running?)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(settle_s * 1e3)));
    if (!ctx.clock.wait_until(0, ctx.stop)) return;
    const tp::time::Nanos t0 = ctx.clock.now();
    const tp::time::Nanos period = tp::time::from_seconds(1.0 / rate_hz);
    const double end_s = schedule->end_time_s();
    std::cerr << "drive_schedule: " << file << " (" << end_s << " s) from bus time "
              << tp::time::to_seconds(t0) << " s" << std::endl;
    tp::time::Nanos next = t0;
    while (!ctx.stop.load()) {
      if (!ctx.clock.wait_until(next, ctx.stop)) break;
      const tp::time::Nanos now = ctx.clock.now();
      const double t_s = tp::time::to_seconds(now - t0);
      const bool done = t_s > end_s;
      const auto d = schedule->at(std::min(t_s, end_s));
      tp::msg::MotorDrive m;
      m.left_rad_s(done ? 0.0 : d.left_rad_s);
      m.right_rad_s(done ? 0.0 : d.right_rad_s);
      m.enable(!done);
      w->publish(m, now);
      if (done) break;
      next += period;
      if (now > next + 10 * period) next = now;  // late (stalled): no burst of catch-up samples
    }
    std::cerr << "drive_schedule: done at bus time " << tp::time::to_seconds(ctx.clock.now())
              << " s" << std::endl;
  });
}
