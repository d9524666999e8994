// The kinematic differential-drive mapping and the input checks the baselines share.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/track_command.hpp"

namespace {

using tp::baselines::check_inputs;
using tp::baselines::kinematic_track_command;
using tp::baselines::PathTrackingInputs;
using tp::baselines::wrap_rad;

constexpr double kB = 0.275, kR = 0.05;  // deploy/config/vehicle.yaml

TEST(KinematicDrive, MapsSpeedAndYawRateToSprockets) {
  // omega_L = (0.1 - 0.275 * 0.2) / 0.05 = 0.9, omega_R = (0.1 + 0.055) / 0.05 = 3.1.
  const auto c = kinematic_track_command(0.1, 0.2, kB, kR, 10.0);
  ASSERT_TRUE(c.valid) << c.reason;
  EXPECT_NEAR(c.left_rad_s, 0.9, 1e-12);
  EXPECT_NEAR(c.right_rad_s, 3.1, 1e-12);
  EXPECT_NEAR(c.curvature_1_m, 2.0, 1e-12);
  EXPECT_FALSE(c.speed_limited);
}

TEST(KinematicDrive, TurnInPlaceAndReverse) {
  const auto spin = kinematic_track_command(0.0, 1.0, kB, kR, 10.0);
  EXPECT_NEAR(spin.left_rad_s, -5.5, 1e-12);
  EXPECT_NEAR(spin.right_rad_s, 5.5, 1e-12);
  EXPECT_EQ(spin.curvature_1_m, 0.0);  // undefined at v = 0: reported as 0, never inf
  const auto back = kinematic_track_command(-0.1, 0.0, kB, kR, 10.0);
  EXPECT_NEAR(back.left_rad_s, -2.0, 1e-12);
  EXPECT_NEAR(back.right_rad_s, -2.0, 1e-12);
}

TEST(KinematicDrive, SaturationScalesBothAndKeepsTheTurnRadius) {
  // Unlimited: left (0.4 - 0.275) / 0.05 = 2.5, right 0.675 / 0.05 = 13.5 -> scale 10 / 13.5.
  const auto c = kinematic_track_command(0.4, 1.0, kB, kR, 10.0);
  ASSERT_TRUE(c.valid);
  EXPECT_TRUE(c.speed_limited);
  EXPECT_NEAR(c.right_rad_s, 10.0, 1e-12);
  EXPECT_NEAR(c.left_rad_s, 2.5 * 10.0 / 13.5, 1e-12);
  EXPECT_NEAR(c.left_rad_s / c.right_rad_s, 2.5 / 13.5, 1e-12);
}

TEST(KinematicDrive, BadInputGivesZeroWithReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& c :
       {kinematic_track_command(nan, 0, kB, kR, 10),
        kinematic_track_command(0.1, INFINITY, kB, kR, 10),
        kinematic_track_command(0.1, 0, 0.0, kR, 10), kinematic_track_command(0.1, 0, kB, -kR, 10),
        kinematic_track_command(0.1, 0, kB, kR, 0.0),
        kinematic_track_command(1e3, 0, kB, kR, 10)}) {
    EXPECT_FALSE(c.valid);
    EXPECT_FALSE(c.reason.empty());
    EXPECT_EQ(c.left_rad_s, 0.0);
    EXPECT_EQ(c.right_rad_s, 0.0);
  }
}

TEST(CheckInputs, NamesTheBadField) {
  PathTrackingInputs in;
  in.v_d_m_s = 0.1;
  EXPECT_EQ(check_inputs(in, "x"), "");
  in.psi_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(check_inputs(in, "rpp").find("rpp: input psi_rad is not finite"), std::string::npos);
  in.psi_rad = 0;
  in.yaw_rate_rad_s = 500;
  EXPECT_NE(check_inputs(in, "rpp").find("yaw_rate_rad_s"), std::string::npos);
  in.yaw_rate_rad_s = 0;
  in.v_d_m_s = -0.1;
  EXPECT_NE(check_inputs(in, "rpp").find("negative"), std::string::npos);
}

TEST(WrapRad, IntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_rad(1.5 * M_PI), -0.5 * M_PI, 1e-12);
  EXPECT_NEAR(wrap_rad(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_rad(M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_rad(6.0), 6.0 - 2 * M_PI, 1e-12);
}

}  // namespace
