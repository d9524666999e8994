// deploy/config/slip_curve_plant.yaml (written by tp-soil-curve) must still be what the plant's
// soil model gives for deploy/config/vehicle.yaml: control reads that file as the identified
// curve, so a change of soil or vehicle parameters without regenerating it fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "control/slip_curve.hpp"
#include "params/params.hpp"
#include "sim/model/plant_params.hpp"
#include "vehicle/traction.hpp"

namespace {

std::string config_dir() {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return d ? std::string(d) + "/deploy/config" : "";
}

class SlipCurveFile : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(config_dir().empty()) << "TP_SOURCE_DIR is not set (run through ctest)";
    tp::params::Registry r;
    plant.declare(r, "");
    r.load_yaml_file(config_dir() + "/vehicle.yaml");
    plant.validate();
  }
  tp::sim::PlantParams plant;
};

}  // namespace

TEST_F(SlipCurveFile, TheModelGivesFig11sFacts) {
  // By hand: 2 F_max = 2 c A + W tan(phi) = 2 * 2560 * 0.16 + 167 * 9.81 * tan(5 deg)
  //        = 819.2 + 143.33 = 962.53 N; at slip 1, K / (i lc) = 0.025 / 0.8 and exp(-32) ~ 0,
  // so 2 F = 962.53 * 0.96875 = 932.45 N, minus R = 344 N: 588.45 N (the paper's ~589 N).
  const double load_n = plant.vehicle_load_n();
  EXPECT_NEAR(load_n, 1638.27, 1e-9);
  EXPECT_NEAR(tp::vehicle::net_force_total_n(1.0, plant.soil, plant.vehicle, load_n), 588.45, 0.05);
  // Zero net force at about 3 % slip.
  const auto zero = tp::vehicle::slip_for_net_force_total(0.0, plant.soil, plant.vehicle, load_n);
  EXPECT_FALSE(zero.saturated);
  EXPECT_NEAR(zero.slip, 0.03, 0.001);
}

TEST_F(SlipCurveFile, EveryPointMatchesTheSoilModel) {
  const auto curve = tp::control::SlipCurve::load(config_dir() + "/slip_curve_plant.yaml");
  ASSERT_EQ(curve.points().size(), 36u);
  EXPECT_DOUBLE_EQ(curve.min_slip(), -0.1);
  EXPECT_DOUBLE_EQ(curve.max_slip(), 0.6);
  const double load_n = plant.vehicle_load_n();
  for (const auto& p : curve.points()) {
    const double model_n =
        tp::vehicle::net_force_total_n(p.slip, plant.soil, plant.vehicle, load_n);
    EXPECT_NEAR(p.total_net_force_n, model_n, 0.5) << "slip " << p.slip;
  }
  // Hand check of the last point: i lc / K = 19.2, so 2 F = 962.53 (1 - 1/19.2) = 912.40 N,
  // 568.40 N net.
  EXPECT_NEAR(curve.max_force_n(), 568.40, 0.05);
}

TEST_F(SlipCurveFile, ZeroForceSlipIsThreePercent) {
  const auto curve = tp::control::SlipCurve::load(config_dir() + "/slip_curve_plant.yaml");
  EXPECT_NEAR(curve.zero_force_slip(), 0.03, 0.001);
  EXPECT_LT(curve.min_force_n(), 0.0);
  EXPECT_GT(curve.max_force_n(), 0.0);
}
