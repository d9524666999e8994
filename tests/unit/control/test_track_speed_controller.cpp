// TrackSpeedController: Eq. 18-25 numbers, signs, limits, anti-windup, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/track_speed_controller.hpp"
#include "params/params.hpp"

using tp::control::ControlInputs;
using tp::control::ControllerParams;
using tp::control::ControlOutput;
using tp::control::SlipCurve;
using tp::control::TrackSpeedController;

namespace {

// 2000 N per unit slip (total), zero at 3 %; total force range [-260, 600] N.
SlipCurve test_curve() {
  return SlipCurve::from_points({{-0.10, -260.0}, {0.03, 0.0}, {0.33, 600.0}});
}

tp::vehicle::VehicleParams vehicle() {
  tp::vehicle::VehicleParams v;  // b = 0.275 m, r = 0.05 m
  return v;
}

ControllerParams params_with(double kvp, double kvi, double kpd, double kpp, double kpsi,
                             double inertia) {
  ControllerParams p;
  p.gains = {kvp, kvi, kpd, kpp, kpsi};
  p.model_mass_kg = 167.0;
  p.model_inertia_kg_m2 = inertia;
  return p;
}

ControlInputs straight(double v_d, double v) {
  ControlInputs in;
  in.v_d_m_s = v_d;
  in.v_m_s = v;
  return in;
}

}  // namespace

TEST(TrackSpeedController, StraightWithZeroErrorRunsBothTracksAtTheEquilibriumSlip) {
  TrackSpeedController c(ControllerParams{}, vehicle(), test_curve());
  const ControlOutput out = c.update(straight(0.1, 0.1), 0.05);
  ASSERT_TRUE(out.valid);
  EXPECT_DOUBLE_EQ(out.slip_left_d, 0.03);
  EXPECT_DOUBLE_EQ(out.slip_right_d, 0.03);
  EXPECT_NEAR(out.left_rad_s, 0.1 / (0.05 * 0.97), 1e-12);  // 2.0619 rad/s
  EXPECT_NEAR(out.right_rad_s, 0.1 / (0.05 * 0.97), 1e-12);
  EXPECT_DOUBLE_EQ(out.f_sigma_n, 0.0);
  EXPECT_DOUBLE_EQ(out.f_delta_n, 0.0);
  EXPECT_FALSE(out.saturated);
}

TEST(TrackSpeedController, ForceSplitEq18To21) {
  // Table 2 gains, I = 5988. e_v = 0.01 m/s, one 0.1 s step: int e_v = 0.001 m.
  TrackSpeedController c(params_with(20, 3, 0.1, 0.05, 0.02, 5988), vehicle(), test_curve());
  ControlInputs in = straight(0.1, 0.09);
  in.psi_d_rad = 0.01;        // e_psi = 0.01 rad
  in.yaw_rate_rad_s = 0.002;  // edot_psi = -0.002 rad/s
  const ControlOutput out = c.update(in, 0.1);
  ASSERT_TRUE(out.valid);
  EXPECT_NEAR(c.velocity_integral_m(), 0.001, 1e-15);
  EXPECT_NEAR(out.e_v_m_s, 0.01, 1e-15);
  EXPECT_NEAR(out.e_psi_rad, 0.01, 1e-15);
  // Eq. 18: 167 * (20 * 0.01 + 3 * 0.001) = 33.901 N.
  EXPECT_NEAR(out.f_sigma_n, 33.901, 1e-9);
  // Eq. 19: -(5988 / 0.275) * (0.1 * -0.002 + 0.05 * 0.01) = -21774.545 * 0.0003 = -6.5323636 N.
  EXPECT_NEAR(out.f_delta_n, -6.5323636364, 1e-9);
  // Eq. 20-21.
  EXPECT_NEAR(out.f_left_n, 13.6843181818, 1e-9);
  EXPECT_NEAR(out.f_right_n, 20.2166818182, 1e-9);
  // Slips from the curve at twice the track force: 0.03 + 2 F / 2000.
  EXPECT_NEAR(out.slip_left_d, 0.0436843181818, 1e-12);
  EXPECT_NEAR(out.slip_right_d, 0.0502166818182, 1e-12);
  // Eq. 24-25 with k_psi = 0.02: 0.1 / (0.05 (1 - i)) -/+ 0.02 * 0.01.
  EXPECT_NEAR(out.left_rad_s, 2.0911596190, 1e-9);
  EXPECT_NEAR(out.right_rad_s, 2.1059434488, 1e-9);
  EXPECT_FALSE(out.saturated);
}

