// Simulation-in-the-loop failsafes: the in-process stack runs motor_io's rules (tp::drive::
// MotorIoStep), so a controller that falls silent stops the tracks and latches them, and guidance
// pauses on the latch, exactly as in the distributed stack; nothing in the SIL resumes it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "guidance/mission.hpp"
#include "sim/sil/sil_runner.hpp"

namespace {

std::string src(const std::string& rel) {
  const char* top = std::getenv("TP_SOURCE_DIR");
  return std::string(top ? top : ".") + "/" + rel;
}

tp::sil::SilResult run(const tp::sil::SilOptions& opt, std::vector<std::string> sets = {}) {
  const auto cfg = tp::sil::StackConfig::load(
      {src("deploy/config/vehicle.yaml"), src("deploy/config/sim.yaml")}, sets);
  const auto m = tp::guidance::load_mission_file(src("deploy/missions/lane_change_0p1.yaml"));
  return tp::sil::run_mission(cfg, m, opt);
}

TEST(SilFailsafe, NominalRunArmsOnTheOperatorsStartAndNeverLatches) {
  const auto r = run({});
  EXPECT_EQ(r.final_state, "completed");
  EXPECT_EQ(r.drive_stop, tp::drive::StopCause::None) << r.drive_stop_reason;
  EXPECT_EQ(r.commands_refused, 0);
  EXPECT_GT(r.summary.duration_s, 40.0);  // it did move: 5 m at 0.1 m/s
}

TEST(SilFailsafe, SilentControllerLatchesCommandStaleAndGuidancePauses) {
  tp::sil::SilOptions opt;
  opt.control_silent_at_s = 10;
  opt.control_silent_for_s = 2;  // far beyond drive.command_timeout_s
  const auto r = run(opt);
  EXPECT_EQ(r.drive_stop, tp::drive::StopCause::CommandStale) << r.drive_stop_reason;
  EXPECT_GT(r.gate_stale_steps, 0);
  EXPECT_EQ(r.final_state, "paused");
  EXPECT_EQ(r.stop_cause, tp::guidance::Cause::Drive) << r.stop_reason;
  // Latched within the command timeout and paused half a second later, well before the
  // controller came back, short of the 5 m path.
  EXPECT_LT(r.summary.duration_s, 11.5);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LT(r.samples.back().x_m - r.samples.front().x_m, 2.0);
}

TEST(SilFailsafe, AGapShorterThanTheCommandTimeoutRidesThrough) {
  tp::sil::SilOptions opt;
  opt.control_silent_at_s = 10;
  opt.control_silent_for_s = 0.1;  // two control periods
  const auto r = run(opt);
  EXPECT_EQ(r.final_state, "completed");
  EXPECT_EQ(r.drive_stop, tp::drive::StopCause::None) << r.drive_stop_reason;
  EXPECT_EQ(r.gate_stale_steps, 0);
}

}  // namespace
