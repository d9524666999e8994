// Regulated Pure Pursuit: look-ahead, carrot, curvature, speed regulation, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "baselines/pure_pursuit.hpp"
#include "guidance/mission.hpp"
#include "params/params.hpp"

namespace {

using tp::baselines::first_point_beyond;
using tp::baselines::PathTrackingInputs;
using tp::baselines::RegulatedPurePursuit;
using tp::baselines::RppParams;
using tp::guidance::Path;

Path straight_x(double length_m = 10.0) {
  return Path({{0.0, 0.0, 0.1}, {length_m, 0.0, 0.1}});
}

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

tp::vehicle::VehicleParams vehicle() {
  return {};  // b = 0.275 m, r = 0.05 m
}

TEST(RegulatedPurePursuit, HandComputedOffsetOnAStraightPath) {
  RegulatedPurePursuit rpp(RppParams{}, vehicle(), straight_x());
  // v = 0.1 m/s: L = clamp(0.1 * 1.5, 0.3, 0.9) = 0.3 m. From (0, 0.1) the circle of 0.3 m
  // meets the x axis at x = sqrt(0.09 - 0.01); carrot (0.28284, -0.1) in the body frame.
  const auto la = rpp.lookahead(at(0.0, 0.1, 0.0, 0.1, 0.0));
  EXPECT_NEAR(la.lookahead_m, 0.3, 1e-12);
  EXPECT_NEAR(la.carrot.x_m, std::sqrt(0.08), 1e-9);
  EXPECT_NEAR(la.carrot_y_body_m, -0.1, 1e-9);
  // kappa = 2 y / L^2 = -0.2 / 0.09; radius 0.45 m < 0.9 m: speed 0.1 * 0.45 / 0.9 = 0.05.
  EXPECT_NEAR(la.curvature_1_m, -2.0 / 0.9, 1e-9);
  EXPECT_NEAR(la.speed_m_s, 0.05, 1e-9);

  const auto c = rpp.update(at(0.0, 0.1, 0.0, 0.1, 0.0), 0.05);
  ASSERT_TRUE(c.valid) << c.reason;
  const double rate = 0.05 * -2.0 / 0.9;  // -0.1111 rad/s
  EXPECT_NEAR(c.yaw_rate_cmd_rad_s, rate, 1e-9);
  EXPECT_NEAR(c.left_rad_s, (0.05 - 0.275 * rate) / 0.05, 1e-9);   // 1.6111
  EXPECT_NEAR(c.right_rad_s, (0.05 + 0.275 * rate) / 0.05, 1e-9);  // 0.3889
}

TEST(RegulatedPurePursuit, OnThePathGoesStraightAtTheDesiredSpeed) {
  RegulatedPurePursuit rpp(RppParams{}, vehicle(), straight_x());
  const auto c = rpp.update(at(2.0, 0.0, 0.0, 0.1, 2.0), 0.05);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.left_rad_s, 2.0, 1e-12);
  EXPECT_NEAR(c.right_rad_s, 2.0, 1e-12);
}

TEST(RegulatedPurePursuit, LookaheadScalesWithSpeedInsideItsClamp) {
  RegulatedPurePursuit rpp(RppParams{}, vehicle(), straight_x());
  EXPECT_NEAR(rpp.lookahead(at(1, 0, 0, 0.4, 1)).lookahead_m, 0.6, 1e-12);
  EXPECT_NEAR(rpp.lookahead(at(1, 0, 0, 2.0, 1)).lookahead_m, 0.9, 1e-12);
  EXPECT_NEAR(rpp.lookahead(at(1, 0, 0, -0.4, 1)).lookahead_m, 0.6, 1e-12);  // |v|
  RppParams fixed;
  fixed.use_velocity_scaled_lookahead = false;
  fixed.lookahead_m = 0.5;
  RegulatedPurePursuit f(fixed, vehicle(), straight_x());
  EXPECT_NEAR(f.lookahead(at(1, 0, 0, 2.0, 1)).lookahead_m, 0.5, 1e-12);
}

