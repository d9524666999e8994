// Path geometry: Eq. 7-10, look-ahead points, cross-track sign, distance to the polyline.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "guidance/path.hpp"

namespace tg = tp::guidance;

namespace {
constexpr double kPi = 3.14159265358979323846;

// One segment (1, 1) -> (5, 4): d_n = 5, speeds 0.1 -> 0.3.
tg::Path slanted() {
  return tg::Path({{1, 1, 0.1}, {5, 4, 0.3}});
}
// An L: 2 m along +x, then 3 m along +y.
tg::Path ell() {
  return tg::Path({{0, 0, 0.1}, {2, 0, 0.2}, {2, 3, 0.2}});
}
}  // namespace

TEST(PathProjection, Eq7To10ByHand) {
  // u = ((3-1)*4 + (4-1)*3) / 25 = 17/25; x_d = 1 + 0.68*4; y_d = 1 + 0.68*3; v = 0.1 + 0.68*0.2.
  const auto p = slanted().project(0, 3.0, 4.0);
  EXPECT_DOUBLE_EQ(p.u, 0.68);
  EXPECT_DOUBLE_EQ(p.u_clamped, 0.68);
  EXPECT_NEAR(p.on_line.x_m, 3.72, 1e-12);
  EXPECT_NEAR(p.on_line.y_m, 3.04, 1e-12);
  EXPECT_NEAR(p.on_segment.x_m, 3.72, 1e-12);
  EXPECT_NEAR(p.speed_m_s, 0.236, 1e-12);
  // (3, 4) is left of the direction (4, 3): (4*3 - 3*2) / 5 = +1.2, which is |(3,4)-(3.72,3.04)|.
  EXPECT_NEAR(p.cross_track_m, 1.2, 1e-12);
}

TEST(PathProjection, UnclampedAndClampedBeyondTheEnds) {
  const auto past = slanted().project(0, 9.0, 7.0);  // u = (8*4 + 6*3) / 25 = 2
  EXPECT_DOUBLE_EQ(past.u, 2.0);
  EXPECT_DOUBLE_EQ(past.u_clamped, 1.0);
  EXPECT_NEAR(past.on_line.x_m, 9.0, 1e-12);
  EXPECT_NEAR(past.on_segment.x_m, 5.0, 1e-12);
  EXPECT_NEAR(past.on_segment.y_m, 4.0, 1e-12);
  EXPECT_NEAR(past.speed_m_s, 0.3, 1e-12);               // Eq. 10 is not extrapolated
  const auto before = slanted().project(0, -3.0, -2.0);  // u = (-16 - 9) / 25 = -1
  EXPECT_DOUBLE_EQ(before.u, -1.0);
  EXPECT_DOUBLE_EQ(before.u_clamped, 0.0);
  EXPECT_NEAR(before.speed_m_s, 0.1, 1e-12);
}

TEST(PathProjection, CrossTrackIsNegativeOnTheRight) {
  EXPECT_NEAR(ell().project(0, 1.0, -0.4).cross_track_m, -0.4, 1e-12);
  EXPECT_NEAR(ell().project(1, 2.5, 1.0).cross_track_m, -0.5, 1e-12);  // heading +y: right is +x
  EXPECT_NEAR(ell().project(1, 1.7, 1.0).cross_track_m, 0.3, 1e-12);
}

TEST(PathGeometry, LengthsAndHeadings) {
  const auto p = ell();
  EXPECT_EQ(p.segment_count(), 2u);
  EXPECT_DOUBLE_EQ(p.segment_length_m(1), 3.0);
  EXPECT_DOUBLE_EQ(p.cumulative_length_m(1), 2.0);
  EXPECT_DOUBLE_EQ(p.length_m(), 5.0);
  EXPECT_DOUBLE_EQ(p.segment_heading_rad(0), 0.0);
  EXPECT_DOUBLE_EQ(p.segment_heading_rad(1), kPi / 2);
  EXPECT_NEAR(slanted().segment_heading_rad(0), std::atan2(3.0, 4.0), 1e-15);
}

TEST(PathGeometry, PointAtCrossesSegmentsAndExtendsBothEnds) {
  const auto p = ell();
  EXPECT_NEAR(p.point_at(1.0).x_m, 1.0, 1e-12);
  const auto corner = p.point_at(2.0);
  EXPECT_NEAR(corner.x_m, 2.0, 1e-12);
  EXPECT_NEAR(corner.y_m, 0.0, 1e-12);
  const auto a = p.point_ahead(1.5, 1.0);  // 0.5 m on segment 0, then 0.5 m up segment 1
  EXPECT_NEAR(a.x_m, 2.0, 1e-12);
  EXPECT_NEAR(a.y_m, 0.5, 1e-12);
  const auto beyond = p.point_ahead(4.5, 1.5);  // 1 m past the end, along +y
  EXPECT_NEAR(beyond.x_m, 2.0, 1e-12);
  EXPECT_NEAR(beyond.y_m, 4.0, 1e-12);
  const auto behind = p.point_at(-1.0);  // before way point 0, along -x
  EXPECT_NEAR(behind.x_m, -1.0, 1e-12);
  EXPECT_NEAR(behind.y_m, 0.0, 1e-12);
}

