// SlipCurve: forward and inverse lookups, clamping, every rejection, YAML and CSV loading.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "control/slip_curve.hpp"
#include "params/params.hpp"

using tp::control::SlipCurve;
using tp::control::SlipForcePoint;
using tp::params::ParamError;

namespace {

// The paper's line: 0 N at 3 %, 589 N at 25 %, extended to -348.045 N at -10 %.
SlipCurve paper_line() {
  return SlipCurve::from_points({{-0.10, -348.045}, {0.03, 0.0}, {0.25, 589.0}});
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string reason_of(const std::vector<SlipForcePoint>& pts) {
  return SlipCurve::check_points(pts);
}

}  // namespace

TEST(SlipCurve, ForwardIsPiecewiseLinearAndHeldAtTheEnds) {
  const SlipCurve c = paper_line();
  EXPECT_DOUBLE_EQ(c.total_net_force_n(0.03), 0.0);
  EXPECT_DOUBLE_EQ(c.total_net_force_n(0.25), 589.0);
  EXPECT_NEAR(c.total_net_force_n(0.14), 294.5, 1e-9);        // half-way on the upper segment
  EXPECT_NEAR(c.total_net_force_n(-0.035), -174.0225, 1e-9);  // half-way on the lower segment
  EXPECT_DOUBLE_EQ(c.total_net_force_n(0.4), 589.0);          // no extrapolation
  EXPECT_DOUBLE_EQ(c.total_net_force_n(-0.5), -348.045);
}

TEST(SlipCurve, InverseAndClampFlag) {
  const SlipCurve c = paper_line();
  auto s = c.slip_for_total_force(294.5);
  EXPECT_NEAR(s.slip, 0.14, 1e-12);
  EXPECT_FALSE(s.clamped);
  s = c.slip_for_total_force(-174.0225);
  EXPECT_NEAR(s.slip, -0.035, 1e-12);
  EXPECT_FALSE(s.clamped);
  s = c.slip_for_total_force(589.0);  // the end point itself is inside
  EXPECT_DOUBLE_EQ(s.slip, 0.25);
  EXPECT_FALSE(s.clamped);
  s = c.slip_for_total_force(-348.045);
  EXPECT_DOUBLE_EQ(s.slip, -0.10);
  EXPECT_FALSE(s.clamped);
  s = c.slip_for_total_force(700.0);
  EXPECT_DOUBLE_EQ(s.slip, 0.25);
  EXPECT_TRUE(s.clamped);
  s = c.slip_for_total_force(-400.0);
  EXPECT_DOUBLE_EQ(s.slip, -0.10);
  EXPECT_TRUE(s.clamped);
}

TEST(SlipCurve, SummaryValues) {
  const SlipCurve c = paper_line();
  EXPECT_DOUBLE_EQ(c.zero_force_slip(), 0.03);
  EXPECT_DOUBLE_EQ(c.max_force_n(), 589.0);
  EXPECT_DOUBLE_EQ(c.min_force_n(), -348.045);
  EXPECT_DOUBLE_EQ(c.min_slip(), -0.10);
  EXPECT_DOUBLE_EQ(c.max_slip(), 0.25);
}

TEST(SlipCurve, NonLinearTableRoundTrips) {
  // Concave, Wong-like: 1000 N per unit slip, then 500.
  const SlipCurve c = SlipCurve::from_points({{0.0, 0.0}, {0.1, 100.0}, {0.3, 200.0}});
  EXPECT_NEAR(c.total_net_force_n(0.05), 50.0, 1e-12);
  EXPECT_NEAR(c.total_net_force_n(0.2), 150.0, 1e-12);
  EXPECT_NEAR(c.slip_for_total_force(150.0).slip, 0.2, 1e-12);
  EXPECT_NEAR(c.slip_for_total_force(100.0).slip, 0.1, 1e-12);
  for (int k = 0; k <= 30; ++k) {
    const double s = 0.01 * k;
    EXPECT_NEAR(c.slip_for_total_force(c.total_net_force_n(s)).slip, s, 1e-12);
  }
  // No zero crossing below the first point: the end slip nearest to zero force.
  const SlipCurve pos = SlipCurve::from_points({{0.05, 10.0}, {0.2, 100.0}});
  EXPECT_DOUBLE_EQ(pos.zero_force_slip(), 0.05);
}

TEST(SlipCurve, RejectsBadPointsWithAReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(reason_of({}).find("at least 2"), std::string::npos);
  EXPECT_NE(reason_of({{0.0, 0.0}}).find("at least 2"), std::string::npos);
  EXPECT_NE(reason_of({{0.0, 0.0}, {nan, 1.0}}).find("not finite"), std::string::npos);
  EXPECT_NE(reason_of({{0.0, 0.0}, {0.1, inf}}).find("not finite"), std::string::npos);
  EXPECT_NE(reason_of({{0.0, 0.0}, {0.0, 1.0}}).find("slip is not strictly increasing"),
            std::string::npos);
  EXPECT_NE(reason_of({{0.1, 0.0}, {0.0, 1.0}}).find("slip is not strictly increasing"),
            std::string::npos);
  EXPECT_NE(reason_of({{0.0, 5.0}, {0.1, 5.0}}).find("force is not strictly increasing"),
            std::string::npos);
  EXPECT_NE(reason_of({{0.0, 0.0}, {0.1, 9.0}, {0.2, 8.0}}).find("at point 2"), std::string::npos);
  EXPECT_EQ(reason_of({{0.0, 0.0}, {0.1, 9.0}}), "");
  EXPECT_THROW(SlipCurve::from_points({{0.0, 0.0}}), ParamError);
  EXPECT_THROW(SlipCurve::from_points({{0.0, 1.0}, {0.1, 0.0}}), ParamError);
}

TEST(SlipCurve, NonFiniteQueriesThrow) {
  const SlipCurve c = paper_line();
  EXPECT_THROW(c.total_net_force_n(std::nan("")), std::invalid_argument);
  EXPECT_THROW(c.slip_for_total_force(std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

TEST(SlipCurve, LoadsYamlWithSourceAndFit) {
  const auto path = write_file("curve_ok.yaml",
                               "source: \"test\"\nfit: \"two lines\"\n"
                               "points:\n  - [0.0, 0.0]\n  - [0.1, 100]\n  - [0.3, 200]\n");
  const SlipCurve c = SlipCurve::load(path);
  EXPECT_EQ(c.source(), "test");
  EXPECT_EQ(c.fit(), "two lines");
  ASSERT_EQ(c.points().size(), 3u);
  EXPECT_NEAR(c.slip_for_total_force(150.0).slip, 0.2, 1e-12);
}

TEST(SlipCurve, YamlRejections) {
  auto expect_error = [](const std::string& name, const std::string& text,
                         const std::string& needle) {
    const auto path = write_file(name, text);
    try {
      SlipCurve::load(path);
      ADD_FAILURE() << name << " loaded";
    } catch (const ParamError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_NE(what.find(path), std::string::npos) << what;  // the file is named
    }
  };
  expect_error("unknown_key.yaml", "points: [[0, 0], [0.1, 1]]\nslope: 3\n", "unknown key");
  expect_error("no_points.yaml", "source: x\n", "'points'");
  expect_error("triple.yaml", "points: [[0, 0, 1], [0.1, 1]]\n", "points[0]");
  expect_error("text.yaml", "points: [[0, 0], [abc, 1]]\n", "points[1]");
  expect_error("nan.yaml", "points: [[0, 0], [.nan, 1]]\n", "points[1]");
  expect_error("one_point.yaml", "points: [[0, 0]]\n", "at least 2");
  expect_error("decreasing.yaml", "points: [[0, 5], [0.1, 1]]\n", "force is not strictly");
  expect_error("list.yaml", "- [0, 0]\n", "mapping");
  EXPECT_THROW(SlipCurve::load(::testing::TempDir() + "/does_not_exist.yaml"), ParamError);
  EXPECT_THROW(SlipCurve::load(write_file("curve.txt", "0,0\n")), ParamError);  // extension
}

TEST(SlipCurve, LoadsCsv) {
  const auto path =
      write_file("curve_ok.csv", "# measured\nslip,total_net_force_n\n0.03, 0\n\n0.25,589\n");
  const SlipCurve c = SlipCurve::load(path);
  EXPECT_NEAR(c.slip_for_total_force(294.5).slip, 0.14, 1e-12);
  EXPECT_EQ(c.source(), path);
}

TEST(SlipCurve, CsvRejections) {
  auto expect_error = [](const std::string& name, const std::string& text,
                         const std::string& needle) {
    try {
      SlipCurve::load(write_file(name, text));
      ADD_FAILURE() << name << " loaded";
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("bad_header.csv", "slip,force\n0,0\n0.1,1\n", "header");
  expect_error("no_header.csv", "# nothing\n", "header");
  expect_error("bad_number.csv", "slip,total_net_force_n\n0,0\n0.1,1x\n", ":3:");
  expect_error("three_fields.csv", "slip,total_net_force_n\n0,0,0\n", "two comma-separated");
  expect_error("one_row.csv", "slip,total_net_force_n\n0,0\n", "at least 2");
}

TEST(SlipCurve, PaperFileMatchesFig11Facts) {
  const char* src = std::getenv("TP_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "TP_SOURCE_DIR is set by ctest";
  const SlipCurve c = SlipCurve::load(std::string(src) + "/deploy/config/slip_curve_paper.yaml");
  EXPECT_DOUBLE_EQ(c.zero_force_slip(), 0.03);
  EXPECT_DOUBLE_EQ(c.max_force_n(), 589.0);
  EXPECT_DOUBLE_EQ(c.max_slip(), 0.25);
  EXPECT_DOUBLE_EQ(c.min_slip(), -0.10);
  // One straight line: the slope below 3 % equals the one above (589 / 0.22 N per unit slip).
  const double slope_hi = 589.0 / 0.22;
  EXPECT_NEAR(c.total_net_force_n(-0.10) / -0.13, slope_hi, 0.01);
  // A track asking for 100 N: total 200 N, slip 0.03 + 200 / slope.
  EXPECT_NEAR(c.slip_for_total_force(2 * 100.0).slip, 0.03 + 200.0 / slope_hi, 1e-12);
  EXPECT_FALSE(c.source().empty());
}