TEST(TrackSpeedController, TrackSpeedsEq22To25ForGivenSlips) {
  // Only k_psiP acts in Eq. 19, with I/b = 2.75/0.275 = 10: F_delta = -10 * e_psi.
  TrackSpeedController c(params_with(0, 0, 0, 1, 0.5, 2.75), vehicle(), test_curve());
  ControlInputs in = straight(0.2, 0.2);
  in.psi_rate_d_rad_s = 0.1;  // tracks' reference ground speeds 0.2 -/+ 0.0275
  in.yaw_rate_rad_s = 0.1;
  in.psi_d_rad = 2.0;  // e_psi = 2 rad: F_delta = -20 N, F_L = -10 N, F_R = +10 N
  const ControlOutput out = c.update(in, 0.05);
  ASSERT_TRUE(out.valid);
  EXPECT_NEAR(out.f_delta_n, -20.0, 1e-12);
  EXPECT_NEAR(out.slip_left_d, 0.02, 1e-12);   // 0.03 - 20/2000
  EXPECT_NEAR(out.slip_right_d, 0.04, 1e-12);  // 0.03 + 20/2000
  // Eq. 24: 0.1725 / (0.05 * 0.98) - 0.5 * 2 = 2.5204082; Eq. 25: 0.2275 / (0.05 * 0.96) + 1.
  EXPECT_NEAR(out.left_rad_s, 2.5204081633, 1e-9);
  EXPECT_NEAR(out.right_rad_s, 5.7395833333, 1e-9);
}

TEST(TrackSpeedController, PositiveHeadingErrorSpeedsUpTheRightTrack) {
  ControlInputs in = straight(0.1, 0.1);
  in.psi_d_rad = 0.1;  // target counter-clockwise (to the left)
  // Through the force path only (Eq. 19-23).
  TrackSpeedController force_only(params_with(0, 0, 0.1, 0.5, 0.0, 5988), vehicle(), test_curve());
  ControlOutput out = force_only.update(in, 0.05);
  EXPECT_LT(out.f_delta_n, 0.0);
  EXPECT_GT(out.f_right_n, out.f_left_n);
  EXPECT_GT(out.slip_right_d, out.slip_left_d);
  EXPECT_GT(out.right_rad_s, out.left_rad_s);
  // Through the direct term only (Eq. 24-25): exactly +-k_psi e_psi about the nominal speed.
  TrackSpeedController direct_only(params_with(0, 0, 0, 0, 2.0, 19.1), vehicle(), test_curve());
  out = direct_only.update(in, 0.05);
  const double nominal = 0.1 / (0.05 * 0.97);
  EXPECT_NEAR(out.right_rad_s - nominal, 0.2, 1e-12);
  EXPECT_NEAR(out.left_rad_s - nominal, -0.2, 1e-12);
  // A yaw rate above the desired one (edot < 0) brakes the turn: the left track speeds up.
  in.psi_d_rad = 0.0;
  in.yaw_rate_rad_s = 0.05;
  TrackSpeedController damping(params_with(0, 0, 0.1, 0.5, 0.0, 5988), vehicle(), test_curve());
  out = damping.update(in, 0.05);
  EXPECT_GT(out.left_rad_s, out.right_rad_s);
}

