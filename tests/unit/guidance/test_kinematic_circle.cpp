// The corner cutting of Eq. 11 (DESIGN.md, "Notes on the paper"), shown on the r = 1 m circle
// mission with a unicycle that follows psi_d exactly: the paper law settles about R cos(K L / R)
// from the centre, the tangent law stays on the circle.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "mission_files.hpp"

namespace tg = tp::guidance;
namespace tt = tp::guidance::test;

namespace {
constexpr double kCx_m = 3.0, kCy_m = 1.85, kR_m = 1.0, kLeadIn_m = 1.0;
constexpr double kPi = 3.14159265358979323846;

struct CircleRun {
  tt::KinematicRun run;
  double max_circle_error_m = 0;                      // |r - R| once on the circle (s > lead-in)
  double settled_min_r_m = 1e9, settled_max_r_m = 0;  // second half-lap
  double settled_rate_rad_s = 0;                      // mean filtered heading rate there
};

CircleRun fly_circle(const char* name, double dt_s) {
  CircleRun c;
  double rate_sum = 0;
  int rate_n = 0;
  c.run = tt::fly(tt::load(name), tg::GuidanceParams{}, dt_s,
                  [&](double x, double y, const tg::GuidanceOutput& o) {
                    const double r = std::hypot(x - kCx_m, y - kCy_m);
                    const double arc_m = o.status.along_track_m - kLeadIn_m;
                    if (arc_m > 0) {
                      c.max_circle_error_m = std::max(c.max_circle_error_m, std::abs(r - kR_m));
                    }
                    if (arc_m > kPi * kR_m && arc_m < 2 * kPi * kR_m - 0.3) {
                      c.settled_min_r_m = std::min(c.settled_min_r_m, r);
                      c.settled_max_r_m = std::max(c.settled_max_r_m, r);
                      rate_sum += o.reference.heading_rate_rad_s;
                      ++rate_n;
                    }
                  });
  c.settled_rate_rad_s = rate_n ? rate_sum / rate_n : 0;
  return c;
}
}  // namespace

TEST(KinematicCircle, PaperLosCutsInsideByAboutRCosTheta) {
  const auto c = fly_circle("circle_r1_0p1_paper", 0.05);
  const double theory_r_m = kR_m * std::cos(0.9 / kR_m);  // K L = 1 * 0.9 m: 0.622 m
  std::cout << "paper_los: max circle error " << c.max_circle_error_m << " m, max path error "
            << c.run.max_path_error_m << " m, settled r " << c.settled_min_r_m << ".."
            << c.settled_max_r_m << " m (R cos theta " << theory_r_m << "), rate "
            << c.settled_rate_rad_s << " rad/s\n";
  EXPECT_TRUE(c.run.completed);
  EXPECT_GT(c.max_circle_error_m, 0.30);
  EXPECT_LT(c.max_circle_error_m, 0.42);
  EXPECT_GT(c.settled_min_r_m, theory_r_m - 0.01);  // still closing in on R cos theta
  EXPECT_LT(c.settled_max_r_m, theory_r_m + 0.06);
}

TEST(KinematicCircle, TangentLosStaysWithinMillimetres) {
  const auto c = fly_circle("circle_r1_0p1", 0.05);
  std::cout << "tangent_los: max circle error " << c.max_circle_error_m << " m, max path error "
            << c.run.max_path_error_m << " m, settled r " << c.settled_min_r_m << ".."
            << c.settled_max_r_m << " m, rate " << c.settled_rate_rad_s << " rad/s\n";
  EXPECT_TRUE(c.run.completed);
  EXPECT_LT(c.max_circle_error_m, 0.01);
  EXPECT_LT(c.run.max_path_error_m, 0.01);
  // Eq. 22-23's feed-forward: psi_d turns at v / R = 0.1 rad/s once round the circle.
  EXPECT_NEAR(c.settled_rate_rad_s, 0.1, 0.005);
  EXPECT_NEAR(c.run.time_s, (kLeadIn_m + 2 * kPi * kR_m) / 0.1, 2.0);
}
