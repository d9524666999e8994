// CommandGate: speed clamp, acceleration ramp, stale timeout, disarm stop, rejected commands.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "drive/command_gate.hpp"
#include "drive/driver.hpp"
#include "params/params.hpp"

using tp::drive::CommandGate;
using tp::drive::DriveLimits;
using tp::drive::GateOutput;
using tp::drive::GateState;

namespace {

// max 10 rad/s, accel 20 rad/s^2 (2 rad/s per 0.1 s step), timeout 0.5 s, stop 10 rad/s^2.
DriveLimits limits() {
  DriveLimits l;
  l.max_speed_rad_s = 10.0;
  l.max_accel_rad_s2 = 20.0;
  l.command_timeout_s = 0.5;
  l.stop_decel_rad_s2 = 10.0;
  return l;
}

CommandGate armed_gate() {
  CommandGate g(limits());
  g.set_armed(true);
  return g;
}

}  // namespace

TEST(CommandGate, StartsDisarmedAndRejectsCommands) {
  CommandGate g(limits());
  GateOutput out = g.step(0.0, 0.1);
  EXPECT_EQ(out.state, GateState::Disarmed);
  EXPECT_FALSE(out.enable);
  EXPECT_EQ(out.left_rad_s, 0.0);
  const auto v = g.on_command(1.0, 1.0, 0.0);
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.reason, "disarmed");
}

TEST(CommandGate, ArmedWithoutCommandIsIdleAtZero) {
  CommandGate g = armed_gate();
  const GateOutput out = g.step(0.0, 0.1);
  EXPECT_EQ(out.state, GateState::Idle);
  EXPECT_TRUE(out.enable);
  EXPECT_EQ(out.left_rad_s, 0.0);
  EXPECT_EQ(out.right_rad_s, 0.0);
}

TEST(CommandGate, AccelerationRamp) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(5.0, 5.0, 0.0).accepted);
  GateOutput out = g.step(0.1, 0.1);
  EXPECT_EQ(out.state, GateState::Active);
  EXPECT_NEAR(out.left_rad_s, 2.0, 1e-12);
  EXPECT_NE(out.reason.find("acceleration limited"), std::string::npos);
  out = g.step(0.2, 0.1);
  EXPECT_NEAR(out.left_rad_s, 4.0, 1e-12);
  out = g.step(0.3, 0.1);
  EXPECT_DOUBLE_EQ(out.left_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(out.right_rad_s, 5.0);
  EXPECT_EQ(out.reason, "");
}

TEST(CommandGate, RampKeepsTheTrackRatio) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(2.0, 4.0, 0.0).accepted);
  const GateOutput out = g.step(0.1, 0.1);  // the right track limits: both move half-way
  EXPECT_NEAR(out.left_rad_s, 1.0, 1e-12);
  EXPECT_NEAR(out.right_rad_s, 2.0, 1e-12);
}

TEST(CommandGate, SpeedIsClampedKeepingTheRatio) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(20.0, -10.0, 0.0).accepted);
  GateOutput out;
  for (int k = 1; k <= 10; ++k) out = g.step(0.05 * k, 0.05);
  EXPECT_NEAR(out.left_rad_s, 10.0, 1e-12);
  EXPECT_NEAR(out.right_rad_s, -5.0, 1e-12);
  EXPECT_NE(out.reason.find("speed clamped"), std::string::npos);
}

TEST(CommandGate, StaleCommandRampsToZero) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(5.0, 5.0, 0.0).accepted);
  GateOutput out;
  for (int k = 1; k <= 5; ++k) out = g.step(0.1 * k, 0.1);
  EXPECT_EQ(out.state, GateState::Active);  // age 0.5 s is not yet > 0.5 s
  EXPECT_DOUBLE_EQ(out.left_rad_s, 5.0);
  out = g.step(0.6, 0.1);
  EXPECT_EQ(out.state, GateState::Stale);
  EXPECT_TRUE(out.enable);
  EXPECT_NEAR(out.left_rad_s, 4.0, 1e-12);  // 10 rad/s^2 * 0.1 s
  EXPECT_NE(out.reason.find("stale"), std::string::npos);
  for (int k = 7; k <= 12; ++k) out = g.step(0.1 * k, 0.1);
  EXPECT_EQ(out.state, GateState::Stale);
  EXPECT_DOUBLE_EQ(out.left_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(out.right_rad_s, 0.0);
  // A fresh command resumes.
  ASSERT_TRUE(g.on_command(1.0, 1.0, 1.2).accepted);
  out = g.step(1.3, 0.1);
  EXPECT_EQ(out.state, GateState::Active);
  EXPECT_DOUBLE_EQ(out.left_rad_s, 1.0);
}

TEST(CommandGate, DisarmStopsAtTheStopDeceleration) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(3.0, 3.0, 0.0).accepted);
  g.step(0.1, 0.1);
  GateOutput out = g.step(0.2, 0.1);
  ASSERT_DOUBLE_EQ(out.left_rad_s, 3.0);
  g.set_armed(false);
  EXPECT_FALSE(g.on_command(3.0, 3.0, 0.2).accepted);
  out = g.step(0.3, 0.1);
  EXPECT_EQ(out.state, GateState::Stopping);
  EXPECT_TRUE(out.enable);
  EXPECT_NEAR(out.left_rad_s, 2.0, 1e-12);
  out = g.step(0.4, 0.1);
  EXPECT_EQ(out.state, GateState::Stopping);
  EXPECT_NEAR(out.left_rad_s, 1.0, 1e-12);
  out = g.step(0.5, 0.1);  // 3 rad/s at 10 rad/s^2: stopped after 0.3 s
  EXPECT_EQ(out.state, GateState::Disarmed);
  EXPECT_FALSE(out.enable);
  EXPECT_EQ(out.left_rad_s, 0.0);
  EXPECT_EQ(out.right_rad_s, 0.0);
}