TEST(TrackSpeedController, HeadingErrorIsWrapped) {
  TrackSpeedController c(params_with(0, 0, 0, 0, 1.0, 19.1), vehicle(), test_curve());
  ControlInputs in = straight(0.1, 0.1);
  in.psi_d_rad = 3.1;
  in.psi_rad = -3.1;  // 6.2 rad apart the long way; -0.0832 rad the short way
  const ControlOutput out = c.update(in, 0.05);
  EXPECT_NEAR(out.e_psi_rad, 6.2 - 2 * M_PI, 1e-12);
  EXPECT_GT(out.left_rad_s, out.right_rad_s);  // turn clockwise
  EXPECT_NEAR(tp::control::wrap_angle_rad(M_PI), M_PI, 1e-15);
  EXPECT_NEAR(tp::control::wrap_angle_rad(-M_PI), M_PI, 1e-15);
}

TEST(TrackSpeedController, IntegralStopsGrowingWhileTheForceIsSaturated) {
  ControllerParams p = params_with(0, 1.0, 0, 0, 0, 19.1);
  p.integral_force_limit_n = 1e4;  // not the limit under test
  TrackSpeedController c(p, vehicle(), test_curve());
  // e_v = 0.5: +0.05 m per 0.1 s step; 0.3 m/s stays below the sprocket limit even at 33 % slip.
  const ControlInputs in = straight(0.3, -0.2);
  double first_saturated = -1.0;
  for (int k = 0; k < 200; ++k) {
    const ControlOutput out = c.update(in, 0.1);
    if (out.force_limited && first_saturated < 0) first_saturated = c.velocity_integral_m();
  }
  // 167 * int > 600 N first at int = 3.6 m (72 steps); it must not grow after that.
  ASSERT_GT(first_saturated, 0.0);
  EXPECT_NEAR(first_saturated, 3.6, 1e-9);
  EXPECT_NEAR(c.velocity_integral_m(), first_saturated, 1e-12);
  // Reversing the error unwinds at once: the force leaves the limit on the first step.
  const ControlOutput back = c.update(straight(0.3, 0.8), 0.1);
  EXPECT_NEAR(c.velocity_integral_m(), 3.55, 1e-9);
  EXPECT_NEAR(back.f_sigma_n, 167 * 3.55, 1e-9);
  EXPECT_FALSE(back.force_limited);
}

TEST(TrackSpeedController, IntegralStopsGrowingWhileTheSprocketsAreSaturated) {
  ControllerParams p = params_with(0, 1.0, 0, 0, 0, 19.1);
  p.max_sprocket_rad_s = 2.0;  // 0.2 m/s needs 4.12 rad/s
  TrackSpeedController c(p, vehicle(), test_curve());
  for (int k = 0; k < 10; ++k) {
    const ControlOutput out = c.update(straight(0.2, 0.05), 0.1);
    EXPECT_TRUE(out.speed_limited);
  }
  EXPECT_DOUBLE_EQ(c.velocity_integral_m(), 0.0);
}

TEST(TrackSpeedController, IntegralForceIsClamped) {
  ControllerParams p = params_with(0, 1.0, 0, 0, 0, 19.1);
  p.integral_force_limit_n = 100.0;
  TrackSpeedController c(p, vehicle(), test_curve());
  ControlOutput out;
  for (int k = 0; k < 100; ++k) out = c.update(straight(0.2, 0.1), 0.1);
  EXPECT_NEAR(c.velocity_integral_m(), 100.0 / 167.0, 1e-12);
  EXPECT_NEAR(out.f_sigma_n, 100.0, 1e-9);
  c.reset();
  EXPECT_DOUBLE_EQ(c.velocity_integral_m(), 0.0);
}

