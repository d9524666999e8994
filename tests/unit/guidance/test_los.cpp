// LOS guidance: Eq. 11, the tangent (Fossen LOS/ILOS) law, segment switching, completion and the
// desired heading rate.
#include <gtest/gtest.h>

#include <cmath>

#include "guidance/los.hpp"

namespace tg = tp::guidance;

namespace {
constexpr double kPi = 3.14159265358979323846;

tg::Mission mission(std::vector<tg::Waypoint> w, tg::Law law, double k = 1.0, double l = 1.0) {
  tg::Mission m;
  m.id = "t";
  m.waypoints = std::move(w);
  m.law = law;
  m.los_k = k;
  m.vehicle_length_m = l;
  return m;
}
// The L path of the path tests: (0,0) -> (2,0) -> (2,3); K*L = 1 m.
tg::Mission ell(tg::Law law) {
  return mission({{0, 0, 0.1}, {2, 0, 0.2}, {2, 3, 0.2}}, law);
}
tg::Mission line(tg::Law law) {
  return mission({{0, 0, 0.1}, {10, 0, 0.1}}, law);
}

tg::GuidanceParams raw_rate() {
  tg::GuidanceParams p;
  p.heading_rate_filter_tau_s = 0.0;
  p.min_speed_m_s = 0.0;
  p.ilos_gain = 0.0;  // plain LOS: psi_d = chi - atan(e / Delta) exactly
  return p;
}
}  // namespace

TEST(PaperLos, Eq11AimsAtThePointKLAheadAcrossTheCorner) {
  tg::LosGuidance g(ell(tg::Law::PaperLos), raw_rate());
  // Nearest (1, 0), LOS point 1 m on: the corner (2, 0). psi_d = atan2(0 - (-1), 2 - 1).
  auto o = g.update(1.0, -1.0, 0.0, 0.1);
  EXPECT_NEAR(o.status.los.x_m, 2.0, 1e-12);
  EXPECT_NEAR(o.status.los.y_m, 0.0, 1e-12);
  EXPECT_NEAR(o.reference.heading_rad, kPi / 4, 1e-12);
  EXPECT_NEAR(o.reference.speed_m_s, 0.15, 1e-12);  // Eq. 10 at u = 0.5
  EXPECT_NEAR(o.status.heading_error_rad, kPi / 4, 1e-12);
  // Nearest (1.8, 0); LOS 0.2 m then 0.8 m up the next segment: (2, 0.8).
  tg::LosGuidance g2(ell(tg::Law::PaperLos), raw_rate());
  o = g2.update(1.8, -0.4, 0.0, 0.1);
  EXPECT_EQ(o.status.segment, 0u);
  EXPECT_NEAR(o.status.los.y_m, 0.8, 1e-12);
  EXPECT_NEAR(o.reference.heading_rad, std::atan2(1.2, 0.2), 1e-12);
}

TEST(PaperLos, LookaheadPastTheEndRunsOnAlongTheLastSegment) {
  tg::LosGuidance g(ell(tg::Law::PaperLos), raw_rate());
  const auto o = g.update(2.5, 2.5, kPi / 2, 0.1);  // last segment, u = 5/6, LOS point (2, 3.5)
  EXPECT_EQ(o.status.segment, 1u);
  EXPECT_NEAR(o.status.los.x_m, 2.0, 1e-12);
  EXPECT_NEAR(o.status.los.y_m, 3.5, 1e-12);
  EXPECT_NEAR(o.reference.heading_rad, std::atan2(1.0, -0.5), 1e-12);
  EXPECT_FALSE(o.status.complete);
}

TEST(TangentLos, OnTheLineItGivesThePathAngle) {
  tg::LosGuidance g(mission({{1, 1, 0.1}, {5, 4, 0.1}}, tg::Law::TangentLos), raw_rate());
  const auto o = g.update(3.0, 2.5, 0.0, 0.1);  // u = 0.5: on the path
  EXPECT_NEAR(o.status.cross_track_m, 0.0, 1e-12);
  EXPECT_NEAR(o.reference.heading_rad, std::atan2(3.0, 4.0), 1e-12);
}

