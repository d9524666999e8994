// tp::control — named gain sets for the track-speed controller (Hong et al., Tables 2 and 3).
//
// Which inertia each preset puts into Eq. 19, and why:
//  - "paper_sim" (Table 2) and "paper_exp" (Table 3) use I = 5988 kg m^2, the paper's Table 1
//    value. F_delta in Eq. 19 depends only on the products I*k_psiD and I*k_psiP, so the paper's
//    heading gains only mean what the authors tuned when they are paired with the I they used.
//    (Table 3 does not say which I the experiment used; Table 1's is assumed.) A 167 kg,
//    0.9 m x 0.75 m vehicle really has about 19 kg m^2 (DESIGN.md), which is what the plant uses.
//  - "trackpilot_start" uses the physical I = 19.1 kg m^2 with gains chosen for it by the model
//    below; "trackpilot" (the default) is what tp-tune made of them
//    (sim/bench/tuned/trackpilot.sets).
//
// The paper's LOS value is the look-ahead constant K of Eq. 11 (distance K*L ahead); it belongs to
// guidance and is carried here only so a caller can reproduce a paper run with one name.
//
// How the "trackpilot_start" gains were chosen. Linearise the plant about straight running at v_d
// with the slip curve's slope k_c (2677 N per unit slip, total) and equilibrium slip i0 (0.03): the
// tracks are stiff speed sources through the soil — the yaw rate follows a change of the sprocket
// speeds with a lag tau = I v_d / ((1 - i0) k_c b^2), about 10 ms for I = 19.1 at 0.1 m/s — so
// the quasi-static yaw rate is
//   psidot = psidot_d + G (k_psiD edot + k_psiP e) + K e,
//   G = v_d I_model / ((1 - i0) k_c b^2)   (0.0097 s at 0.1 m/s),   K = (1 - i0) r k_psi / b,
// and the heading error decays at lambda = (G k_psiP + K) / (1 + G k_psiD), first order (the
// second-order pole at ~1/tau is far away, so there is no overshoot).
//  - k_psi = 3 gives K = 0.53 1/s on its own, which works at any speed (the force path Eq. 19-23
//    has no authority when the tracks stand still: G is proportional to v_d).
//  - k_psiP = 50, k_psiD = 10: Eq. 15's own model then has w_n = 7.1 rad/s, zeta = 0.71, and the
//    slip model adds G k_psiP = 0.49 1/s at 0.1 m/s. Total lambda = 0.93 1/s at 0.1 m/s (0.74 at
//    0.05 m/s), a 1.1 s time constant: about 14 times faster than the LOS path convergence v/(K L)
//    = 0.07 1/s for K = 1.5, slow enough not to amplify heading noise from the camera fix.
//    For comparison, paper_exp with I = 5988 gives lambda = 1.2 1/s in the same model; with
//    I = 19.1 it would give 0.02 1/s — the paper's gains are useless without the paper's I.
//    |F_delta| reaches the curve's limit (468 N) at about 0.15 rad heading error.
//  - Velocity: the same linearisation gives e_v (1 + H k_vP) = d - H k_vI int e_v with
//    H = v_d M / ((1 - i0) k_c) = 0.0064 s at 0.1 m/s, d a speed deficit (e.g. hose drag). The
//    slip itself is already a stiff speed loop; the PI removes d: k_vP = 20, k_vI = 50 remove it
//    with a 3.5 s time constant at 0.1 m/s (Eq. 14's model: w_n = 7.1 rad/s, zeta = 1.4).
//    integral_force_limit_n = 300 N (half the paper's 589 N) bounds the integral.
// These were the starting point. tp-tune (sim/bench) tuned them against the plant in simulation,
// over the paper's 5 manoeuvres x 4 scenarios (nominal, sensor noise x3, a 100 N swaying hose, soil
// R +50 %), with guidance's fillet corners (objective 0.379 m -> 0.259 m). That result is the
// "trackpilot" preset: k_vP 4.2, k_vI 3.26, k_psiD 22.5, k_psiP 31.25, k_psi 10.7. In the same
// model it gives K = 1.89 1/s and G k_psiP = 0.30 1/s, 1 + G k_psiD = 1.22, so lambda = 1.8 1/s at
// 0.1 m/s, a 0.56 s time constant, most of it from the direct k_psi term. The velocity loop is
// softer than the starting point (the soil's slip is already a stiff speed loop; a hard PI only
// amplifies the sensed speed noise). It was tuned with K = 0.25 (K L = 0.22 m); the shipped
// missions keep the paper's K, with which the preset is still far ahead of trackpilot_start
// (circle RMS 3.0 mm against 16.7 mm, sensor seed 7).
#pragma once

#include <string>
#include <vector>

#include "control/track_speed_controller.hpp"

namespace tp::control {

struct ControlPreset {
  std::string name;
  ControlGains gains;
  double model_inertia_kg_m2 = 0.0;  ///< I used in Eq. 19 [kg m^2]
  double los_k = 0.0;                ///< the look-ahead constant K the gains were tuned with [-]
  std::string doc;                   ///< where the numbers come from
};

/// Names of all presets, in a fixed order: paper_sim, paper_exp, trackpilot_start, trackpilot.
std::vector<std::string> preset_names();

/// The preset called `name`; throws tp::params::ParamError listing the known names otherwise.
const ControlPreset& find_preset(const std::string& name);

/// Sets the gains and model inertia of `params` from the preset (limits and mass are kept).
/// Returns the preset (e.g. for its los_k). Throws like find_preset.
const ControlPreset& apply_preset(const std::string& name, ControllerParams& params);

}  // namespace tp::control