TEST(PathGeometry, AlongTrackClampsInteriorSegmentsOnly) {
  const auto p = ell();
  EXPECT_NEAR(p.along_track_m(p.project(0, -0.5, 0.3)), -0.5, 1e-12);  // first segment: extended
  EXPECT_NEAR(p.along_track_m(p.project(0, 3.0, 0.3)), 2.0, 1e-12);    // interior end: clamped
  EXPECT_NEAR(p.along_track_m(p.project(1, 1.0, -1.0)), 2.0, 1e-12);   // interior start: clamped
  EXPECT_NEAR(p.along_track_m(p.project(1, 2.0, 4.0)), 6.0, 1e-12);    // last segment: extended
}

TEST(PathGeometry, DistanceToTheWholePolyline) {
  const auto p = ell();
  const auto d = p.distance_to_path(2.5, 2.0);  // nearest: (2, 2) on segment 1
  EXPECT_NEAR(d.distance_m, 0.5, 1e-12);
  EXPECT_EQ(d.segment, 1u);
  EXPECT_NEAR(d.along_track_m, 4.0, 1e-12);
  const auto corner = p.distance_to_path(3.0, -1.0);  // nearest: the corner (2, 0)
  EXPECT_NEAR(corner.distance_m, std::sqrt(2.0), 1e-12);
  const auto end = p.distance_to_path(2.0, 5.0);  // the polyline is not extended here
  EXPECT_NEAR(end.distance_m, 2.0, 1e-12);
}

TEST(PathGeometry, TangentBlendsLinearlyAcrossAVertex) {
  const auto p = ell();
  EXPECT_DOUBLE_EQ(p.tangent_heading_rad(1.0, 0.4), 0.0);        // outside the 0.4 m zone
  EXPECT_NEAR(p.tangent_heading_rad(2.0, 0.4), kPi / 4, 1e-12);  // at the vertex: half way
  EXPECT_NEAR(p.tangent_heading_rad(1.9, 0.4), kPi / 8, 1e-12);  // a quarter through
  EXPECT_NEAR(p.tangent_heading_rad(2.15, 0.4), 3 * kPi / 8 + kPi / 16, 1e-12);
  EXPECT_DOUBLE_EQ(p.tangent_heading_rad(2.0 - 1e-9, 0.0), 0.0);  // no blend: a step
  EXPECT_DOUBLE_EQ(p.tangent_heading_rad(2.0 + 1e-9, 0.0), kPi / 2);
  // The zone never exceeds half an adjacent segment: here half of 2 m.
  EXPECT_NEAR(p.tangent_heading_rad(1.0, 10.0), 0.0, 1e-12);
  EXPECT_NEAR(p.tangent_heading_rad(1.5, 10.0), kPi / 8, 1e-12);
}

TEST(PathGeometry, TangentBlendTakesTheShortWayRoundPi) {
  // Headings 170 deg then -170 deg: a 20 degree left turn, not 340 degrees to the right.
  const double a = 170 * kPi / 180;
  const tg::Path p({{0, 0, 1},
                    {std::cos(a), std::sin(a), 1},
                    {std::cos(a) + std::cos(-a), std::sin(a) + std::sin(-a), 1}});
  EXPECT_NEAR(std::abs(p.tangent_heading_rad(1.0, 0.5)), kPi, 1e-9);
  EXPECT_NEAR(p.tangent_heading_rad(0.875, 0.5), 175 * kPi / 180, 1e-9);
}

// The L turns left by 90 deg at (2, 0). With blend 1 m, h = 0.5 m: the fillet is tangent at
// (1.5, 0) and (2, 0.5), radius h / tan(45 deg) = 0.5 m, centre (1.5, 0.5).
tg::FilletProjection fillet_at(const tg::Path& p, std::size_t seg, double x, double y) {
  const auto proj = p.project(seg, x, y);
  return p.project_filleted(proj, p.along_track_m(proj), x, y, 1.0);
}

