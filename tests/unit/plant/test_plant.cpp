// The soft-soil tracked-vehicle plant: rest, straight running, spinning, the hose, motors, input
// and parameter checks, integration accuracy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "params/params.hpp"
#include "sim/model/plant.hpp"
#include "vehicle/traction.hpp"

using tp::sim::Plant;
using tp::sim::PlantParams;

namespace {

constexpr double kDt = 1e-3;
constexpr double kPi = 3.14159265358979323846;

void run(Plant& p, double seconds, double dt = kDt) {
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k < n; ++k) p.step(dt);
}

std::string source_dir() {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return s ? s : ".";
}

}  // namespace

TEST(Plant, AtRestStaysAtRest) {
  Plant p{PlantParams{}};
  p.reset(1.0, 2.0, 0.5);
  run(p, 1.0);  // disabled
  p.set_drive(0.0, 0.0, true);
  run(p, 1.0);  // enabled, zero command
  const auto& s = p.state();
  EXPECT_EQ(s.x_m, 1.0);
  EXPECT_EQ(s.y_m, 2.0);
  EXPECT_EQ(s.yaw_rad, 0.5);
  EXPECT_EQ(s.vx_m_s, 0.0);
  EXPECT_EQ(s.vy_m_s, 0.0);
  EXPECT_EQ(s.yaw_rate_rad_s, 0.0);
  EXPECT_EQ(s.left_angle_rad, 0.0);
  EXPECT_NEAR(s.time_s, 2.0, 1e-9);
}

