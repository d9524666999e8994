// LOS guidance + kinematic track-speed law: psidot_cmd = k (psi_d - psi) + psidot_d.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/los_kinematic.hpp"

namespace {

using tp::baselines::LosKinematic;
using tp::baselines::LosKinematicParams;
using tp::baselines::PathTrackingInputs;

PathTrackingInputs ref(double psi_d, double psi, double rate_d) {
  PathTrackingInputs in;
  in.v_d_m_s = 0.1;
  in.psi_d_rad = psi_d;
  in.psi_rad = psi;
  in.psi_rate_d_rad_s = rate_d;
  return in;
}

TEST(LosKinematic, HandComputedCommand) {
  LosKinematic law(LosKinematicParams{}, tp::vehicle::VehicleParams{});
  // psidot = 1 * 0.2 + 0.05 = 0.25; omega = (0.1 -/+ 0.275 * 0.25) / 0.05 = 0.625 / 3.375.
  const auto c = law.update(ref(0.2, 0.0, 0.05), 0.05);
  ASSERT_TRUE(c.valid) << c.reason;
  EXPECT_NEAR(c.yaw_rate_cmd_rad_s, 0.25, 1e-12);
  EXPECT_NEAR(c.left_rad_s, 0.625, 1e-12);
  EXPECT_NEAR(c.right_rad_s, 3.375, 1e-12);
}

TEST(LosKinematic, HeadingErrorIsWrapped) {
  LosKinematicParams p;
  p.use_rate_feedforward = false;
  LosKinematic law(p, tp::vehicle::VehicleParams{});
  // 3.0 - (-3.0) = 6.0 rad is -0.283 rad the short way round.
  EXPECT_NEAR(law.update(ref(3.0, -3.0, 0.5), 0.05).yaw_rate_cmd_rad_s, 6.0 - 2 * M_PI, 1e-12);
}

TEST(LosKinematic, YawRateLimit) {
  LosKinematicParams p;
  p.k_heading_1_s = 10.0;
  LosKinematic law(p, tp::vehicle::VehicleParams{});
  const auto c = law.update(ref(0.2, 0.0, 0.0), 0.05);  // asks 2 rad/s, limit 1
  EXPECT_TRUE(c.rate_limited);
  EXPECT_NEAR(c.yaw_rate_cmd_rad_s, 2.0, 1e-12);
  EXPECT_NEAR(c.right_rad_s, (0.1 + 0.275) / 0.05, 1e-12);
}

TEST(LosKinematic, BadInputGivesZeroWithReason) {
  LosKinematic law(LosKinematicParams{}, tp::vehicle::VehicleParams{});
  auto in = ref(0.2, 0.0, 0.0);
  in.psi_d_rad = std::numeric_limits<double>::quiet_NaN();
  auto c = law.update(in, 0.05);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.reason.find("psi_d_rad"), std::string::npos);
  EXPECT_EQ(c.left_rad_s, 0.0);
  c = law.update(ref(0, 0, 0), std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(c.valid);
}

TEST(LosKinematicParams, ANeverTurningLawIsRefused) {
  LosKinematicParams p;
  p.k_heading_1_s = 0.0;
  p.use_rate_feedforward = false;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  tp::vehicle::VehicleParams bad;
  bad.sprocket_radius_m = -1;
  EXPECT_THROW(LosKinematic(LosKinematicParams{}, bad), tp::params::ParamError);
}

}  // namespace
