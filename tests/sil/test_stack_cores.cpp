// The glue the in-process stack shares with the services, as cores: what fusion publishes
// (tp::estimation::FusionStep) and how guidance judges motor_io (tp::guidance::DriveWatch).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "estimation/fusion_step.hpp"
#include "guidance/drive_watch.hpp"

namespace {

using tp::estimation::FusionStep;
using tp::time::from_seconds;

const std::array<double, 9> kCov = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 4e-4};

FusionStep fusion() {
  return FusionStep(tp::vehicle::VehicleParams{}, tp::estimation::EkfParams{}, 10);
}

TEST(FusionStep, PublishesNothingBeforeTheFirstFix) {
  auto f = fusion();
  f.on_tracks(from_seconds(0.01), 1.0, 1.0);
  EXPECT_FALSE(f.publish_at(from_seconds(0.02)).has_value());
}

TEST(FusionStep, ValidOnlyAfterTenConsecutiveAcceptedFixes) {
  auto f = fusion();
  for (int i = 1; i <= 10; ++i) {
    f.on_fix(from_seconds(0.1 * i), 1.0, 2.0, 0.0, kCov);
    const auto n = f.publish_at(from_seconds(0.1 * i));
    ASSERT_TRUE(n.has_value());
    EXPECT_TRUE(n->estimate.valid) << i;
    EXPECT_EQ(n->valid, i >= 10) << "after " << i << " fixes";
  }
}

TEST(FusionStep, YawRateIsTheGyroLessBiasWhileFreshElseKinematic) {
  auto f = fusion();
  f.on_fix(from_seconds(0.0), 1.0, 2.0, 0.0, kCov);
  f.on_tracks(from_seconds(0.01), 0.0, 0.0);  // standing still: kinematic yaw rate 0
  f.on_gyro(from_seconds(0.01), 0.05);
  auto n = f.publish_at(from_seconds(0.05));
  ASSERT_TRUE(n.has_value());
  EXPECT_NEAR(n->yaw_rate_rad_s, 0.05 - n->estimate.gyro_bias_rad_s, 1e-12);
  EXPECT_GT(std::abs(n->yaw_rate_rad_s - n->estimate.yaw_rate_rad_s), 0.01);
  // The gyro stops: after kGyroFresh_s the kinematic rate is published.
  f.on_tracks(from_seconds(0.3), 0.0, 0.0);
  n = f.publish_at(from_seconds(0.01 + FusionStep::kGyroFresh_s + 0.01));
  ASSERT_TRUE(n.has_value());
  EXPECT_DOUBLE_EQ(n->yaw_rate_rad_s, n->estimate.yaw_rate_rad_s);
}

TEST(DriveWatch, ALatchCountsOnlyAfterTheGraceSinceRunningStarted) {
  tp::guidance::DriveWatch w(1.0, 0.5);
  tp::guidance::StepExtras x;
  w.on_odometry(true, 0.0);  // motor_io latched since its start
  w.judge(5.0, false, x);
  EXPECT_TRUE(x.drive_stopped) << "latched for 5 s (not running: the executor ignores it)";
  w.judge(5.05, true, x);  // the operator's start: motor_io needs a status cycle to arm
  EXPECT_FALSE(x.drive_stopped);
  w.on_odometry(false, 5.06);
  w.judge(5.1, true, x);
  EXPECT_FALSE(x.drive_stopped);
  w.on_odometry(true, 8.0);  // a fault stop while running
  w.judge(8.4, true, x);
  EXPECT_FALSE(x.drive_stopped);
  w.judge(8.6, true, x);
  EXPECT_TRUE(x.drive_stopped);
}

TEST(DriveWatch, SilentAfterTheOdometryTimeout) {
  tp::guidance::DriveWatch w(1.0);
  tp::guidance::StepExtras x;
  w.judge(0.0, false, x);
  EXPECT_TRUE(x.drive_silent) << "never heard";
  w.on_odometry(false, 1.0);
  w.judge(2.0, true, x);
  EXPECT_FALSE(x.drive_silent);
  w.judge(2.01, true, x);
  EXPECT_TRUE(x.drive_silent);
}

TEST(DriveWatch, AtNTimesRealTimeTheLimitsHoldInWallTime) {
  tp::guidance::DriveWatch w(1.0, 0.5);
  w.set_wall_scale(3.0);  // free-running simulation at 3x: 3 clock seconds per wall second
  tp::guidance::StepExtras x;
  w.on_odometry(false, 10.0);
  w.judge(12.9, true, x);
  EXPECT_FALSE(x.drive_silent) << "2.9 clock s = 0.97 wall s";
  w.judge(13.1, true, x);
  EXPECT_TRUE(x.drive_silent);
  w.on_odometry(true, 13.1);
  w.judge(14.5, true, x);
  EXPECT_FALSE(x.drive_stopped) << "latched 1.4 clock s = 0.47 wall s";
  w.judge(14.7, true, x);
  EXPECT_TRUE(x.drive_stopped);
  w.set_wall_scale(0.2);  // below real time: never tighter than the limits themselves
  w.on_odometry(false, 20.0);
  w.judge(20.9, true, x);
  EXPECT_FALSE(x.drive_silent);
}

}  // namespace
