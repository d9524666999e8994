// motor_io's rules: armed only by the operator and guidance together; every fault stop latches.
#include <gtest/gtest.h>

#include <cmath>

#include "drive/motor_io_step.hpp"

namespace {

using tp::drive::MissionPhase;
using tp::drive::MotorIoStep;
using tp::drive::StopCause;

constexpr double kDt = 0.01;

/// A drive loop at 100 Hz with guidance, control and the drive feedback all healthy.
struct Loop {
  tp::drive::DriveLimits limits;
  tp::drive::MotorIoRules rules;
  MotorIoStep core{limits, rules};
  double t = 1.0;
  std::uint32_t next_id = 1;
  MissionPhase phase = MissionPhase::Other;
  std::uint32_t status_id = 0;
  bool status_accepted = false;
  bool guidance_alive = true, control_alive = true, feedback_alive = true;
  double cmd = 2.0;

  explicit Loop(const tp::drive::Fence& fence = {}) : core(limits, rules, fence) {}

  /// The operator's command, then guidance's answer in its status.
  std::uint32_t operator_sends(bool arming, MissionPhase answer, bool accepted = true,
                               double age_s = 0.0) {
    const auto id = next_id++;
    core.on_operator_command(arming, id, t - age_s);
    status_id = id;
    status_accepted = accepted;
    if (accepted) phase = answer;
    return id;
  }
  tp::drive::MotorIoOutput run(double seconds) {
    tp::drive::MotorIoOutput out;
    for (double end = t + seconds; t < end - 1e-9; t += kDt) {
      if (guidance_alive) core.on_status(phase, status_id, status_accepted, t);
      if (control_alive) core.on_command(cmd, cmd, true, t);
      if (feedback_alive) core.on_feedback(t, "");
      out = core.step(t, kDt);
    }
    return out;
  }
};

TEST(MotorIoStep, StartsLatchedAndAForgedRunningStatusArmsNothing) {
  Loop l;
  // A forged RUNNING status (no operator command behind it) and track commands.
  l.phase = MissionPhase::Running;
  l.status_id = 77;
  l.status_accepted = true;
  const auto out = l.run(2.0);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::Startup);
  EXPECT_FALSE(out.armed);
  EXPECT_EQ(out.gate.left_rad_s, 0.0);
  EXPECT_EQ(out.gate.right_rad_s, 0.0);
  EXPECT_FALSE(out.gate.enable);
}

TEST(MotorIoStep, OperatorArmAcceptedByGuidanceArmsAndCommandsDrive) {
  Loop l;
  l.operator_sends(true, MissionPhase::Armed);
  auto out = l.run(0.1);
  EXPECT_TRUE(out.armed);
  EXPECT_FALSE(out.latched);
  l.operator_sends(true, MissionPhase::Running);
  out = l.run(1.0);
  EXPECT_NEAR(out.gate.left_rad_s, 2.0, 1e-9);
  EXPECT_TRUE(out.gate.enable);
}

TEST(MotorIoStep, ArmRefusedByGuidanceOrExpiredArmsNothing) {
  Loop l;
  l.operator_sends(true, MissionPhase::Armed, /*accepted=*/false);
  EXPECT_FALSE(l.run(0.5).armed) << "guidance refused the arm";
  Loop old;
  old.operator_sends(true, MissionPhase::Armed, true, /*age_s=*/5.0);
  EXPECT_FALSE(old.run(0.5).armed) << "an operator command 5 s old arms nothing";
}

TEST(MotorIoStep, ControllerKilledLatchesAndItsRestartDoesNotMove) {
  Loop l;
  l.operator_sends(true, MissionPhase::Armed);
  l.operator_sends(true, MissionPhase::Running);
  ASSERT_NEAR(l.run(1.0).gate.left_rad_s, 2.0, 1e-9);
  l.control_alive = false;  // SIGKILL / SIGSTOP of control
  // Zero within the command timeout plus the stop ramp (2 rad/s at 10 rad/s^2: 0.2 s).
  const double stop_by = l.limits.command_timeout_s + 2.0 / l.limits.stop_decel_rad_s2 + 0.02;
  auto out = l.run(stop_by);
  EXPECT_EQ(out.gate.left_rad_s, 0.0);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::CommandStale);
  l.control_alive = true;  // restarted by systemd, or SIGCONT: fresh commands again
  out = l.run(30.0);
  EXPECT_EQ(out.gate.left_rad_s, 0.0) << "a returning controller never restarts motion";
  EXPECT_TRUE(out.latched);
  // The operator resumes; guidance accepts: motion again.
  l.operator_sends(true, MissionPhase::Running);
  out = l.run(1.0);
  EXPECT_FALSE(out.latched);
  EXPECT_NEAR(out.gate.left_rad_s, 2.0, 1e-9);
}

TEST(MotorIoStep, GuidanceSilentLatchesAndTheSameOldCommandCannotReArm) {
  Loop l;
  l.operator_sends(true, MissionPhase::Armed);
  l.operator_sends(true, MissionPhase::Running);
  l.run(1.0);
  l.guidance_alive = false;
  auto out = l.run(l.rules.status_timeout_s + 0.5);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::StatusStale);
  EXPECT_EQ(out.gate.left_rad_s, 0.0);
  // Guidance comes back still saying Running with the old accepted command id: no motion.
  l.guidance_alive = true;
  out = l.run(5.0);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.gate.left_rad_s, 0.0);
}

