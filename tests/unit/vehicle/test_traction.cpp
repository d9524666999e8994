// Wong's traction law, the Fig. 11 net-force curve and the soil parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "params/params.hpp"
#include "vehicle/traction.hpp"

namespace tv = tp::vehicle;

namespace {

constexpr double kLoadN = 167.0 * 9.81;  // the vehicle in air: 1638.27 N
constexpr double kK = 0.025;
constexpr double kLc = 0.8;

std::string source_dir() {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return s ? s : ".";
}

}  // namespace

TEST(Wong, HandComputedValues) {
  // x = i lc / K; F/F_max = 1 - (1 - e^-x)/x.
  // i = 0.1: x = 3.2, e^-3.2 = 0.0407622, 1 - 0.9592378/3.2 = 0.7002382.
  EXPECT_NEAR(tv::wong_shear_ratio(0.1, kK, kLc), 0.7002382, 1e-6);
  // i = 0.03: x = 0.96, e^-0.96 = 0.3828929, 1 - 0.6171071/0.96 = 0.3571801.
  EXPECT_NEAR(tv::wong_shear_ratio(0.03, kK, kLc), 0.3571801, 1e-6);
  // i = 1: x = 32, e^-32 ~ 1e-14: 1 - 1/32.
  EXPECT_NEAR(tv::wong_shear_ratio(1.0, kK, kLc), 0.96875, 1e-12);
  // Thrust scales with F_max.
  EXPECT_NEAR(tv::wong_traction_n(0.1, 400.0, kK, kLc), 400.0 * 0.7002382, 1e-3);
}

TEST(Wong, ContinuousAtZeroWithSlopeLcOver2K) {
  EXPECT_EQ(tv::wong_shear_ratio(0.0, kK, kLc), 0.0);
  // Near zero the ratio is x/2 = i lc / (2K) = 16 i.
  EXPECT_NEAR(tv::wong_shear_ratio(1e-12, kK, kLc), 1.6e-11, 1e-20);
  EXPECT_NEAR(tv::wong_shear_ratio(1e-7, kK, kLc) / 1e-7, 16.0, 1e-4);
  // The series branch (x < 1e-3) and the exact branch agree where they meet: x = 1e-3 is
  // i = 1e-3 K / lc = 3.125e-5.
  const double i_edge = 1e-3 * kK / kLc;
  const double below = tv::wong_shear_ratio(i_edge * (1 - 1e-9), kK, kLc);
  const double above = tv::wong_shear_ratio(i_edge * (1 + 1e-9), kK, kLc);
  // The gap is the slope (~16) times the 2e-9 relative step: no jump between the branches.
  EXPECT_NEAR(above - below, 16.0 * 2e-9 * i_edge, 1e-14);
}

TEST(Wong, OddAndMonotonicAndBounded) {
  double prev = -2.0;
  for (double i = -3.0; i <= 3.0; i += 0.01) {
    const double g = tv::wong_shear_ratio(i, kK, kLc);
    EXPECT_NEAR(g, -tv::wong_shear_ratio(-i, kK, kLc), 1e-15);
    EXPECT_GT(g, prev) << "at slip " << i;
    EXPECT_LT(std::abs(g), 1.0);
    prev = g;
  }
}

TEST(Wong, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(tv::wong_shear_ratio(nan, kK, kLc), std::invalid_argument);
  EXPECT_THROW(tv::wong_shear_ratio(inf, kK, kLc), std::invalid_argument);
  EXPECT_THROW(tv::wong_shear_ratio(0.1, 0.0, kLc), std::invalid_argument);
  EXPECT_THROW(tv::wong_shear_ratio(0.1, -0.01, kLc), std::invalid_argument);
  EXPECT_THROW(tv::wong_shear_ratio(0.1, kK, 0.0), std::invalid_argument);
  EXPECT_THROW(tv::wong_traction_n(0.1, nan, kK, kLc), std::invalid_argument);
  EXPECT_THROW(tv::max_traction_n({}, {}, -1.0), std::invalid_argument);
  EXPECT_THROW(tv::net_force_total_n(nan, {}, {}, kLoadN), std::invalid_argument);
  EXPECT_THROW(tv::slip_for_net_force_total(nan, {}, {}, kLoadN), std::invalid_argument);
}

TEST(Traction, MaxTractionIsCohesionTimesAreaPlusLoadTanPhi) {
  // c A + W tan(phi) = 2560 Pa * (0.2 m * 0.8 m) + 819.135 N * tan(5 deg)
  //                  = 409.6 + 819.135 * 0.0874887 = 481.265 N.
  EXPECT_NEAR(tv::max_traction_n({}, {}, kLoadN / 2), 481.265, 1e-3);
  tv::SoilParams clay;
  clay.friction_angle_deg = 0;
  EXPECT_NEAR(tv::max_traction_n(clay, {}, kLoadN / 2), 409.6, 1e-9);  // load-independent
}

