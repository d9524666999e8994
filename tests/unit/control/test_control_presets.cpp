// Presets (Tables 2 and 3, trackpilot) and a closed-loop check of the trackpilot heading design
// on a small quasi-static slip-curve plant (Eq. 16-17 with the curve as the traction law).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/control_presets.hpp"
#include "params/params.hpp"
#include "vehicle/kinematics.hpp"

using tp::control::apply_preset;
using tp::control::ControllerParams;
using tp::control::find_preset;
using tp::control::preset_names;

TEST(ControlPresets, NamesInOrder) {
  EXPECT_EQ(preset_names(),
            (std::vector<std::string>{"paper_sim", "paper_exp", "trackpilot_start", "trackpilot"}));
}

TEST(ControlPresets, PaperSimIsTable2) {
  const auto& p = find_preset("paper_sim");
  EXPECT_DOUBLE_EQ(p.gains.k_psi_d, 0.1);
  EXPECT_DOUBLE_EQ(p.gains.k_psi_p, 0.05);
  EXPECT_DOUBLE_EQ(p.gains.k_v_p, 20.0);
  EXPECT_DOUBLE_EQ(p.gains.k_v_i, 3.0);
  EXPECT_DOUBLE_EQ(p.gains.k_psi, 0.02);
  EXPECT_DOUBLE_EQ(p.los_k, 1.5);
  EXPECT_DOUBLE_EQ(p.model_inertia_kg_m2, 5988.0);
}

TEST(ControlPresets, PaperExpIsTable3) {
  const auto& p = find_preset("paper_exp");
  EXPECT_DOUBLE_EQ(p.gains.k_psi_d, 0.1);  // k_delta1
  EXPECT_DOUBLE_EQ(p.gains.k_psi_p, 0.5);  // k_delta2
  EXPECT_DOUBLE_EQ(p.gains.k_v_p, 60.0);   // k_sigma1
  EXPECT_DOUBLE_EQ(p.gains.k_v_i, 0.2);    // k_sigma2
  EXPECT_DOUBLE_EQ(p.gains.k_psi, 0.1);
  EXPECT_DOUBLE_EQ(p.los_k, 1.0);
  EXPECT_DOUBLE_EQ(p.model_inertia_kg_m2, 5988.0);
}

TEST(ControlPresets, TrackpilotUsesThePhysicalInertiaAndIsTheDefault) {
  const auto& p = find_preset("trackpilot");
  EXPECT_DOUBLE_EQ(p.model_inertia_kg_m2, 19.1);
  const ControllerParams defaults;
  EXPECT_DOUBLE_EQ(defaults.model_inertia_kg_m2, 19.1);
  EXPECT_DOUBLE_EQ(p.gains.k_v_p, defaults.gains.k_v_p);
  EXPECT_DOUBLE_EQ(p.gains.k_v_i, defaults.gains.k_v_i);
  EXPECT_DOUBLE_EQ(p.gains.k_psi_d, defaults.gains.k_psi_d);
  EXPECT_DOUBLE_EQ(p.gains.k_psi_p, defaults.gains.k_psi_p);
  EXPECT_DOUBLE_EQ(p.gains.k_psi, defaults.gains.k_psi);
  EXPECT_DOUBLE_EQ(p.gains.k_psi, 10.7);  // sim/bench/tuned/trackpilot.sets, rounded
  EXPECT_DOUBLE_EQ(p.los_k, 0.25);
}

TEST(ControlPresets, TrackpilotStartIsTheAnalyticalDesign) {
  const auto& p = find_preset("trackpilot_start");
  EXPECT_DOUBLE_EQ(p.model_inertia_kg_m2, 19.1);
  EXPECT_DOUBLE_EQ(p.gains.k_v_p, 20.0);
  EXPECT_DOUBLE_EQ(p.gains.k_v_i, 50.0);
  EXPECT_DOUBLE_EQ(p.gains.k_psi_d, 10.0);
  EXPECT_DOUBLE_EQ(p.gains.k_psi_p, 50.0);
  EXPECT_DOUBLE_EQ(p.gains.k_psi, 3.0);
}

TEST(ControlPresets, ApplySetsGainsAndInertiaOnly) {
  ControllerParams p;
  p.max_sprocket_rad_s = 4.0;
  p.model_mass_kg = 150.0;
  const auto& preset = apply_preset("paper_exp", p);
  EXPECT_EQ(preset.name, "paper_exp");
  EXPECT_DOUBLE_EQ(p.gains.k_v_p, 60.0);
  EXPECT_DOUBLE_EQ(p.model_inertia_kg_m2, 5988.0);
  EXPECT_DOUBLE_EQ(p.max_sprocket_rad_s, 4.0);
  EXPECT_DOUBLE_EQ(p.model_mass_kg, 150.0);
  EXPECT_NO_THROW(p.validate());
}