TEST(PathFillet, ArcIsTangentToBothSegmentsWithTheRightRadius) {
  const auto p = ell();
  const double c = std::sqrt(0.5);
  // On the arc, half way round: direction 45 deg, curvature 1 / 0.5 m, no cross-track error.
  auto f = fillet_at(p, 0, 1.5 + 0.5 * c, 0.5 - 0.5 * c);
  EXPECT_TRUE(f.on_arc);
  EXPECT_NEAR(f.cross_track_m, 0.0, 1e-12);
  EXPECT_NEAR(f.tangent_rad, kPi / 4, 1e-12);
  EXPECT_NEAR(f.curvature_1_m, 2.0, 1e-12);
  // 0.1 m outside the arc (away from the centre) is right of the path: negative.
  f = fillet_at(p, 0, 1.5 + 0.6 * c, 0.5 - 0.6 * c);
  EXPECT_NEAR(f.cross_track_m, -0.1, 1e-12);
  // At the first tangent point the arc and the segment agree.
  f = fillet_at(p, 0, 1.5, 0.0);
  EXPECT_NEAR(f.cross_track_m, 0.0, 1e-12);
  EXPECT_NEAR(f.tangent_rad, 0.0, 1e-12);
  // Before it: the segment's own values, not on the arc.
  f = fillet_at(p, 0, 1.4, 0.05);
  EXPECT_FALSE(f.on_arc);
  EXPECT_NEAR(f.cross_track_m, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(f.tangent_rad, 0.0);
  // After the second tangent point: the outgoing segment's.
  f = fillet_at(p, 1, 1.98, 0.7);
  EXPECT_FALSE(f.on_arc);
  EXPECT_NEAR(f.cross_track_m, 0.02, 1e-12);
  EXPECT_NEAR(f.tangent_rad, kPi / 2, 1e-12);
  // Curvature by along-track distance: 1/rho within h of the way point (s = 2 m).
  EXPECT_DOUBLE_EQ(p.fillet_curvature_1_m(1.4, 1.0), 0.0);
  EXPECT_NEAR(p.fillet_curvature_1_m(1.6, 1.0), 2.0, 1e-12);
  EXPECT_NEAR(p.fillet_curvature_1_m(2.4, 1.0), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.fillet_curvature_1_m(2.6, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.fillet_curvature_1_m(2.0, 0.0), 0.0);  // no blend, no fillet
}

TEST(PathFillet, RightTurnsHaveNegativeCurvature) {
  const tg::Path p({{0, 0, 0.1}, {2, 0, 0.1}, {2, -3, 0.1}});
  const double c = std::sqrt(0.5);  // centre (1.5, -0.5)
  const auto proj = p.project(0, 1.5 + 0.6 * c, -0.5 + 0.6 * c);
  const auto f =
      p.project_filleted(proj, p.along_track_m(proj), 1.5 + 0.6 * c, -0.5 + 0.6 * c, 1.0);
  EXPECT_TRUE(f.on_arc);
  EXPECT_NEAR(f.curvature_1_m, -2.0, 1e-12);
  EXPECT_NEAR(f.cross_track_m, 0.1, 1e-12);  // outside a right turn is left of the path
  EXPECT_NEAR(f.tangent_rad, -kPi / 4, 1e-12);
}

TEST(PathFillet, OnAFinelySampledCircleTheFilletsFormTheInscribedCircle) {
  // 10 deg chords of a 1 m circle; h = half a chord, so rho = R cos 5 deg and every fillet
  // shares the circle's centre.
  std::vector<tg::Waypoint> w;
  for (int k = 0; k <= 9; ++k) {
    const double a = -kPi / 2 + k * 10 * kPi / 180;
    w.push_back({std::cos(a), std::sin(a), 0.1});
  }
  const tg::Path p(w);
  const double rho = std::cos(5 * kPi / 180);
  for (double a_deg : {-75.0, -62.5, -40.0, -14.0}) {
    const double a = a_deg * kPi / 180;
    const double x = rho * std::cos(a), y = rho * std::sin(a);
    const auto proj = p.project(p.distance_to_path(x, y).segment, x, y);
    const auto f = p.project_filleted(proj, p.along_track_m(proj), x, y, 10.0);
    EXPECT_TRUE(f.on_arc) << a_deg;
    EXPECT_NEAR(f.cross_track_m, 0.0, 1e-9) << a_deg;
    EXPECT_NEAR(f.curvature_1_m, 1 / rho, 1e-9) << a_deg;
    EXPECT_NEAR(f.tangent_rad, a + kPi / 2, 1e-9) << a_deg;
  }
}

TEST(PathGeometry, RejectsDegenerateInput) {
  EXPECT_THROW(tg::Path({{0, 0, 1}}), tg::MissionError);
  EXPECT_THROW(tg::Path({{0, 0, 1}, {0, 0, 1}}), tg::MissionError);
  EXPECT_THROW(ell().project(0, std::nan(""), 0), std::invalid_argument);
  EXPECT_THROW(ell().point_at(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(ell().distance_to_path(0, std::nan("")), std::invalid_argument);
}

TEST(WrapAngle, IntoMinusPiPi) {
  EXPECT_DOUBLE_EQ(tg::wrap_angle_rad(kPi), kPi);
  EXPECT_DOUBLE_EQ(tg::wrap_angle_rad(-kPi), kPi);
  EXPECT_NEAR(tg::wrap_angle_rad(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(tg::wrap_angle_rad(-7.0), -7.0 + 2 * kPi, 1e-12);
}