TEST(Traction, NetForceCurveMatchesFig11) {
  const tv::SoilParams soil;
  const tv::VehicleParams veh;
  // 2 * 481.265 * 0.96875 - 344 = 588.45 N at full slip: the ~589 N maximum of Fig. 11.
  EXPECT_NEAR(tv::net_force_total_n(1.0, soil, veh, kLoadN), 588.45, 0.05);
  // Tends there: 95 % of it by slip 0.5, and it keeps rising.
  EXPECT_GT(tv::net_force_total_n(0.5, soil, veh, kLoadN), 0.94 * 589.0);
  EXPECT_GT(tv::net_force_total_n(1.0, soil, veh, kLoadN),
            tv::net_force_total_n(0.5, soil, veh, kLoadN));
  // Zero at ~3 % slip: negative just below, positive just above.
  EXPECT_LT(tv::net_force_total_n(0.029, soil, veh, kLoadN), 0.0);
  EXPECT_GT(tv::net_force_total_n(0.031, soil, veh, kLoadN), 0.0);
  const auto zero = tv::slip_for_net_force_total(0.0, soil, veh, kLoadN);
  EXPECT_NEAR(zero.slip, 0.030, 0.0005);
  EXPECT_FALSE(zero.saturated);
  // At zero slip only the resistance is left.
  EXPECT_NEAR(tv::net_force_total_n(0.0, soil, veh, kLoadN), -344.0, 1e-9);
}

TEST(Traction, InverseCurve) {
  const tv::SoilParams soil;
  const tv::VehicleParams veh;
  for (double i : {-0.9, -0.2, 0.0, 0.05, 0.2, 0.7}) {
    const double f = tv::net_force_total_n(i, soil, veh, kLoadN);
    const auto back = tv::slip_for_net_force_total(f, soil, veh, kLoadN);
    EXPECT_NEAR(back.slip, i, 1e-9);
    EXPECT_FALSE(back.saturated);
  }
  const auto high = tv::slip_for_net_force_total(600.0, soil, veh, kLoadN);
  EXPECT_EQ(high.slip, 1.0);
  EXPECT_TRUE(high.saturated);
  const auto low = tv::slip_for_net_force_total(-5000.0, soil, veh, kLoadN);
  EXPECT_EQ(low.slip, -1.0);
  EXPECT_TRUE(low.saturated);
}

TEST(Traction, ResistanceOpposesMotionAndIsSmoothThroughZero) {
  const tv::SoilParams soil;  // R = 344 N, smoothing speed 5 mm/s
  EXPECT_EQ(tv::track_resistance_n(0.0, soil), 0.0);
  EXPECT_NEAR(tv::track_resistance_n(0.1, soil), -172.0, 1e-6);
  EXPECT_NEAR(tv::track_resistance_n(-0.1, soil), 172.0, 1e-6);
  // tanh(1) = 0.761594 at the smoothing speed.
  EXPECT_NEAR(tv::track_resistance_n(0.005, soil), -172.0 * 0.761594, 1e-3);
  EXPECT_THROW(tv::track_resistance_n(std::nan(""), soil), std::invalid_argument);
}

TEST(SoilParams, DefaultsAreValidAndDeclared) {
  tv::SoilParams soil;
  EXPECT_NO_THROW(soil.validate());
  tp::params::Registry r;
  soil.declare(r);
  EXPECT_TRUE(r.has("soil.cohesion_pa"));
  EXPECT_TRUE(r.has("soil.shear_deformation_modulus_m"));
  EXPECT_TRUE(r.has("soil.lateral_resistance_coeff"));
  r.set("soil.cohesion_pa", "3000");
  EXPECT_EQ(soil.cohesion_pa, 3000.0);
  EXPECT_THROW(r.set("soil.shear_deformation_modulus_m", "-0.1"), tp::params::ParamError);
  EXPECT_THROW(r.set("soil.friction_angle_deg", "nan"), tp::params::ParamError);
}

TEST(SoilParams, ContradictionsRejected) {
  tv::SoilParams none;
  none.cohesion_pa = 0;
  none.friction_angle_deg = 0;
  EXPECT_THROW(none.validate(), tp::params::ParamError);
  tv::SoilParams k0;
  k0.shear_deformation_modulus_m = 0;
  EXPECT_THROW(k0.validate(), tp::params::ParamError);
  tv::SoilParams neg;
  neg.motion_resistance_n = -1;
  EXPECT_THROW(neg.validate(), tp::params::ParamError);
  tv::SoilParams bad_speed;
  bad_speed.lateral_slip_speed_m_s = std::nan("");
  EXPECT_THROW(bad_speed.validate(), tp::params::ParamError);
}

TEST(SoilParams, VehicleYamlLoadsAndEqualsTheDefaults) {
  tp::params::Registry r;
  tv::VehicleParams veh;
  tv::SoilParams soil;
  veh.declare(r, "vehicle.");
  soil.declare(r, "soil.");
  ASSERT_NO_THROW(r.load_yaml_file(source_dir() + "/deploy/config/vehicle.yaml"));
  EXPECT_NO_THROW(veh.validate());
  EXPECT_NO_THROW(soil.validate());
  const tv::SoilParams d;
  EXPECT_EQ(soil.cohesion_pa, d.cohesion_pa);
  EXPECT_EQ(soil.motion_resistance_n, d.motion_resistance_n);
  EXPECT_EQ(soil.shear_deformation_modulus_m, d.shear_deformation_modulus_m);
  EXPECT_EQ(veh.inertia_kg_m2, tv::VehicleParams{}.inertia_kg_m2);
  // And the file's soil reproduces Fig. 11's facts.
  const double w = veh.mass_kg * 9.81;
  EXPECT_NEAR(tv::slip_for_net_force_total(0.0, soil, veh, w).slip, 0.03, 0.0005);
  EXPECT_NEAR(tv::net_force_total_n(1.0, soil, veh, w), 589.0, 2.0);
}
