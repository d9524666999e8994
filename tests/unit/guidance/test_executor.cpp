// The mission state machine: transitions, refusals with their reasons, nav and link loss.
#include <gtest/gtest.h>

#include <cmath>

#include "guidance/executor.hpp"

namespace tg = tp::guidance;
using tg::Command;
using tg::State;

namespace {

tg::Mission line() {
  tg::Mission m;
  m.id = "line";
  m.waypoints = {{0, 0, 0.1}, {1, 0, 0.1}};
  return m;
}

tg::MissionExecutor make(const std::string& nav_policy = "pause") {
  tg::ExecutorParams p;
  p.nav_loss_policy = nav_policy;
  return tg::MissionExecutor(tg::GuidanceParams{}, p);
}

// An executor with `line` loaded and started at the path's start.
tg::MissionExecutor running(const std::string& nav_policy = "pause") {
  auto ex = make(nav_policy);
  EXPECT_TRUE(ex.load(line()).accepted);
  EXPECT_TRUE(ex.command(Command::Arm, true).accepted);
  EXPECT_TRUE(ex.command(Command::Start, true).accepted);
  return ex;
}

}  // namespace

TEST(Executor, HappyPathToCompletion) {
  auto ex = make();
  EXPECT_EQ(ex.state(), State::Idle);
  auto out = ex.step(0, 0, 0, true, 0.1);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.reference.speed_m_s, 0.0);

  const auto r = ex.load(line());
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.reason, "loaded mission 'line' (2 way points, 1 m, tangent_los)");
  EXPECT_EQ(ex.state(), State::Loaded);
  ASSERT_NE(ex.mission(), nullptr);
  EXPECT_EQ(ex.mission()->id, "line");

  EXPECT_TRUE(ex.command(Command::Arm, false).accepted);  // arming needs no navigation
  EXPECT_EQ(ex.state(), State::Armed);
  out = ex.step(0.2, 0.1, 0.3, true, 0.1);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.reference.speed_m_s, 0.0);
  EXPECT_DOUBLE_EQ(out.reference.heading_rad, 0.3);   // holds the current yaw
  EXPECT_NEAR(out.status.cross_track_m, 0.1, 1e-12);  // the operator still sees the error

  EXPECT_TRUE(ex.command(Command::Start, true).accepted);
  EXPECT_EQ(ex.state(), State::Running);
  out = ex.step(0.5, 0.0, 0.0, true, 0.1);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.state, State::Running);
  EXPECT_NEAR(out.reference.speed_m_s, 0.1, 1e-12);
  EXPECT_NEAR(out.status.progress, 0.5, 1e-12);

  out = ex.step(1.01, 0.0, 0.0, true, 0.1);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.state, State::Completed);
  EXPECT_EQ(ex.reason(), "completed");
  EXPECT_EQ(out.reference.speed_m_s, 0.0);
  EXPECT_TRUE(out.status.complete);
}

TEST(Executor, RefusalsNameTheReason) {
  auto ex = make();
  EXPECT_EQ(ex.command(Command::Arm, true).reason, "arm: no mission loaded");
  EXPECT_EQ(ex.command(Command::Start, true).reason, "start: not armed");
  EXPECT_EQ(ex.command(Command::Disarm, true).reason, "disarm: no mission loaded");
  ex.load(line());
  const auto start = ex.command(Command::Start, true);
  EXPECT_FALSE(start.accepted);
  EXPECT_EQ(start.reason, "start: not armed");
  EXPECT_EQ(ex.command(Command::Pause, true).reason, "pause: not running");
  EXPECT_EQ(ex.command(Command::Resume, true).reason, "resume: not paused");
  EXPECT_EQ(ex.command(Command::Abort, true).reason, "abort: nothing to abort (loaded)");
  ex.command(Command::Arm, true);
  const auto no_nav = ex.command(Command::Start, false);
  EXPECT_FALSE(no_nav.accepted);
  EXPECT_EQ(no_nav.reason, "start: no valid navigation yet");
  EXPECT_EQ(ex.state(), State::Armed);
  ex.command(Command::Start, true);
  EXPECT_EQ(ex.command(Command::Arm, true).reason, "arm: mission running");
  EXPECT_EQ(ex.command(Command::Disarm, true).reason,
            "disarm: mission running (pause or abort first)");
  const auto reload = ex.load(line());
  EXPECT_FALSE(reload.accepted);
  EXPECT_EQ(reload.reason, "load: mission 'line' is running (pause or abort it first)");
  EXPECT_EQ(ex.state(), State::Running);
}