TEST(MotorIoStep, DriverFaultAndLostFeedbackLatch) {
  Loop l;
  l.operator_sends(true, MissionPhase::Armed);
  l.operator_sends(true, MissionPhase::Running);
  l.run(0.5);
  l.core.on_feedback(l.t, "overcurrent");
  auto out = l.core.step(l.t, kDt);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::DriverFault);

  Loop f;
  f.operator_sends(true, MissionPhase::Armed);
  f.operator_sends(true, MissionPhase::Running);
  f.run(0.5);
  f.feedback_alive = false;
  out = f.run(f.rules.feedback_timeout_s + 0.1);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::FeedbackLost);
}

TEST(MotorIoStep, GeofenceLatchesOutsideRegionPlusMargin) {
  tp::drive::Fence fence;
  fence.enabled = true;
  fence.region = {0.0, 6.0, 0.0, 3.7};
  fence.margin_m = 0.3;
  Loop l(fence);
  l.core.on_pose(1.0, 1.0, true, l.t);
  l.operator_sends(true, MissionPhase::Armed);
  l.operator_sends(true, MissionPhase::Running);
  EXPECT_TRUE(l.run(0.1).armed);
  l.core.on_pose(6.2, 1.0, true, l.t);  // inside the margin
  EXPECT_FALSE(l.run(0.1).latched);
  l.core.on_pose(6.31, 1.0, true, l.t);
  const auto out = l.core.step(l.t, kDt);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::Geofence);
  // Not even a fresh arm moves it while outside.
  l.operator_sends(true, MissionPhase::Running);
  l.core.on_pose(6.31, 1.0, true, l.t);
  EXPECT_FALSE(l.run(0.5).armed);
}

// The fence looks ahead: inside region + margin but heading out fast enough to cross it within
// lookahead_s, the tracks stop now; the same pose at rest or heading inwards is fine.
TEST(MotorIoStep, GeofenceStopsBeforeTheVehicleReachesTheMargin) {
  tp::drive::Fence fence;
  fence.enabled = true;
  fence.region = {0.0, 6.0, 0.0, 3.7};
  fence.margin_m = 0.3;
  fence.lookahead_s = 0.5;
  Loop l(fence);
  l.core.on_pose(1.0, 1.0, true, l.t);
  l.operator_sends(true, MissionPhase::Armed);
  l.operator_sends(true, MissionPhase::Running);
  EXPECT_TRUE(l.run(0.1).armed);
  l.core.on_pose(6.25, 1.0, true, l.t, 3.14159, 0.1);  // heading back in
  EXPECT_FALSE(l.run(0.1).latched);
  l.core.on_pose(6.25, 1.0, true, l.t, 0.0, 0.05);  // 2.5 cm ahead: 6.275 m, inside
  EXPECT_FALSE(l.run(0.1).latched);
  l.core.on_pose(6.25, 1.0, true, l.t, 0.0, 0.2);  // 0.1 m ahead: 6.35 m, outside
  const auto out = l.core.step(l.t, kDt);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.cause, StopCause::Geofence);
}

TEST(MotorIoStep, NormalDisarmIsNoFaultButArmingAgainNeedsTheOperator) {
  Loop l;
  l.operator_sends(true, MissionPhase::Armed);
  l.run(0.1);
  l.phase = MissionPhase::Other;  // completed
  auto out = l.run(0.5);
  EXPECT_FALSE(out.armed);
  EXPECT_FALSE(out.latched);
  EXPECT_EQ(out.cause, StopCause::None);
  l.phase = MissionPhase::Armed;  // guidance says armed again, but no operator command
  EXPECT_FALSE(l.run(0.5).armed);
  l.operator_sends(true, MissionPhase::Armed);
  EXPECT_TRUE(l.run(0.1).armed);
}

TEST(MotorIoStep, FenceTreatsNonFiniteAsOutside) {
  tp::drive::Fence f;
  f.enabled = true;
  f.region = {0.0, 1.0, 0.0, 1.0};
  f.margin_m = 0;
  EXPECT_TRUE(f.inside(0.5, 0.5));
  EXPECT_FALSE(f.inside(std::nan(""), 0.5));
  EXPECT_FALSE(f.inside(0.5, INFINITY));
}

}  // namespace

// No operator command arms while control's TrackSpeedCommand writer has not matched: the latch
// says why, and the operator's next arm once it has matched arms.
TEST(MotorIoStep, NoArmingWhileControlIsUnmatched) {
  Loop l;
  l.core.set_unmatched("TrackSpeedCommand writer (control)");
  l.operator_sends(true, MissionPhase::Armed);
  auto out = l.run(0.5);
  EXPECT_FALSE(out.armed);
  EXPECT_TRUE(out.latched);
  EXPECT_EQ(out.reason,
            "arming held: not yet matched on the vehicle: TrackSpeedCommand writer (control)");
  EXPECT_FALSE(out.gate.enable);
  l.core.set_unmatched("");
  out = l.run(0.1);  // the same command, still fresh, arms once the writer has matched
  EXPECT_TRUE(out.armed);
  EXPECT_FALSE(out.latched);
}