TEST(TrackSpeedController, HeadingHasPriorityInTheForceLimits) {
  // Huge heading and speed errors: F_delta gets the whole span (600 + 260)/2 = 430 N, F_sigma
  // what is left: -260 + 430 = 170 N. Each track ends exactly at a curve end.
  TrackSpeedController c(params_with(20, 0, 0, 0.5, 0, 5988), vehicle(), test_curve());
  ControlInputs in = straight(0.1, 0.0);
  in.psi_d_rad = 1.0;
  const ControlOutput out = c.update(in, 0.05);
  EXPECT_TRUE(out.force_limited);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.f_delta_n, -430.0, 1e-9);
  EXPECT_NEAR(out.f_sigma_n, 170.0, 1e-9);
  EXPECT_NEAR(out.f_left_n, -130.0, 1e-9);
  EXPECT_NEAR(out.f_right_n, 300.0, 1e-9);
  EXPECT_NEAR(out.slip_left_d, -0.10, 1e-12);
  EXPECT_NEAR(out.slip_right_d, 0.33, 1e-12);
}

TEST(TrackSpeedController, SprocketSaturationKeepsTheRatio) {
  ControllerParams p = params_with(0, 0, 0, 0, 1.0, 19.1);
  p.max_sprocket_rad_s = 3.0;
  TrackSpeedController c(p, vehicle(), test_curve());
  ControlInputs in = straight(0.2, 0.2);
  in.psi_d_rad = 0.5;
  // Unlimited: 0.2/(0.05*0.97) -/+ 0.5 = 3.6237 and 4.6237 rad/s.
  const double left_free = 0.2 / (0.05 * 0.97) - 0.5;
  const double right_free = 0.2 / (0.05 * 0.97) + 0.5;
  const ControlOutput out = c.update(in, 0.05);
  EXPECT_TRUE(out.speed_limited);
  EXPECT_NEAR(out.right_rad_s, 3.0, 1e-12);
  EXPECT_NEAR(out.left_rad_s, 3.0 * left_free / right_free, 1e-12);
}

TEST(TrackSpeedController, MaxSlipClampKeepsTheSpeedFinite) {
  // A curve reaching slip 1.5 would make 1/(1 - i) negative; max_slip cuts it at 0.5.
  ControllerParams p = params_with(20, 0, 0, 0, 0, 19.1);
  p.max_slip = 0.5;
  p.max_sprocket_rad_s = 1000;
  TrackSpeedController c(p, vehicle(),
                         SlipCurve::from_points({{-0.1, -100}, {0.0, 0}, {1.5, 1500}}));
  const ControlOutput out = c.update(straight(0.1, -5.0), 0.05);  // e_v = 5.1: 17034 N asked
  EXPECT_TRUE(out.slip_clamped);
  EXPECT_DOUBLE_EQ(out.slip_left_d, 0.5);
  EXPECT_NEAR(out.left_rad_s, 0.1 / (0.05 * 0.5), 1e-12);
}

TEST(TrackSpeedController, BackwardTrackInAPivotTurn) {
  TrackSpeedController c(params_with(20, 0, 0, 0, 0, 19.1), vehicle(), test_curve());
  ControlInputs in = straight(0.0, 0.0);
  in.psi_rate_d_rad_s = 0.2;  // left track -0.055 m/s, right +0.055 m/s
  in.yaw_rate_rad_s = 0.2;
  ControlOutput out = c.update(in, 0.05);
  EXPECT_NEAR(out.left_rad_s, -0.055 / (0.05 * 0.97), 1e-12);
  EXPECT_NEAR(out.right_rad_s, 0.055 / (0.05 * 0.97), 1e-12);
  // Asking for forward force: the forward-running right track slips more, the backward-running
  // left track less (its positive slip would push backwards).
  in.v_d_m_s = 0.0;
  in.v_m_s = -0.01;  // e_v = +0.01: F_sigma = 33.4 N
  out = c.update(in, 0.05);
  EXPECT_GT(out.slip_right_d, 0.03);
  EXPECT_LT(out.slip_left_d, 0.03);
  EXPECT_NEAR(out.slip_left_d, 0.03 - 33.4 / 2000, 1e-12);
}