TEST(Executor, RejectedLoadKeepsTheCurrentMission) {
  auto ex = make();
  ex.load(line());
  auto bad = line();
  bad.id = "bad";
  bad.waypoints[1] = bad.waypoints[0];
  const auto r = ex.load(bad);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason,
            "load: mission 'bad': waypoint 1: zero-length segment from waypoint 0 "
            "(same position)");
  EXPECT_EQ(ex.state(), State::Loaded);
  EXPECT_EQ(ex.mission()->id, "line");
}

TEST(Executor, RepeatedCommandsAreAcceptedNoOps) {
  auto ex = running();
  const auto r = ex.command(Command::Start, true);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.reason, "start: already running");
  EXPECT_TRUE(ex.command(Command::Pause, true).accepted);
  EXPECT_EQ(ex.command(Command::Pause, true).reason, "pause: already paused");
  EXPECT_EQ(ex.state(), State::Paused);
}

TEST(Executor, PauseHoldsThenResumeContinues) {
  auto ex = running();
  ex.step(0.3, 0.0, 0.0, true, 0.1);
  EXPECT_TRUE(ex.command(Command::Pause, true).accepted);
  EXPECT_EQ(ex.reason(), "paused by operator");
  auto out = ex.step(0.4, 0.0, 0.0, true, 0.1);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.reference.speed_m_s, 0.0);
  EXPECT_EQ(ex.command(Command::Start, true).reason, "start: paused (use resume)");
  EXPECT_EQ(ex.command(Command::Resume, false).reason, "resume: no valid navigation");
  EXPECT_TRUE(ex.command(Command::Resume, true).accepted);
  out = ex.step(0.6, 0.0, 0.0, true, 0.1);
  EXPECT_TRUE(out.active);
  EXPECT_NEAR(out.status.along_track_m, 0.6, 1e-12);
  EXPECT_EQ(out.reference.heading_rate_rad_s, 0.0);  // no rate kick from the gap
}

TEST(Executor, AbortThenRearmRestartsFromTheFirstWaypoint) {
  auto m = line();
  m.waypoints.push_back({1, 1, 0.1});  // an L: 1 m along +x, 1 m along +y
  auto ex = make();
  ex.load(m);
  ex.command(Command::Arm, true);
  ex.command(Command::Start, true);
  EXPECT_EQ(ex.step(1.0, 0.2, 1.5, true, 0.1).status.segment, 1u);
  EXPECT_TRUE(ex.command(Command::Abort, true).accepted);
  EXPECT_EQ(ex.state(), State::Aborted);
  EXPECT_EQ(ex.reason(), "aborted by operator");
  EXPECT_FALSE(ex.step(1.0, 0.3, 1.5, true, 0.1).active);
  EXPECT_EQ(ex.command(Command::Start, true).reason, "start: not armed");
  EXPECT_TRUE(ex.command(Command::Arm, true).accepted);
  EXPECT_TRUE(ex.command(Command::Start, true).accepted);
  const auto out = ex.step(0.1, 0.0, 0.0, true, 0.1);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.status.segment, 0u);  // a fresh run, not still on segment 1
  EXPECT_NEAR(out.status.progress, 0.05, 1e-12);
}

TEST(Executor, DisarmReturnsToLoadedAndLoadWhilePausedReplaces) {
  auto ex = make();
  ex.load(line());
  ex.command(Command::Arm, true);
  EXPECT_TRUE(ex.command(Command::Disarm, true).accepted);
  EXPECT_EQ(ex.state(), State::Loaded);
  EXPECT_EQ(ex.command(Command::Disarm, true).reason, "disarm: already disarmed");
  auto ex2 = running();
  ex2.command(Command::Pause, true);
  auto other = line();
  other.id = "other";
  EXPECT_TRUE(ex2.load(other).accepted);
  EXPECT_EQ(ex2.state(), State::Loaded);
  EXPECT_EQ(ex2.mission()->id, "other");
}

TEST(Executor, NavLossPausesByDefault) {
  auto ex = running("pause");
  ex.step(0.3, 0.0, 0.0, true, 0.1);
  const auto out = ex.step(0.35, 0.0, 0.0, false, 0.1);
  EXPECT_EQ(out.state, State::Paused);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.reference.speed_m_s, 0.0);
  EXPECT_EQ(ex.reason(), "nav lost while running");
  EXPECT_TRUE(ex.command(Command::Resume, true).accepted);  // progress kept
  EXPECT_NEAR(ex.step(0.4, 0.0, 0.0, true, 0.1).status.along_track_m, 0.4, 1e-12);
}