TEST(RegulatedPurePursuit, CircleGivesItsOwnCurvature) {
  // A vehicle on a finely sampled R = 1 m circle, heading along it: the chord geometry of pure
  // pursuit gives kappa = 1/R, and R = 1 m > R_min = 0.9 m keeps the full speed.
  const auto wp = tp::guidance::arc_waypoints(0, 0, 1.0, -M_PI / 2, M_PI, M_PI / 360, 0.1);
  const Path path(wp);
  RegulatedPurePursuit rpp(RppParams{}, vehicle(), path);
  const double s = 0.5;
  const auto p = path.point_at(s);
  const auto la = rpp.lookahead(at(p.x_m, p.y_m, path.tangent_heading_rad(s, 0.3), 0.1, s));
  EXPECT_NEAR(la.curvature_1_m, 1.0, 2e-3);
  EXPECT_NEAR(la.speed_m_s, 0.1, 1e-12);
}

TEST(RegulatedPurePursuit, SpeedFloorAndNoRegulation) {
  RppParams p;
  p.regulated_min_speed_m_s = 0.08;
  RegulatedPurePursuit floored(p, vehicle(), straight_x());
  EXPECT_NEAR(floored.lookahead(at(0, 0.1, 0, 0.1, 0)).speed_m_s, 0.08, 1e-12);
  p.use_regulated_speed = false;
  RegulatedPurePursuit plain(p, vehicle(), straight_x());
  EXPECT_NEAR(plain.lookahead(at(0, 0.1, 0, 0.1, 0)).speed_m_s, 0.1, 1e-12);
}

TEST(RegulatedPurePursuit, YawRateLimit) {
  RppParams p;
  p.use_regulated_speed = false;
  p.max_yaw_rate_rad_s = 0.1;
  RegulatedPurePursuit rpp(p, vehicle(), straight_x());
  const auto c = rpp.update(at(0.0, 0.1, 0.0, 0.1, 0.0), 0.05);  // asks 0.1 * -2.22 rad/s
  EXPECT_TRUE(c.rate_limited);
  EXPECT_NEAR(c.left_rad_s, (0.1 + 0.275 * 0.1) / 0.05, 1e-9);
}

TEST(FirstPointBeyond, FarFromThePathTakesTheNearestPoint) {
  EXPECT_NEAR(first_point_beyond(straight_x(), 3.0, 3.0, 2.0, 0.5), 3.0, 1e-12);
}

TEST(FirstPointBeyond, RunsOnPastTheLastWayPoint) {
  EXPECT_NEAR(first_point_beyond(straight_x(1.0), 0.9, 0.9, 0.0, 0.3), 1.2, 1e-12);
}

TEST(FirstPointBeyond, CrossesIntoTheNextSegment) {
  // L-shaped path (0,0)-(1,0)-(1,1); from (1, 0) a 0.5 m circle leaves it at (1, 0.5): s = 1.5.
  const Path path({{0, 0, 0.1}, {1, 0, 0.1}, {1, 1, 0.1}});
  EXPECT_NEAR(first_point_beyond(path, 0.9, 1.0, 0.0, 0.5), 1.5, 1e-12);
}

TEST(RegulatedPurePursuit, BadInputGivesZeroWithReason) {
  RegulatedPurePursuit rpp(RppParams{}, vehicle(), straight_x());
  auto in = at(0, 0, 0, 0.1, 0);
  in.x_m = std::numeric_limits<double>::quiet_NaN();
  auto c = rpp.update(in, 0.05);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.reason.find("x_m"), std::string::npos);
  EXPECT_EQ(c.left_rad_s, 0.0);
  c = rpp.update(at(0, 0, 0, 0.1, 0), 0.0);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.reason.find("dt_s"), std::string::npos);
}

TEST(RppParams, DeclaredAndValidated) {
  RppParams p;
  tp::params::Registry r;
  p.declare(r, "rpp.");
  r.set("rpp.min_lookahead_m", "0.5");
  EXPECT_EQ(p.min_lookahead_m, 0.5);
  EXPECT_THROW(r.set("rpp.min_lookahead_m", "-1"), tp::params::ParamError);
  p.max_lookahead_m = 0.4;  // below the minimum
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  EXPECT_THROW(RegulatedPurePursuit(p, vehicle(), straight_x()), tp::params::ParamError);
}

}  // namespace
