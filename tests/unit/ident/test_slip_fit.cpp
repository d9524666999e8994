// tp::ident fits: recover known line and Wong parameters from noisy synthetic points, reject
// inputs that cannot be identified, and write curve files control's loader accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "control/slip_curve.hpp"
#include "ident/slip_fit.hpp"
#include "vehicle/traction.hpp"

using namespace tp::ident;

namespace {

double wong_model(double i, double a, double s, double r) {
  return a * tp::vehicle::wong_shear_ratio(i, 1.0, s) - r;
}

std::vector<SlipPoint> noisy(const std::vector<double>& slips,
                             const std::function<double(double)>& f, double sd, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> n(0, sd);
  std::vector<SlipPoint> out;
  for (double i : slips) out.push_back({i, f(i) + n(g)});
  return out;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(LineFit, RecoversTheLineFromNoisyPoints) {
  // The paper's line: 0 N at 3 % slip, 589 N at 25 %.
  const double k = 589.0 / 0.22;
  const auto pts = noisy(
      {0.0, 0.03, 0.06, 0.1, 0.13, 0.17, 0.21, 0.25}, [&](double i) { return k * (i - 0.03); }, 5.0,
      1);
  const auto f = fit_line(pts);
  EXPECT_NEAR(f.slope_n, k, 0.02 * k);
  EXPECT_NEAR(f.zero_force_slip, 0.03, 0.002);
  EXPECT_GT(f.stats.r2, 0.999);
  EXPECT_LT(f.stats.rms_residual_n, 8.0);
  EXPECT_GT(f.stats.rms_residual_n, 1.0);  // the noise is there, not fitted away
  EXPECT_EQ(f.stats.parameters, 2);
}

TEST(WongFit, RecoversTheSoilFromNoisyPoints) {
  // The plant's default soil: A = 962.5 N, l_c/K = 0.8/0.025 = 32, R = 344 N.
  const double a = 962.5, s = 32.0, r = 344.0;
  const auto pts = noisy(
      {-0.05, 0.0, 0.02, 0.035, 0.05, 0.08, 0.12, 0.18, 0.26, 0.4},
      [&](double i) { return wong_model(i, a, s, r); }, 3.0, 2);
  const auto w = fit_wong(pts);
  EXPECT_NEAR(w.f_max_total_n, a, 0.03 * a);
  EXPECT_NEAR(w.shape, s, 0.1 * s);
  EXPECT_NEAR(w.resistance_n, r, 0.03 * r);
  // True zero: bisection on the model.
  double lo = 0, hi = 0.2;
  for (int k = 0; k < 60; ++k)
    (wong_model(0.5 * (lo + hi), a, s, r) < 0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(w.zero_force_slip, lo, 0.001);
  EXPECT_NEAR(w.force_n(w.zero_force_slip), 0.0, 1e-6);
  EXPECT_GT(w.slope_at_zero_n, 0);
  EXPECT_GT(w.stats.r2, 0.9999);
  // On curved data the line is the worse model.
  const auto l = fit_line(pts);
  EXPECT_GT(l.stats.residual_std_n, 5 * w.stats.residual_std_n);
}

TEST(WongFit, ANearlyStraightCurveStillFits) {
  const auto pts = noisy(
      {0.0, 0.05, 0.1, 0.15, 0.2}, [](double i) { return 2000 * (i - 0.03); }, 2.0, 3);
  const auto w = fit_wong(pts);
  EXPECT_NEAR(w.zero_force_slip, 0.03, 0.003);
  EXPECT_LT(w.stats.rms_residual_n, 5.0);
}

TEST(Fits, RejectTooFewPointsWithTheReason) {
  try {
    fit_line({{0.03, 0}, {0.1, 200}});
    FAIL() << "two points accepted";
  } catch (const IdentError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  try {
    fit_wong({{0.03, 0}, {0.1, 200}, {0.2, 400}});
    FAIL() << "three points accepted for three parameters";
  } catch (const IdentError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 4"), std::string::npos) << e.what();
  }
}

TEST(Fits, RejectDegenerateSlipsAndBadValues) {
  auto reason = [](const std::vector<SlipPoint>& p) {
    try {
      fit_line(p);
    } catch (const IdentError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(reason({{0.05, 0}, {0.05, 100}, {0.0505, 200}}).find("span"), std::string::npos);
  EXPECT_NE(reason({{0.0, 0}, {NAN, 100}, {0.1, 200}}).find("not finite"), std::string::npos);
  EXPECT_NE(reason({{0.0, 0}, {1.0, 100}, {0.1, 200}}).find("outside"), std::string::npos);
  EXPECT_NE(reason({{0.0, 50}, {0.05, 50}, {0.1, 50}}).find("equal"), std::string::npos);
  EXPECT_NE(reason({{0.0, 300}, {0.05, 200}, {0.1, 100}}).find("falls"), std::string::npos);
}

TEST(CurveFile, LineAndWongFilesLoadWithControlsLoader) {
  const auto line = fit_line({{0.0, -80}, {0.03, 0}, {0.1, 190}, {0.25, 589}});
  const auto lf = slip_curve_file([&](double i) { return line.force_n(i); }, -0.1, 0.25, 2,
                                  line.zero_force_slip, "test", "line", {"a comment"});
  const auto lc = tp::control::SlipCurve::load(write_temp("tp_ident_line.yaml", lf.yaml));
  EXPECT_NEAR(lc.zero_force_slip(), line.zero_force_slip, 1e-6);
  EXPECT_EQ(lc.points().size(), 3u);  // ends + the zero
  EXPECT_EQ(lc.source(), "test");

  const WongFit w = fit_wong(noisy(
      {-0.05, 0.0, 0.03, 0.06, 0.1, 0.2, 0.3},
      [](double i) { return wong_model(i, 962.5, 32, 344); }, 1.0, 4));
  const auto wf = slip_curve_file([&](double i) { return w.force_n(i); }, -0.1, 0.6, 40,
                                  w.zero_force_slip, "test \"quoted\"", "wong", {});
  const auto wc = tp::control::SlipCurve::load(write_temp("tp_ident_wong.yaml", wf.yaml));
  EXPECT_NEAR(wc.zero_force_slip(), w.zero_force_slip, 1e-6);
  EXPECT_NEAR(wc.total_net_force_n(0.3), w.force_n(0.3), 5.0);
  EXPECT_GE(wc.points().size(), 40u);
}

TEST(CurveFile, RejectsBadRangesAndFallingCurves) {
  auto f = [](double i) { return 1000 * i; };
  EXPECT_THROW(slip_curve_file(f, 0.2, 0.1, 10, NAN, "", "", {}), IdentError);
  EXPECT_THROW(slip_curve_file(f, -0.1, 1.0, 10, NAN, "", "", {}), IdentError);
  EXPECT_THROW(slip_curve_file([](double i) { return -i; }, -0.1, 0.5, 10, NAN, "", "", {}),
               IdentError);
}