TEST(Executor, NavLossFailsWhenConfigured) {
  auto ex = running("fail");
  const auto out = ex.step(0.3, 0.0, 0.0, true, 0.1);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(ex.step(NAN, 0.0, 0.0, true, 0.1).state, State::Failed);  // non-finite = invalid
  EXPECT_EQ(ex.command(Command::Resume, true).reason, "resume: not paused");
  EXPECT_TRUE(ex.command(Command::Arm, true).accepted);
}

TEST(Executor, LinkLossStopPolicyPauses) {
  auto ex = running();  // line(): policy stop, timeout 5 s
  EXPECT_TRUE(ex.step(0.3, 0.0, 0.0, true, 0.1, 4.9).active);
  const auto out = ex.step(0.31, 0.0, 0.0, true, 0.1, 5.1);
  EXPECT_EQ(out.state, State::Paused);
  EXPECT_EQ(ex.reason(), "link lost: no operator contact for 5.1 s (timeout 5 s)");
}

TEST(Executor, LinkLossContinuePolicyKeepsRunning) {
  auto m = line();
  m.link_loss = tg::LinkLossPolicy::Continue;
  auto ex = make();
  ex.load(m);
  ex.command(Command::Arm, true);
  ex.command(Command::Start, true);
  EXPECT_TRUE(ex.step(0.3, 0.0, 0.0, true, 0.1, 1e6).active);
  EXPECT_EQ(ex.step(1.01, 0.0, 0.0, true, 0.1, INFINITY).state, State::Completed);
}

TEST(Executor, RejectsBadStepInputAndBadParams) {
  auto ex = running();
  EXPECT_THROW(ex.step(0, 0, 0, true, 0.0), std::invalid_argument);
  EXPECT_THROW(ex.step(0, 0, 0, true, NAN), std::invalid_argument);
  EXPECT_THROW(ex.step(0, 0, 0, true, 0.1, NAN), std::invalid_argument);
  EXPECT_THROW(ex.step(0, 0, 0, true, 0.1, -1), std::invalid_argument);
  tg::ExecutorParams p;
  p.nav_loss_policy = "drift";
  EXPECT_THROW(tg::MissionExecutor(tg::GuidanceParams{}, p), tp::params::ParamError);
}

TEST(Executor, CommandNamesRoundTrip) {
  for (Command c : {Command::Arm, Command::Disarm, Command::Start, Command::Pause, Command::Resume,
                    Command::Abort}) {
    EXPECT_EQ(tg::parse_command(tg::to_string(c)), c);
  }
  EXPECT_FALSE(tg::parse_command("launch").has_value());
  EXPECT_STREQ(tg::to_string(State::Completed), "completed");
}

// The typed causes of self-stops: the station reads these, never the prose.
TEST(Executor, StopsCarryTypedCauses) {
  auto ex = running();
  EXPECT_EQ(ex.cause(), tg::Cause::None);
  ex.step(0.1, 0, 0, false, 0.1);
  EXPECT_EQ(ex.state(), State::Paused);
  EXPECT_EQ(ex.cause(), tg::Cause::NavLost);
  EXPECT_TRUE(ex.command(Command::Resume, true).accepted);
  EXPECT_EQ(ex.cause(), tg::Cause::None);
  ex.step(0.1, 0, 0, true, 0.1, 100.0);  // the mission's link-loss timeout is 5 s
  EXPECT_EQ(ex.cause(), tg::Cause::LinkLost);
  EXPECT_TRUE(ex.command(Command::Abort, true).accepted);
  EXPECT_EQ(ex.cause(), tg::Cause::Operator);
}

TEST(Executor, DriveLatchedOrSilentPausesUntilResumed) {
  auto ex = running();
  tg::StepExtras e;
  e.drive_stopped = true;
  auto out = ex.step(0.1, 0, 0, true, 0.1, 0.0, e);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(ex.state(), State::Paused);
  EXPECT_EQ(ex.cause(), tg::Cause::Drive);
  // The drive clears by itself: still paused, the operator resumes.
  out = ex.step(0.1, 0, 0, true, 0.1);
  EXPECT_EQ(ex.state(), State::Paused);
  EXPECT_TRUE(ex.command(Command::Resume, true).accepted);
  e = {};
  e.drive_silent = true;
  ex.step(0.1, 0, 0, true, 0.1, 0.0, e);
  EXPECT_EQ(ex.cause(), tg::Cause::DriveSilent);
}

