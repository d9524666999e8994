// tp::ident::analyse_run on synthetic recorded series: the steady window, slip and load of a
// straight run, and the reasons it refuses a run.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ident/straight_run.hpp"

using namespace tp::ident;

namespace {

/// Sprockets ramp to w over 1 s, hold until t_hold_end, ramp down over 1 s; the vehicle moves
/// at (1 - slip) r w along +x once the tracks turn (a first-order lag of 0.3 s), fixes at 10 Hz
/// with noise, encoders at 100 Hz, load cell at 20 Hz.
RunSeries synthetic(double w, double slip, double load_n, double t_hold_end, unsigned seed = 1) {
  std::mt19937 g(seed);
  std::normal_distribution<double> pos(0, 0.005), lc(0, 1.0);
  const double r = 0.05;
  RunSeries s;
  double angle = 0, x = 0, v = 0;
  const double dt = 0.001, end = t_hold_end + 2;
  int k = 0;
  for (double t = 0; t < end; t += dt, ++k) {
    const double wt = t < 1 ? w * t : t < t_hold_end ? w : std::max(0.0, w * (t_hold_end + 1 - t));
    angle += wt * dt;
    v += ((1 - slip) * r * wt - v) * dt / 0.3;
    x += v * dt;
    if (k % 10 == 0) {
      s.track_t_s.push_back(t);
      s.left_angle_rad.push_back(angle);
      s.right_angle_rad.push_back(angle);
    }
    if (k % 100 == 0) {
      s.pos_t_s.push_back(t);
      s.x_m.push_back(1 + x + pos(g));
      s.y_m.push_back(2 + pos(g));
      s.yaw_rad.push_back(0.0);
    }
    if (k % 50 == 0) {
      s.load_t_s.push_back(t);
      s.load_n.push_back(load_n + lc(g));
    }
  }
  return s;
}

}  // namespace

TEST(StraightRun, FindsTheSteadyWindowSlipAndLoad) {
  RunOptions o;
  const auto p = analyse_run(synthetic(2.0, 0.08, 250, 15), o);
  EXPECT_NEAR(p.point.slip, 0.08, 0.003);
  EXPECT_NEAR(p.point.net_force_n, 250, 0.5);
  EXPECT_NEAR(p.left_rad_s, 2.0, 1e-3);
  EXPECT_NEAR(p.speed_m_s, 0.092, 0.0003);
  // The plateau starts at ~1 s and ends at 15 s: window = plateau less settle and margin.
  EXPECT_GT(p.t0_s, 2.9);
  EXPECT_LT(p.t0_s, 3.3);
  EXPECT_GT(p.t1_s, 14.2);
  EXPECT_LT(p.t1_s, 14.7);
  EXPECT_EQ(p.speed_source, "positions");
  EXPECT_EQ(p.load_source, "load cell");
}

TEST(StraightRun, GivenLoadAndSpeedsWithoutPositions) {
  auto s = synthetic(2.0, 0.2, 400, 12);
  for (std::size_t k = 0; k < s.pos_t_s.size(); ++k) {
    s.speed_t_s.push_back(s.pos_t_s[k]);
    s.speed_m_s.push_back(0.8 * 0.05 * 2.0);
  }
  s.pos_t_s.clear();
  s.x_m.clear();
  s.y_m.clear();
  s.yaw_rad.clear();
  s.load_t_s.clear();
  s.load_n.clear();
  RunOptions o;
  o.load_override_n = 123;
  const auto p = analyse_run(s, o);
  EXPECT_NEAR(p.point.slip, 0.2, 1e-3);
  EXPECT_EQ(p.point.net_force_n, 123);
  EXPECT_EQ(p.speed_source, "speed");
  EXPECT_EQ(p.load_source, "given");
}

TEST(StraightRun, RefusesRunsThatCannotGiveAPoint) {
  auto why = [](const RunSeries& s, RunOptions o = {}) {
    try {
      analyse_run(s, o);
    } catch (const IdentError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why(synthetic(2.0, 0.05, 100, 4)).find("shorter than"), std::string::npos);
  auto no_load = synthetic(2.0, 0.05, 100, 12);
  no_load.load_t_s.clear();
  no_load.load_n.clear();
  EXPECT_NE(why(no_load).find("drawbar"), std::string::npos);
  auto still = synthetic(0.0, 0.05, 100, 12);
  EXPECT_NE(why(still).find("never turned"), std::string::npos);
  auto backwards = synthetic(2.0, 0.05, 100, 12);
  backwards.track_t_s.back() = 0;
  EXPECT_NE(why(backwards).find("backwards"), std::string::npos);
  RunSeries empty;
  EXPECT_NE(why(empty).find("fewer than 10"), std::string::npos);
}