TEST(TrackSpeedController, NonFiniteInputGivesAZeroCommand) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  TrackSpeedController c(ControllerParams{}, vehicle(), test_curve());
  c.update(straight(0.1, 0.05), 0.1);
  const double integral = c.velocity_integral_m();
  ASSERT_GT(integral, 0.0);
  double ControlInputs::*fields[] = {
      &ControlInputs::v_d_m_s, &ControlInputs::psi_d_rad, &ControlInputs::psi_rate_d_rad_s,
      &ControlInputs::v_m_s,   &ControlInputs::psi_rad,   &ControlInputs::yaw_rate_rad_s};
  for (auto f : fields) {
    for (double bad : {nan, inf, -inf}) {
      ControlInputs in = straight(0.1, 0.05);
      in.*f = bad;
      const ControlOutput out = c.update(in, 0.1);
      EXPECT_FALSE(out.valid);
      EXPECT_FALSE(out.reason.empty());
      EXPECT_EQ(out.left_rad_s, 0.0);
      EXPECT_EQ(out.right_rad_s, 0.0);
      EXPECT_TRUE(std::isfinite(out.f_sigma_n) && std::isfinite(out.slip_left_d));
    }
  }
  ControlInputs yaw_nan = straight(0.1, 0.05);
  yaw_nan.yaw_rate_rad_s = nan;
  EXPECT_NE(c.update(yaw_nan, 0.1).reason.find("yaw_rate_rad_s"), std::string::npos);
  ControlInputs huge = straight(1e300, 0.05);  // finite, but would overflow Eq. 18 to inf
  const ControlOutput out_huge = c.update(huge, 0.1);
  EXPECT_FALSE(out_huge.valid);
  EXPECT_NE(out_huge.reason.find("beyond"), std::string::npos);
  EXPECT_EQ(out_huge.left_rad_s, 0.0);
  for (double dt : {0.0, -0.1, nan, inf}) {
    const ControlOutput out = c.update(straight(0.1, 0.05), dt);
    EXPECT_FALSE(out.valid) << dt;
    EXPECT_EQ(out.left_rad_s, 0.0);
  }
  EXPECT_DOUBLE_EQ(c.velocity_integral_m(), integral);  // bad input never integrates
}

TEST(TrackSpeedController, RejectsBadConstruction) {
  using tp::params::ParamError;
  const auto curve = test_curve();
  // The curve must contain zero net force.
  EXPECT_THROW(TrackSpeedController(ControllerParams{}, vehicle(),
                                    SlipCurve::from_points({{0.03, 10.0}, {0.25, 589.0}})),
               ParamError);
  // max_slip below the equilibrium slip.
  ControllerParams p;
  p.max_slip = 0.02;
  EXPECT_THROW(TrackSpeedController(p, vehicle(), curve), ParamError);
  p = ControllerParams{};
  p.gains.k_psi = -1;
  EXPECT_THROW(TrackSpeedController(p, vehicle(), curve), ParamError);
  p = ControllerParams{};
  p.max_slip = 1.0;
  EXPECT_THROW(p.validate(), ParamError);
  p = ControllerParams{};
  p.model_inertia_kg_m2 = std::nan("");
  EXPECT_THROW(p.validate(), ParamError);
  auto v = vehicle();
  v.sprocket_radius_m = 0;
  EXPECT_THROW(TrackSpeedController(ControllerParams{}, v, curve), ParamError);
}

TEST(ControllerParams, DeclaresEveryMemberWithBounds) {
  ControllerParams p;
  tp::params::Registry r;
  p.declare(r, "control.");
  EXPECT_EQ(r.names().size(), 10u);
  r.set("control.k_psi", "0.5");
  r.set("control.model_inertia_kg_m2", "5988");
  EXPECT_DOUBLE_EQ(p.gains.k_psi, 0.5);
  EXPECT_DOUBLE_EQ(p.model_inertia_kg_m2, 5988.0);
  EXPECT_THROW(r.set("control.max_slip", "1.0"), tp::params::ParamError);
  EXPECT_THROW(r.set("control.k_v_p", "-1"), tp::params::ParamError);
  EXPECT_NO_THROW(p.validate());
}