TEST(Plant, StraightRunSettlesWhereTractionBalancesResistance) {
  const PlantParams pp;
  Plant p{pp};
  const double w = 2.06;  // rad/s; r w = 0.103 m/s
  p.set_drive(w, w, true);
  run(p, 10.0);
  const auto& s = p.state();
  // Symmetric: no yaw, no side slip.
  EXPECT_NEAR(s.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(s.vy_m_s, 0.0, 1e-12);
  EXPECT_NEAR(s.y_m, 0.0, 1e-12);
  // Force balance 2 F(i) = R: the slip where the Fig. 11 curve crosses zero (~0.030).
  const double i0 =
      tp::vehicle::slip_for_net_force_total(0.0, pp.soil, pp.vehicle, pp.vehicle_load_n()).slip;
  EXPECT_NEAR(s.slip_left, i0, 2e-5);
  EXPECT_NEAR(s.slip_right, i0, 2e-5);
  EXPECT_NEAR(s.slip_left, 0.030, 0.001);
  EXPECT_NEAR(s.traction_left_n + s.traction_right_n, pp.soil.motion_resistance_n, 0.05);
  EXPECT_NEAR(s.traction_left_n + s.traction_right_n + s.resistance_left_n + s.resistance_right_n,
              0.0, 0.05);
  // Eq. 4: v = r w (1 - i) = 0.05 * 2.06 * 0.97 = 0.0999 m/s.
  EXPECT_NEAR(s.vx_m_s, 0.05 * w * (1 - i0), 1e-6);
  EXPECT_NEAR(s.left_rad_s, w, 1e-9);
}

TEST(Plant, OppositeSprocketsSpinInPlaceAboutTheCentre) {
  Plant p{PlantParams{}};
  p.reset(3.0, 1.85, 0.0);
  p.set_drive(-2.0, 2.0, true);
  run(p, 5.0);
  const auto& s = p.state();
  EXPECT_GT(s.yaw_rate_rad_s, 0.2);  // counter-clockwise: right track forward
  EXPECT_NEAR(s.x_m, 3.0, 1e-9);
  EXPECT_NEAR(s.y_m, 1.85, 1e-9);
  EXPECT_NEAR(s.vx_m_s, 0.0, 1e-9);
  EXPECT_NEAR(s.turn_centre_x_m, 0.0, 1e-6);
  EXPECT_NEAR(s.slip_left, -s.slip_right, 1e-9);
  EXPECT_GT(s.slip_right, 0.05);  // skid steering on soft soil needs a lot of slip
  // Lateral forces cancel, their moment resists the turn.
  EXPECT_NEAR(s.lateral_force_n, 0.0, 1e-6);
  EXPECT_LT(s.lateral_moment_n_m, 0.0);
}

TEST(Plant, HoseAtTheCentreMakesItDriftSidewaysAtTheLateralCreepSpeed) {
  PlantParams pp;
  pp.hose.force_n = 100.0;
  pp.hose.direction_rad = kPi / 2;  // world +y, the vehicle faces +x
  pp.hose.attach_x_m = 0.0;         // no moment
  Plant p{pp};
  p.set_drive(2.06, 2.06, true);
  run(p, 10.0);
  const auto& s = p.state();
  // Lateral balance: mu_t W tanh(vy / v_s) = F  =>  vy = v_s atanh(F / (mu_t W)).
  const double mu_w = 0.3 * 167.0 * 9.81;                         // 491.48 N
  EXPECT_NEAR(s.vy_m_s, 0.005 * std::atanh(100.0 / mu_w), 1e-6);  // 1.03 mm/s
  EXPECT_NEAR(s.yaw_rad, 0.0, 1e-9);
  EXPECT_GT(s.y_m, 0.009);  // ~10 s of drift
  EXPECT_NEAR(s.hose_fy_n, 100.0, 1e-9);
  EXPECT_NEAR(s.hose_fx_n, 0.0, 1e-9);
}

TEST(Plant, LateralHoseShiftsTheTurningCentre) {
  auto turn = [](double hose_n) {
    PlantParams pp;
    pp.hose.force_n = hose_n;
    pp.hose.direction_rad = kPi / 2;
    pp.hose.attach_x_m = -0.3;
    Plant p{pp};
    p.set_drive(2.403, 1.717, true);  // ratio 1.4, right turn
    run(p, 3.0);
    return p.state();
  };
  const auto free = turn(0.0);
  const auto pulled = turn(100.0);
  ASSERT_LT(free.yaw_rate_rad_s, -0.02);
  // Without a hose only the tiny centripetal force shifts the centre (M v r = 0.7 N).
  EXPECT_LT(std::abs(free.turn_centre_x_m), 0.01);
  EXPECT_GT(std::abs(pulled.turn_centre_x_m - free.turn_centre_x_m), 0.03);
  EXPECT_GT(pulled.vy_m_s, 1e-3);  // drifting towards the pull
  EXPECT_GT(pulled.y_m - free.y_m, 0.002);
}

TEST(Plant, SteadyTurnLateralForceIsTheCentripetalForce) {
  // Body-frame Eq. 2 with the cross-coupling term: M (vy' + vx r) = F_y; steady, F_y = M vx r.
  Plant p{PlantParams{}};
  p.set_drive(2.943, 1.177, true);
  run(p, 5.0);
  const auto& s = p.state();
  const double centripetal_n = 167.0 * s.vx_m_s * s.yaw_rate_rad_s;
  ASSERT_LT(centripetal_n, -1.0);  // a right turn at ~0.095 m/s, r ~ -0.13 rad/s: ~ -2 N
  EXPECT_NEAR(s.lateral_force_n, centripetal_n, 1e-3);
  // The contact therefore slides outward a little: the centre sits slightly off the middle.
  EXPECT_NE(s.turn_centre_x_m, 0.0);
  EXPECT_LT(std::abs(s.turn_centre_x_m), 0.01);
}

TEST(Plant, HoseDirectionSwaysSlowly) {
  PlantParams pp;
  pp.hose.force_n = 100.0;
  pp.hose.direction_rad = 0.0;
  pp.hose.sway_amplitude_rad = 0.5;
  pp.hose.sway_period_s = 100.0;
  pp.hose.attach_x_m = 0.0;
  Plant p{pp};
  EXPECT_NEAR(p.state().hose_fx_n, 100.0, 1e-9);
  run(p, 25.0, 0.01);  // a quarter period: direction 0.5 rad
  EXPECT_NEAR(p.state().hose_fx_n, 100.0 * std::cos(0.5), 1e-6);
  EXPECT_NEAR(p.state().hose_fy_n, 100.0 * std::sin(0.5), 1e-6);
}

TEST(Plant, HosePullBehindTheCentreYawsAStraightRun) {
  PlantParams pp;
  pp.hose.force_n = 100.0;
  pp.hose.direction_rad = kPi / 2;
  pp.hose.attach_x_m = -0.3;  // pulls the rear to +y: nose swings to -y (clockwise)
  Plant p{pp};
  p.set_drive(2.06, 2.06, true);
  run(p, 10.0);
  EXPECT_LT(p.state().yaw_rad, -0.01);
  EXPECT_NE(p.state().turn_centre_x_m, 0.0);
}

TEST(Plant, MotorLimitsAreRespected) {
  PlantParams pp;  // 6 rad/s, 5 rad/s^2, tau 0.05 s
  Plant p{pp};
  p.set_drive(100.0, -100.0, true);
  EXPECT_EQ(p.state().left_cmd_rad_s, 6.0);
  EXPECT_EQ(p.state().right_cmd_rad_s, -6.0);
  double prev = 0;
  for (int k = 0; k < 3000; ++k) {
    p.step(kDt);
    const double w = p.state().left_rad_s;
    EXPECT_LE(w - prev, 5.0 * kDt + 1e-12);
    EXPECT_LE(std::abs(w), 6.0 + 1e-12);
    prev = w;
  }
  EXPECT_NEAR(p.state().left_rad_s, 6.0, 1e-6);
  EXPECT_NEAR(p.state().right_rad_s, -6.0, 1e-6);
}

TEST(Plant, SmallCommandsFollowTheFirstOrderLag) {
  Plant p{PlantParams{}};
  p.set_drive(0.1, 0.1, true);  // a 0.1 rad/s step needs 2 rad/s^2 at most: below the limit
  run(p, 0.05);                 // one time constant
  EXPECT_NEAR(p.state().left_rad_s, 0.1 * (1 - std::exp(-1.0)), 1e-6);
}

TEST(Plant, DisabledCommandsZero) {
  Plant p{PlantParams{}};
  p.set_drive(2.0, 2.0, true);
  run(p, 2.0);
  ASSERT_GT(p.state().vx_m_s, 0.05);
  p.set_drive(2.0, 2.0, false);
  EXPECT_EQ(p.state().left_cmd_rad_s, 0.0);
  EXPECT_FALSE(p.state().drive_enabled);
  run(p, 3.0);
  EXPECT_NEAR(p.state().left_rad_s, 0.0, 1e-12);
  EXPECT_NEAR(p.state().vx_m_s, 0.0, 1e-6);
}

TEST(Plant, NonFiniteDriveIsIgnoredAndCounted) {
  Plant p{PlantParams{}};
  p.set_drive(std::numeric_limits<double>::quiet_NaN(), 1.0, true);
  EXPECT_EQ(p.rejected_drive_count(), 1u);
  EXPECT_EQ(p.state().left_cmd_rad_s, 0.0);
  EXPECT_EQ(p.state().right_cmd_rad_s, 1.0);
  p.set_drive(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
              true);
  EXPECT_EQ(p.rejected_drive_count(), 2u);
  EXPECT_EQ(p.state().left_cmd_rad_s, 0.0);
  EXPECT_EQ(p.state().right_cmd_rad_s, 0.0);
  p.set_drive(1.0, 1.0, true);
  EXPECT_EQ(p.rejected_drive_count(), 2u);
  run(p, 1.0);
  EXPECT_TRUE(std::isfinite(p.state().x_m));
}

TEST(Plant, BadInputRejected) {
  Plant p{PlantParams{}};
  EXPECT_THROW(p.step(0.0), std::invalid_argument);
  EXPECT_THROW(p.step(-1e-3), std::invalid_argument);
  EXPECT_THROW(p.step(std::nan("")), std::invalid_argument);
  EXPECT_THROW(p.step(0.1), std::invalid_argument);
  EXPECT_THROW(p.reset(std::nan(""), 0, 0), std::invalid_argument);
}

TEST(Plant, BadParamsRejected) {
  PlantParams stuck;
  stuck.soil.motion_resistance_n = 1000.0;  // above 2 F_max g(1) = 932 N: could never move
  EXPECT_THROW(Plant{stuck}, tp::params::ParamError);
  PlantParams motor;
  motor.motor.time_constant_s = 0;
  EXPECT_THROW(Plant{motor}, tp::params::ParamError);
  PlantParams geom;
  geom.vehicle.half_gauge_m = 0.5;  // tracks outside the body
  EXPECT_THROW(Plant{geom}, tp::params::ParamError);
  PlantParams hose;
  hose.hose.force_n = std::nan("");
  EXPECT_THROW(Plant{hose}, tp::params::ParamError);
  PlantParams pts;
  pts.lateral_points = 1;
  EXPECT_THROW(Plant{pts}, tp::params::ParamError);
}

TEST(Plant, OneMillisecondStepsMatchFineSteps) {
  auto turn = [](double dt) {
    Plant p{PlantParams{}};
    p.set_drive(2.943, 1.177, true);  // ratio 2.5, the sharpest open-loop turn
    run(p, 10.0, dt);
    return p.state();
  };
  const auto coarse = turn(1e-3);
  const auto fine = turn(1e-4);
  EXPECT_NEAR(coarse.x_m, fine.x_m, 1e-3);
  EXPECT_NEAR(coarse.y_m, fine.y_m, 1e-3);
  EXPECT_NEAR(coarse.yaw_rad, fine.yaw_rad, 1e-3);
  EXPECT_NEAR(coarse.vx_m_s, fine.vx_m_s, 1e-5);
}

TEST(Plant, ConstantStepsAreStableAtCrawlSpeed) {
  // Near zero speed the traction slope per m/s is largest (stiffest); must not oscillate.
  Plant p{PlantParams{}};
  p.set_drive(0.02, 0.02, true);  // 1 mm/s of track speed, below the slip speed floor
  run(p, 2.0);
  const double v1 = p.state().vx_m_s;
  run(p, 0.001);
  EXPECT_NEAR(p.state().vx_m_s, v1, 1e-9);
  EXPECT_GT(v1, 0.0);
  EXPECT_LT(v1, 0.001);
}

TEST(Plant, SprocketAngleIntegratesSpeed) {
  Plant p{PlantParams{}};
  p.set_drive(1.0, -0.5, true);
  run(p, 5.0);
  const double before_l = p.state().left_angle_rad, before_r = p.state().right_angle_rad;
  run(p, 2.0);
  EXPECT_NEAR(p.state().left_angle_rad - before_l, 2.0, 1e-6);
  EXPECT_NEAR(p.state().right_angle_rad - before_r, -1.0, 1e-6);
}

TEST(Plant, YawIsWrapped) {
  Plant p{PlantParams{}};
  p.reset(0, 0, 3.0 * kPi);
  EXPECT_NEAR(p.state().yaw_rad, kPi, 1e-12);
  p.set_drive(-2.0, 2.0, true);
  for (int k = 0; k < 30000; ++k) {
    p.step(kDt);
    ASSERT_LE(p.state().yaw_rad, kPi);
    ASSERT_GT(p.state().yaw_rad, -kPi);
  }
}

TEST(PlantParams, DeclaresEveryPartAndLoadsTheVehicleFile) {
  PlantParams pp;
  tp::params::Registry r;
  pp.declare(r, "");
  for (const char* key : {"vehicle.mass_kg", "soil.cohesion_pa", "motor.time_constant_s",
                          "hose.force_n", "hose.attach_x_m", "plant.gravity_m_s2"}) {
    EXPECT_TRUE(r.has(key)) << key;
  }
  ASSERT_NO_THROW(r.load_yaml_file(source_dir() + "/deploy/config/vehicle.yaml"));
  EXPECT_NO_THROW(pp.validate());
  r.set("hose.force_n", "50");
  EXPECT_EQ(pp.hose.force_n, 50.0);
  EXPECT_THROW(r.set("motor.max_speed_rad_s", "-1"), tp::params::ParamError);
}