TEST(TangentLos, TurnsTowardThePath) {
  tg::LosGuidance left(line(tg::Law::TangentLos), raw_rate());
  auto o = left.update(3.0, 1.0, 0.0, 0.1);  // 1 m left, Delta = 1 m: -atan(1)
  EXPECT_NEAR(o.status.cross_track_m, 1.0, 1e-12);
  EXPECT_NEAR(o.reference.heading_rad, -kPi / 4, 1e-12);
  tg::LosGuidance right(line(tg::Law::TangentLos), raw_rate());
  o = right.update(3.0, -0.5, 0.0, 0.1);
  EXPECT_NEAR(o.reference.heading_rad, std::atan(0.5), 1e-12);
  // Eq. 11 on a straight line agrees: atan2(0.5, 1) toward (4, 0).
  tg::LosGuidance paper(line(tg::Law::PaperLos), raw_rate());
  EXPECT_NEAR(paper.update(3.0, -0.5, 0.0, 0.1).reference.heading_rad, std::atan(0.5), 1e-12);
}

TEST(TangentLos, ParameterOverridesTheMissionLaw) {
  tg::GuidanceParams p = raw_rate();
  p.law = "paper_los";
  tg::LosGuidance g(ell(tg::Law::TangentLos), p);
  EXPECT_EQ(g.law(), tg::Law::PaperLos);
  EXPECT_NEAR(g.update(1.0, -1.0, 0.0, 0.1).reference.heading_rad, kPi / 4, 1e-12);
}

TEST(SegmentSwitching, AdvancesPastUEqualsOneAndNeverGoesBack) {
  tg::LosGuidance g(ell(tg::Law::TangentLos), raw_rate());
  auto o = g.update(1.9, 0.1, 0.0, 0.1);
  EXPECT_EQ(o.status.segment, 0u);
  o = g.update(2.1, 0.2, 0.0, 0.1);  // u = 1.05 on segment 0
  EXPECT_EQ(o.status.segment, 1u);
  EXPECT_NEAR(o.status.u, 0.2 / 3.0, 1e-12);
  EXPECT_NEAR(o.status.cross_track_m, -0.1, 1e-12);
  o = g.update(1.0, 0.0, 0.0, 0.1);  // back on segment 0's ground: stays on segment 1
  EXPECT_EQ(o.status.segment, 1u);
  EXPECT_NEAR(o.status.along_track_m, 2.0, 1e-12);  // clamped to the segment's start
}

TEST(SegmentSwitching, SkipsSeveralSegmentsInOneStep) {
  tg::LosGuidance g(mission({{0, 0, 0.1}, {1, 0, 0.1}, {2, 0, 0.1}, {3, 0, 0.1}, {4, 1, 0.1}},
                            tg::Law::TangentLos),
                    raw_rate());
  const auto o = g.update(3.2, 0.0, 0.0, 0.1);
  EXPECT_EQ(o.status.segment, 3u);
  EXPECT_NEAR(o.status.u, 0.1, 1e-12);
}