TEST(ControlPresets, UnknownNameListsTheKnownOnes) {
  ControllerParams p;
  try {
    apply_preset("paper", p);
    FAIL() << "no error";
  } catch (const tp::params::ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'paper'"), std::string::npos);
    for (const auto& n : preset_names()) EXPECT_NE(what.find(n), std::string::npos) << what;
  }
  EXPECT_DOUBLE_EQ(p.gains.k_psi, 10.7);  // untouched
}

namespace {

struct StepResponse {
  double time_to_63_s = -1;  // first time the heading reached 63 % of the step
  double overshoot_rad = 0;  // max heading beyond the target
  double final_error_rad = 0;
  double final_speed_m_s = 0;
};

// Heading step of 0.2 rad at 0.1 m/s. Plant: M vdot = F_L + F_R, I psi_ddot = b (F_R - F_L),
// each track's net force = curve(slip)/2 with the slip of Eq. 4-5. Controller at 20 Hz.
StepResponse heading_step(const std::string& preset, double plant_inertia_kg_m2, double t_end_s) {
  const auto curve =
      tp::control::SlipCurve::from_points({{-0.10, -348.045}, {0.03, 0.0}, {0.25, 589.0}});
  tp::vehicle::VehicleParams veh;
  ControllerParams cp;
  apply_preset(preset, cp);
  tp::control::TrackSpeedController ctl(cp, veh, curve);

  const double target = 0.2, dt_plant = 1e-4, dt_ctl = 0.05;
  const int sub = static_cast<int>(std::lround(dt_ctl / dt_plant));
  double v = 0.1, psi = 0, rate = 0;
  StepResponse res;
  tp::control::ControlInputs in;
  in.v_d_m_s = 0.1;
  in.psi_d_rad = target;
  for (int k = 0; k * dt_ctl < t_end_s; ++k) {
    in.v_m_s = v;
    in.psi_rad = psi;
    in.yaw_rate_rad_s = rate;
    const auto cmd = ctl.update(in, dt_ctl);
    for (int j = 0; j < sub; ++j) {
      const double sl = tp::vehicle::track_slip(
          cmd.left_rad_s, tp::vehicle::left_ground_speed(v, rate, veh.half_gauge_m),
          veh.sprocket_radius_m);
      const double sr = tp::vehicle::track_slip(
          cmd.right_rad_s, tp::vehicle::right_ground_speed(v, rate, veh.half_gauge_m),
          veh.sprocket_radius_m);
      const double fl = 0.5 * curve.total_net_force_n(sl);
      const double fr = 0.5 * curve.total_net_force_n(sr);
      v += dt_plant * (fl + fr) / veh.mass_kg;
      rate += dt_plant * veh.half_gauge_m * (fr - fl) / plant_inertia_kg_m2;
      psi += dt_plant * rate;
    }
    const double t = (k + 1) * dt_ctl;
    if (res.time_to_63_s < 0 && psi >= 0.632 * target) res.time_to_63_s = t;
    res.overshoot_rad = std::max(res.overshoot_rad, psi - target);
  }
  res.final_error_rad = target - psi;
  res.final_speed_m_s = v;
  return res;
}

}  // namespace

TEST(ControlPresets, TrackpilotStartHeadingLoopIsWellDampedOnThePhysicalPlant) {
  const StepResponse r = heading_step("trackpilot_start", 19.1, 15.0);
  // Design: first order at ~0.9 1/s at 0.1 m/s (time constant ~1.1 s).
  EXPECT_GT(r.time_to_63_s, 0.5);
  EXPECT_LT(r.time_to_63_s, 2.0);
  EXPECT_LT(r.overshoot_rad, 0.01);  // 5 % of the step
  EXPECT_LT(std::abs(r.final_error_rad), 1e-3);
  EXPECT_NEAR(r.final_speed_m_s, 0.1, 2e-3);
}

TEST(ControlPresets, TrackpilotHeadingLoopIsFasterAndStillWellDamped) {
  const StepResponse r = heading_step("trackpilot", 19.1, 15.0);
  // The same model gives ~1.8 1/s at 0.1 m/s for the tuned gains (time constant ~0.56 s).
  EXPECT_GT(r.time_to_63_s, 0.25);
  EXPECT_LT(r.time_to_63_s, 1.0);
  EXPECT_LT(r.overshoot_rad, 0.01);  // 5 % of the step
  EXPECT_LT(std::abs(r.final_error_rad), 1e-3);
  EXPECT_NEAR(r.final_speed_m_s, 0.1, 2e-3);
}