TEST(CommandGate, ArmingClearsTheHeldCommand) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(3.0, 3.0, 0.0).accepted);
  g.step(0.1, 0.1);
  g.set_armed(false);
  g.step(0.2, 0.1);
  g.set_armed(true);
  GateOutput out = g.step(0.3, 0.1);
  EXPECT_EQ(out.state, GateState::Idle);  // not Active on the old command
  EXPECT_NEAR(out.left_rad_s, 0.0, 1e-12);
  // A command stamped before arming (t = 0.2) is refused; a new one is taken.
  const auto old = g.on_command(3.0, 3.0, 0.1);
  EXPECT_FALSE(old.accepted);
  EXPECT_TRUE(g.on_command(3.0, 3.0, 0.3).accepted);
  EXPECT_EQ(g.step(0.4, 0.1).state, GateState::Active);
}

TEST(CommandGate, RejectsBadCommands) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CommandGate g = armed_gate();
  EXPECT_FALSE(g.on_command(nan, 1.0, 0.0).accepted);
  EXPECT_FALSE(g.on_command(1.0, inf, 0.0).accepted);
  EXPECT_FALSE(g.on_command(1.0, 1.0, nan).accepted);
  EXPECT_NE(g.on_command(nan, 1.0, 0.0).reason.find("not finite"), std::string::npos);
  EXPECT_EQ(g.step(0.0, 0.1).state, GateState::Idle);  // nothing was taken
  ASSERT_TRUE(g.on_command(1.0, 1.0, 0.05).accepted);
  const auto older = g.on_command(2.0, 2.0, 0.04);
  EXPECT_FALSE(older.accepted);
  EXPECT_NE(older.reason.find("older"), std::string::npos);
  EXPECT_TRUE(g.on_command(1.5, 1.5, 0.05).accepted);  // same stamp replaces
  const auto future = g.on_command(1.0, 1.0, 0.0 + 0.5 + 0.01);
  EXPECT_FALSE(future.accepted);
  EXPECT_NE(future.reason.find("future"), std::string::npos);
  const GateOutput out = g.step(0.1, 0.1);
  EXPECT_DOUBLE_EQ(out.left_rad_s, 1.5);
}

TEST(CommandGate, InvalidTimeHoldsTheOutput) {
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(1.0, 1.0, 0.0).accepted);
  g.step(0.1, 0.1);
  const GateOutput out = g.step(std::nan(""), 0.1);
  EXPECT_DOUBLE_EQ(out.left_rad_s, 1.0);
  EXPECT_NE(out.reason.find("invalid time"), std::string::npos);
  EXPECT_DOUBLE_EQ(g.step(0.2, -1.0).left_rad_s, 1.0);
  EXPECT_TRUE(std::isfinite(g.last_output().right_rad_s));
}

TEST(DriveLimits, DeclareAndValidate) {
  DriveLimits l;
  tp::params::Registry r;
  l.declare(r, "drive.");
  EXPECT_EQ(r.names().size(), 4u);
  r.set("drive.command_timeout_s", "0.25");
  EXPECT_DOUBLE_EQ(l.command_timeout_s, 0.25);
  EXPECT_THROW(r.set("drive.max_speed_rad_s", "0"), tp::params::ParamError);
  l.stop_decel_rad_s2 = 0.0;
  EXPECT_THROW(l.validate(), tp::params::ParamError);
  EXPECT_THROW(CommandGate{l}, tp::params::ParamError);
  l = DriveLimits{};
  l.max_accel_rad_s2 = std::nan("");
  EXPECT_THROW(l.validate(), tp::params::ParamError);
}

namespace {

// A driver that records what it is told: the interface is implementable as declared.
class RecordingDriver : public tp::drive::MotorDriver {
 public:
  void command(double left_rad_s, double right_rad_s, bool enable) override {
    calls.push_back({left_rad_s, right_rad_s, enable});
  }
  std::vector<tp::drive::Feedback> read() override {
    tp::drive::Feedback f;
    f.stamp_ns = 1'000'000'000;
    f.left_rad_s = calls.empty() ? 0.0 : calls.back().left;
    return {f};
  }
  std::string name() const override { return "recording"; }
  std::uint32_t counts_per_rev() const override { return 4096; }
  double command_timeout_s() const override { return 0.2; }
  struct Call {
    double left, right;
    bool enable;
  };
  std::vector<Call> calls;
};

}  // namespace

TEST(MotorDriver, GateOutputDrivesADriver) {
  RecordingDriver d;
  tp::drive::MotorDriver& driver = d;
  CommandGate g = armed_gate();
  ASSERT_TRUE(g.on_command(1.0, 1.5, 0.0).accepted);
  const GateOutput out = g.step(0.1, 0.1);
  driver.command(out.left_rad_s, out.right_rad_s, out.enable);
  ASSERT_EQ(d.calls.size(), 1u);
  EXPECT_DOUBLE_EQ(d.calls[0].right, 1.5);
  EXPECT_TRUE(d.calls[0].enable);
  EXPECT_DOUBLE_EQ(driver.read().at(0).left_rad_s, 1.0);
  EXPECT_EQ(driver.name(), "recording");
}