TEST(Completion, PastTheEndOfTheLastSegment) {
  tg::LosGuidance g(ell(tg::Law::TangentLos), raw_rate());
  auto o = g.update(2.0, 2.9, kPi / 2, 0.1);
  EXPECT_FALSE(o.status.complete);
  EXPECT_GT(o.reference.speed_m_s, 0.0);
  EXPECT_NEAR(o.status.remaining_m, 0.1, 1e-12);
  EXPECT_NEAR(o.status.progress, 0.98, 1e-12);
  o = g.update(2.3, 3.05, kPi / 2, 0.1);  // u = 3.05/3 >= 1, 0.3 m off to the side
  EXPECT_TRUE(o.status.complete);
  EXPECT_TRUE(g.complete());
  EXPECT_EQ(o.reference.speed_m_s, 0.0);
  EXPECT_EQ(o.reference.heading_rate_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(o.status.progress, 1.0);
  EXPECT_DOUBLE_EQ(o.status.remaining_m, 0.0);
  // Stays complete, heading held, even if the vehicle is pushed back.
  const double held2 = o.reference.heading_rad;
  o = g.update(2.0, 2.0, kPi / 2, 0.1);
  EXPECT_TRUE(o.status.complete);
  EXPECT_EQ(o.reference.heading_rad, held2);
}

TEST(Completion, WithinTheAcceptRadiusOfTheLastPoint) {
  auto m = ell(tg::Law::TangentLos);
  m.accept_radius_m = 0.05;
  tg::LosGuidance g(m, raw_rate());
  EXPECT_FALSE(g.update(2.0, 2.9, kPi / 2, 0.1).status.complete);   // 0.1 m short
  EXPECT_TRUE(g.update(2.03, 2.97, kPi / 2, 0.1).status.complete);  // 0.042 m, u < 1
}

TEST(Completion, AClosedPathIsNotDoneAtItsStart) {
  tg::LosGuidance g(mission({{0, 0, 0.1}, {1, 0, 0.1}, {1, 1, 0.1}, {0, 1, 0.1}, {0, 0, 0.1}},
                            tg::Law::TangentLos),
                    raw_rate());
  EXPECT_FALSE(g.update(0.0, 0.0, 0.0, 0.1).status.complete);
}

TEST(Speed, MinimumSpeedFloorsEq10WhileRunning) {
  auto m = mission({{0, 0, 0.1}, {1, 0, 0.0}}, tg::Law::TangentLos);
  tg::GuidanceParams p;
  p.min_speed_m_s = 0.02;
  tg::LosGuidance g(m, p);
  EXPECT_NEAR(g.update(0.5, 0.0, 0.0, 0.1).reference.speed_m_s, 0.05, 1e-12);  // Eq. 10
  EXPECT_NEAR(g.update(0.9, 0.0, 0.0, 0.1).reference.speed_m_s, 0.02, 1e-12);  // floor (0.01)
}

TEST(HeadingRate, DifferenceQuotientThroughFirstOrderLowPass) {
  // psi_d = -atan(e / Delta): place the vehicle at e_k = tan(0.01 k) so psi_d falls 0.01 rad a
  // step; with dt 0.1 s the raw rate is -0.1 rad/s, and tau = 0.9 s gives alpha = 0.1, so after
  // k steps the rate is -0.1 (1 - 0.9^k).
  tg::GuidanceParams p = raw_rate();
  p.heading_rate_filter_tau_s = 0.9;
  tg::LosGuidance g(line(tg::Law::TangentLos), p);
  EXPECT_EQ(g.update(1.0, 0.0, 0.0, 0.1).reference.heading_rate_rad_s, 0.0);  // first sample
  double rate = 0;
  for (int k = 1; k <= 10; ++k) {
    rate = g.update(1.0 + 0.01 * k, std::tan(0.01 * k), 0.0, 0.1).reference.heading_rate_rad_s;
  }
  EXPECT_NEAR(rate, -0.1 * (1 - std::pow(0.9, 10)), 1e-9);
}

TEST(Fillet, FeedsTheArcCurvatureForwardWithItsPreview) {
  // The L with blend 1 m: fillet radius 0.5 m from s = 1.5 m to 2.5 m; speed 0.2 m/s there.
  tg::GuidanceParams p = raw_rate();
  p.law = "tangent_los";
  p.corner_model = "fillet";
  p.tangent_blend_m = 1.0;
  tg::LosGuidance g(ell(tg::Law::TangentLos), p);
  // On the straight, short of the arc: no feed-forward; on the path the heading is the path's.
  auto out = g.update(1.0, 0.0, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(out.reference.heading_rate_rad_s, 0.0);
  EXPECT_NEAR(out.reference.heading_rad, 0.0, 1e-12);
  // On the arc at 45 deg: psi_d is the arc's tangent, the rate U / rho (speed of Eq. 10 there).
  const double c = std::sqrt(0.5);
  out = g.update(1.5 + 0.5 * c, 0.5 - 0.5 * c, kPi / 4, 0.1);
  EXPECT_NEAR(out.reference.heading_rad, kPi / 4, 1e-9);
  EXPECT_NEAR(out.reference.heading_rate_rad_s, out.reference.speed_m_s / 0.5, 1e-9);

  // With a 1 s preview the feed-forward starts U * 1 s = 0.1 m before the arc (U = 0.1 + ...).
  p.curvature_preview_s = 1.0;
  tg::LosGuidance early(ell(tg::Law::TangentLos), p);
  out = early.update(1.45, 0.0, 0.0, 0.1);
  EXPECT_NEAR(out.reference.heading_rate_rad_s, out.reference.speed_m_s / 0.5, 1e-9);
  out = early.update(1.30, 0.0, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(out.reference.heading_rate_rad_s, 0.0);
}

TEST(Fillet, NoFeedForwardWhileFacingAwayAndBoundedByTheRateLimit) {
  tg::GuidanceParams p = raw_rate();
  p.law = "tangent_los";
  p.corner_model = "fillet";
  p.tangent_blend_m = 1.0;
  const double c = std::sqrt(0.5);
  // On the arc but facing back along it (a vehicle pivoting on the spot): no feed-forward.
  tg::LosGuidance away(ell(tg::Law::TangentLos), p);
  auto out = away.update(1.5 + 0.5 * c, 0.5 - 0.5 * c, kPi / 4 + kPi, 0.1);
  EXPECT_DOUBLE_EQ(out.reference.heading_rate_rad_s, 0.0);
  // Facing 60 deg off the tangent: half of U / rho.
  tg::LosGuidance oblique(ell(tg::Law::TangentLos), p);
  out = oblique.update(1.5 + 0.5 * c, 0.5 - 0.5 * c, kPi / 4 + kPi / 3, 0.1);
  EXPECT_NEAR(out.reference.heading_rate_rad_s, 0.5 * out.reference.speed_m_s / 0.5, 1e-9);
  // A tight limit bounds it.
  p.max_heading_rate_rad_s = 0.1;
  tg::LosGuidance bounded(ell(tg::Law::TangentLos), p);
  out = bounded.update(1.5 + 0.5 * c, 0.5 - 0.5 * c, kPi / 4, 0.1);
  EXPECT_DOUBLE_EQ(out.reference.heading_rate_rad_s, 0.1);
}

TEST(Fillet, AHairpinKeepsTheLinearBlend) {
  // 170 deg left at (2, 0), blend 0.4 m: the fillet radius would be 0.2 tan(5 deg) = 17 mm, under
  // min_fillet_radius_m, so the tangent blends linearly over s in [1.8, 2.2] and the curvature fed
  // forward is the blend's, turn / 0.4 m.
  const double a = 170 * kPi / 180;
  const tg::Mission m =
      mission({{0, 0, 0.1}, {2, 0, 0.1}, {2 + std::cos(a), std::sin(a), 0.1}}, tg::Law::TangentLos);
  tg::GuidanceParams p = raw_rate();
  p.law = "tangent_los";
  p.corner_model = "fillet";
  p.tangent_blend_m = 0.4;
  p.max_heading_rate_rad_s = 10.0;
  tg::LosGuidance g(m, p);
  const auto out = g.update(1.9, 0.0, 0.0, 0.1);  // a quarter into the blend, on the line
  EXPECT_NEAR(out.reference.heading_rad, a / 4, 1e-9);
  EXPECT_NEAR(out.reference.heading_rate_rad_s, 0.1 * std::cos(a / 4) * a / 0.4, 1e-9);
  const tg::Path path(m.waypoints);
  EXPECT_NEAR(path.fillet_curvature_1_m(2.1, 0.4, 0.1), a / 0.4, 1e-12);
  EXPECT_NEAR(path.fillet_curvature_1_m(2.1, 0.4, 0.0), 1 / (0.2 * std::tan(5 * kPi / 180)), 1e-9);
}

TEST(Fillet, SteersOnTheArcsCrossTrackErrorNotTheSegments) {
  // 0.1 m inside the arc (towards its centre): the law steers right, back out to the arc, even
  // though the point is left of the first segment by 0.1 + 0.5 (1 - cos 45 deg) m or so.
  tg::GuidanceParams p = raw_rate();
  p.law = "tangent_los";
  p.corner_model = "fillet";
  p.tangent_blend_m = 1.0;
  tg::LosGuidance g(ell(tg::Law::TangentLos), p);
  const double c = std::sqrt(0.5);
  const auto out = g.update(1.5 + 0.4 * c, 0.5 - 0.4 * c, kPi / 4, 0.1);
  EXPECT_NEAR(out.reference.heading_rad, kPi / 4 - std::atan(0.1 / 1.0), 1e-9);
}

TEST(HeadingRate, UnwrapsAcrossPiAndClampsJumps) {
  // Heading pi: from 0.01 rad short of pi to 0.01 rad past it is +0.2 rad/s, not -2 pi / dt.
  tg::LosGuidance g(mission({{10, 0, 0.1}, {0, 0, 0.1}}, tg::Law::TangentLos), raw_rate());
  g.update(5.0, -std::tan(0.01), kPi, 0.1);
  EXPECT_NEAR(g.update(5.0, std::tan(0.01), kPi, 0.1).reference.heading_rate_rad_s, 0.2, 1e-9);
  // A 0.46 rad jump in one 0.1 s step is clamped to max_heading_rate_rad_s.
  tg::LosGuidance j(line(tg::Law::TangentLos), raw_rate());
  j.update(1.0, 0.0, 0.0, 0.1);
  EXPECT_NEAR(j.update(1.0, -0.5, 0.0, 0.1).reference.heading_rate_rad_s, 0.5, 1e-12);
  j.reset_rate_filter();
  EXPECT_EQ(j.update(1.0, 0.0, 0.0, 0.1).reference.heading_rate_rad_s, 0.0);
}

TEST(Ilos, RemovesTheSteadyOffsetOfAConstantSideDrift) {
  // A unicycle that holds psi_d exactly while the ground pulls it sideways at 0.01 m/s (the
  // riser): plain LOS settles where v sin(atan(e/Delta)) = 0.01, e = 0.1005 m; ILOS removes it.
  const auto run = [](double gain) {
    tg::GuidanceParams p;
    p.ilos_gain = gain;
    tg::LosGuidance g(mission({{0, 0, 0.1}, {100, 0, 0.1}}, tg::Law::TangentLos), p);
    double x = 0, y = 0;
    for (int k = 0; k < 4000; ++k) {  // 400 s
      const auto o = g.update(x, y, 0.0, 0.1);
      x += 0.1 * o.reference.speed_m_s * std::cos(o.reference.heading_rad);
      y += 0.1 * (o.reference.speed_m_s * std::sin(o.reference.heading_rad) + 0.01);
    }
    return std::make_pair(y, g.ilos_integral() * gain);
  };
  const auto plain = run(0.0);
  EXPECT_NEAR(plain.first, 0.1005, 0.002);
  const auto ilos = run(1.0);
  EXPECT_LT(std::abs(ilos.first), 0.005);
  EXPECT_NEAR(ilos.second, 0.1005, 0.01);  // the integral carries the offset instead
}

TEST(Ilos, AntiWindupBoundsTheOffset) {
  tg::GuidanceParams p;
  p.ilos_gain = 2.0;
  p.ilos_max_offset_m = 0.05;
  tg::LosGuidance g(line(tg::Law::TangentLos), p);
  for (int k = 0; k < 2000; ++k) {
    g.update(1.0, 1.0, 0.0, 0.1);  // held 1 m off for 200 s
  }
  EXPECT_NEAR(g.ilos_integral() * p.ilos_gain, 0.05, 1e-12);
}

TEST(Guidance, PeekChangesNothing) {
  tg::LosGuidance g(ell(tg::Law::TangentLos), raw_rate());
  const auto peeked = g.peek(2.1, 0.2, 0.0);
  EXPECT_EQ(peeked.status.segment, 1u);
  EXPECT_EQ(peeked.reference.speed_m_s, 0.0);
  EXPECT_EQ(g.update(1.0, 0.0, 0.0, 0.1).status.segment, 0u);  // the switch was not kept
}

TEST(Guidance, RejectsBadInput) {
  tg::LosGuidance g(ell(tg::Law::TangentLos), raw_rate());
  EXPECT_THROW(g.update(std::nan(""), 0, 0, 0.1), std::invalid_argument);
  EXPECT_THROW(g.update(0, 0, INFINITY, 0.1), std::invalid_argument);
  EXPECT_THROW(g.update(0, 0, 0, 0.0), std::invalid_argument);
  auto bad = ell(tg::Law::TangentLos);
  bad.waypoints[1].speed_m_s = -1;
  EXPECT_THROW(tg::LosGuidance(bad, raw_rate()), tg::MissionError);
}

TEST(GuidanceParams, DeclareAndValidate) {
  tg::GuidanceParams p;
  tp::params::Registry r;
  p.declare(r);
  r.set("guidance.ilos_gain", "0.5");
  r.set("guidance.law", "tangent_los");
  EXPECT_DOUBLE_EQ(p.ilos_gain, 0.5);
  EXPECT_NO_THROW(p.validate());
  EXPECT_THROW(r.set("guidance.law", "pure_pursuit"), tp::params::ParamError);
  EXPECT_THROW(r.set("guidance.min_speed_m_s", "-0.1"), tp::params::ParamError);
  p.law = "paper_los";  // Eq. 11 has no integral: the (default) ILOS gain is ignored, not an error
  EXPECT_NO_THROW(p.validate());
  p = tg::GuidanceParams{};
  p.law = "bogus";
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = tg::GuidanceParams{};
  p.max_heading_rate_rad_s = 0;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  EXPECT_THROW(tg::LosGuidance(ell(tg::Law::TangentLos), p), tp::params::ParamError);
  EXPECT_THROW(r.set("guidance.corner_model", "spline"), tp::params::ParamError);
  p = tg::GuidanceParams{};
  p.curvature_preview_s = std::nan("");
  EXPECT_THROW(p.validate(), tp::params::ParamError);
}
