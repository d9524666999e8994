// The operating region (guidance/region.hpp): inside/outside, distances, clamping, parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "guidance/region.hpp"
#include "params/params.hpp"

namespace tp::guidance {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(OperatingRegion, DefaultIsThePapersBed) {
  const OperatingRegion r;
  EXPECT_TRUE(r.contains(3.0, 1.85));
  EXPECT_TRUE(r.contains(0.0, 0.0));  // edges are inside
  EXPECT_TRUE(r.contains(6.0, 3.7));
  EXPECT_FALSE(r.contains(6.01, 1.0));
  EXPECT_FALSE(r.contains(1.0, -0.01));
  EXPECT_EQ(r.describe(), "[0.00, 6.00] x [0.00, 3.70] m");
  EXPECT_NO_THROW(r.validate());
}

TEST(OperatingRegion, NonFiniteIsNeverInside) {
  const OperatingRegion r;
  EXPECT_FALSE(r.contains(kNan, 1.0));
  EXPECT_FALSE(r.contains(1.0, kNan));
  EXPECT_FALSE(r.contains(kInf, 1.0));
  EXPECT_FALSE(r.contains(1.0, 1.0, kNan));
  EXPECT_FALSE(r.contains(1e308, 1.0));
  EXPECT_FALSE(r.contains(1e308, 1.0, 1.0));
  EXPECT_EQ(r.distance_outside_m(kNan, 1.0), kInf);
  EXPECT_EQ(r.edge_distance_m(1.0, -kInf), -kInf);
  const auto c = r.clamp(kNan, 1.0);
  EXPECT_DOUBLE_EQ(c.first, 3.0);
  EXPECT_DOUBLE_EQ(c.second, 1.85);
}

TEST(OperatingRegion, MarginGrowsOrShrinks) {
  const OperatingRegion r;
  EXPECT_FALSE(r.contains(6.2, 1.0));
  EXPECT_TRUE(r.contains(6.2, 1.0, 0.25));
  EXPECT_FALSE(r.contains(6.3, 1.0, 0.25));
  EXPECT_TRUE(r.contains(0.5, 0.5, -0.5));
  EXPECT_FALSE(r.contains(0.4, 1.0, -0.5));
}

TEST(OperatingRegion, DistancesOutsideAndToTheEdge) {
  const OperatingRegion r;
  EXPECT_DOUBLE_EQ(r.distance_outside_m(3.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(r.distance_outside_m(6.0, 1.0), 0.0);
  EXPECT_NEAR(r.distance_outside_m(6.5, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(r.distance_outside_m(-0.3, 1.0), 0.3, 1e-12);
  EXPECT_NEAR(r.distance_outside_m(9.0, 7.7), 5.0, 1e-12);  // past a corner: 3-4-5
  EXPECT_NEAR(r.distance_outside_m(1e308, 1.0), 1e308, 1e292);
  EXPECT_NEAR(r.edge_distance_m(3.0, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(r.edge_distance_m(5.8, 1.85), 0.2, 1e-12);
  EXPECT_NEAR(r.edge_distance_m(6.5, 1.0), -0.5, 1e-12);
}

TEST(OperatingRegion, ClampGivesTheNearestPointInside) {
  const OperatingRegion r;
  auto c = r.clamp(7.0, -1.0);
  EXPECT_DOUBLE_EQ(c.first, 6.0);
  EXPECT_DOUBLE_EQ(c.second, 0.0);
  c = r.clamp(2.0, 1.0);
  EXPECT_DOUBLE_EQ(c.first, 2.0);
  EXPECT_DOUBLE_EQ(c.second, 1.0);
}

TEST(OperatingRegion, ParametersAndValidation) {
  tp::params::Registry reg;
  OperatingRegion r;
  r.declare(reg);
  reg.set("region.x_min_m", "-1");
  reg.set("region.x_max_m", "10");
  EXPECT_TRUE(r.contains(-0.5, 1.0));
  EXPECT_THROW(reg.set("region.y_max_m", "nan"), tp::params::ParamError);
  EXPECT_THROW(reg.set("region.y_max_m", "1e9"), tp::params::ParamError);
  reg.set("region.y_max_m", "-2");  // below y_min_m: a contradiction
  EXPECT_THROW(r.validate(), tp::params::ParamError);
  OperatingRegion flat;
  flat.x_max_m = flat.x_min_m;
  EXPECT_THROW(flat.validate(), tp::params::ParamError);
}

}  // namespace
}  // namespace tp::guidance