TEST(Executor, HoldsAtTheRegionBoundaryAndRefusesToResumeOutside) {
  auto ex = running();
  const tg::OperatingRegion region{-1.0, 0.5, -1.0, 1.0};
  tg::StepExtras e;
  e.region = &region;
  EXPECT_TRUE(ex.step(0.4, 0, 0, true, 0.1, 0.0, e).active);
  const auto out = ex.step(0.51, 0, 0, true, 0.1, 0.0, e);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.reference.speed_m_s, 0.0);
  EXPECT_EQ(ex.cause(), tg::Cause::Geofence);
  const auto r = ex.command(Command::Resume, true);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("outside the operating region"), std::string::npos) << r.reason;
  EXPECT_TRUE(ex.command(Command::Abort, true).accepted);
}

TEST(Executor, NoProgressForTheWindowFailsAsImmobilised) {
  tg::ExecutorParams p;
  p.immobile_window_s = 20;
  p.immobile_min_progress = 0.2;
  tg::MissionExecutor ex(tg::GuidanceParams{}, p);
  ASSERT_TRUE(ex.load(line()).accepted);
  ASSERT_TRUE(ex.command(Command::Arm, true).accepted);
  ASSERT_TRUE(ex.command(Command::Start, true).accepted);
  // Tracks turning, vehicle stuck at the start (the soil c -50 % case).
  double t = 0;
  for (; t < 19.9 && ex.state() == State::Running; t += 0.1) ex.step(0.0, 0, 0, true, 0.1);
  EXPECT_EQ(ex.state(), State::Running) << "not before the window is over";
  for (; t < 21 && ex.state() == State::Running; t += 0.1) ex.step(0.0, 0, 0, true, 0.1);
  EXPECT_EQ(ex.state(), State::Failed);
  EXPECT_EQ(ex.cause(), tg::Cause::Immobilised);
  EXPECT_NE(ex.reason().find("immobilised"), std::string::npos) << ex.reason();
}

TEST(Executor, SlipAboveTheLimitForTheWindowFailsAsImmobilised) {
  tg::ExecutorParams p;
  p.immobile_window_s = 5;
  p.immobile_max_slip = 0.4;
  tg::MissionExecutor ex(tg::GuidanceParams{}, p);
  ASSERT_TRUE(ex.load(line()).accepted);
  ASSERT_TRUE(ex.command(Command::Arm, true).accepted);
  ASSERT_TRUE(ex.command(Command::Start, true).accepted);
  tg::StepExtras e;
  e.slip = 0.35;  // below the limit: runs on while moving
  double x = 0;
  for (int i = 0; i < 60; ++i) ex.step(x += 0.01, 0, 0, true, 0.1, 0.0, e);
  EXPECT_EQ(ex.state(), State::Running);
  e.slip = 0.5;
  for (int i = 0; i < 60 && ex.state() == State::Running; ++i) {
    ex.step(x += 0.001, 0, 0, true, 0.1, 0.0, e);
  }
  EXPECT_EQ(ex.state(), State::Failed);
  EXPECT_EQ(ex.cause(), tg::Cause::Immobilised);
}

// Arm, Start and Resume wait for the vehicle's own peers (fusion, control, motor_io) to have
// matched on the bus; Pause, Abort and Disarm never do.
TEST(Executor, ArmStartResumeAreRefusedWhileAVehiclePeerIsUnmatched) {
  auto ex = make();
  ASSERT_TRUE(ex.load(line()).accepted);
  const std::string missing = "GuidanceReference reader (control)";
  auto r = ex.command(Command::Arm, true, missing);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "arm: not yet matched on the vehicle: " + missing);
  EXPECT_EQ(ex.state(), State::Loaded);
  ASSERT_TRUE(ex.command(Command::Arm, true).accepted);
  r = ex.command(Command::Start, true, missing);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(ex.state(), State::Armed);
  ASSERT_TRUE(ex.command(Command::Start, true).accepted);
  EXPECT_TRUE(ex.command(Command::Pause, true, missing).accepted);
  EXPECT_FALSE(ex.command(Command::Resume, true, missing).accepted);
  EXPECT_EQ(ex.state(), State::Paused);
  EXPECT_TRUE(ex.command(Command::Abort, true, missing).accepted);
  EXPECT_EQ(ex.state(), State::Aborted);
}
