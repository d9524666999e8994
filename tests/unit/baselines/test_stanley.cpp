// Stanley: heading error plus atan(k e / (k_soft + v)), curvature feed-forward, limits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/stanley.hpp"
#include "guidance/mission.hpp"

namespace {

using tp::baselines::PathTrackingInputs;
using tp::baselines::Stanley;
using tp::baselines::StanleyParams;
using tp::guidance::Path;

PathTrackingInputs at(double x, double y, double yaw, double v, double s) {
  PathTrackingInputs in;
  in.v_d_m_s = 0.1;
  in.x_m = x;
  in.y_m = y;
  in.psi_rad = yaw;
  in.v_m_s = v;
  in.along_track_m = s;
  return in;
}

const Path kStraight({{0.0, 0.0, 0.1}, {10.0, 0.0, 0.1}});

TEST(Stanley, HandComputedCrossTrackCorrection) {
  Stanley st(StanleyParams{}, tp::vehicle::VehicleParams{}, kStraight);
  // e = 0.2 m left: delta = -atan(0.5 * 0.2 / (0.02 + 0.1)) = -atan(0.8333) = -0.694738 rad.
  const auto t = st.terms(at(1.0, 0.2, 0.0, 0.1, 1.0));
  EXPECT_NEAR(t.cross_track_m, 0.2, 1e-12);
  EXPECT_NEAR(t.heading_error_rad, 0.0, 1e-12);
  EXPECT_NEAR(t.delta_rad, -std::atan(0.1 / 0.12), 1e-12);
  const auto c = st.update(at(1.0, 0.2, 0.0, 0.1, 1.0), 0.05);
  ASSERT_TRUE(c.valid) << c.reason;
  const double rate = -0.6947382761967031;
  EXPECT_NEAR(c.yaw_rate_cmd_rad_s, rate, 1e-12);
  EXPECT_NEAR(c.left_rad_s, (0.1 - 0.275 * rate) / 0.05, 1e-9);   // 5.8211
  EXPECT_NEAR(c.right_rad_s, (0.1 + 0.275 * rate) / 0.05, 1e-9);  // -1.8211
  EXPECT_FALSE(c.rate_limited);
}

TEST(Stanley, HeadingErrorAlone) {
  Stanley st(StanleyParams{}, tp::vehicle::VehicleParams{}, kStraight);
  const auto c = st.update(at(1.0, 0.0, 0.1, 0.1, 1.0), 0.05);  // pointing 0.1 rad left
  EXPECT_NEAR(c.yaw_rate_cmd_rad_s, -0.1, 1e-12);
}

TEST(Stanley, CurvatureFeedForwardOnACircle) {
  // R = 1 m arc with way points every 10 deg; the blended tangent turns at 1/R along the arc.
  const Path arc(tp::guidance::arc_waypoints(0, 0, 1.0, -M_PI / 2, M_PI, M_PI / 18, 0.1));
  Stanley st(StanleyParams{}, tp::vehicle::VehicleParams{}, arc);
  const double s = 1.0;
  const auto p = arc.point_at(s);
  const auto in = at(p.x_m, p.y_m, arc.tangent_heading_rad(s, 0.3), 0.1, s);
  EXPECT_NEAR(st.terms(in).curvature_1_m, 1.0, 0.01);
  EXPECT_NEAR(st.update(in, 0.05).yaw_rate_cmd_rad_s, 0.1, 0.001);
  StanleyParams no_ff;
  no_ff.use_curvature_feedforward = false;
  Stanley plain(no_ff, tp::vehicle::VehicleParams{}, arc);
  EXPECT_NEAR(plain.update(in, 0.05).yaw_rate_cmd_rad_s, 0.0, 1e-9);
}

TEST(Stanley, AtRestWithoutSofteningTakesTheLimitAndClamps) {
  StanleyParams p;
  p.k_soft_m_s = 0.0;
  Stanley st(p, tp::vehicle::VehicleParams{}, kStraight);
  const auto c = st.update(at(1.0, 0.2, 0.0, 0.0, 1.0), 0.05);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.yaw_rate_cmd_rad_s, -M_PI / 2, 1e-12);  // atan(+inf)
  EXPECT_TRUE(c.rate_limited);
  // Limited to -1 rad/s: left (0.1 + 0.275) / 0.05 = 7.5, right (0.1 - 0.275) / 0.05 = -3.5.
  EXPECT_NEAR(c.left_rad_s, 7.5, 1e-9);
  EXPECT_NEAR(c.right_rad_s, -3.5, 1e-9);
  // On the path and at rest: no correction, and no NaN from 0 / 0.
  const auto on = st.update(at(1.0, 0.0, 0.0, 0.0, 1.0), 0.05);
  EXPECT_NEAR(on.yaw_rate_cmd_rad_s, 0.0, 1e-12);
}

TEST(Stanley, BadInputGivesZeroWithReason) {
  Stanley st(StanleyParams{}, tp::vehicle::VehicleParams{}, kStraight);
  auto in = at(1, 0, 0, 0.1, 1);
  in.along_track_m = std::numeric_limits<double>::infinity();
  const auto c = st.update(in, 0.05);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.reason.find("along_track_m"), std::string::npos);
  EXPECT_EQ(c.right_rad_s, 0.0);
  EXPECT_FALSE(st.update(at(1, 0, 0, 0.1, 1), -1.0).valid);
}

TEST(StanleyParams, Validated) {
  StanleyParams p;
  p.k_delta_1_s = 0.0;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.curvature_step_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  tp::params::Registry r;
  StanleyParams q;
  q.declare(r, "stanley.");
  r.set("stanley.k_cross_track_1_s", "2");
  EXPECT_EQ(q.k_cross_track_1_s, 2.0);
}

}  // namespace
