// tp::guidance — can the vehicle follow this mission? Checks an operator runs before upload.
//
// Every finding names the way point (or -1 for the whole mission), a severity and the reason.
// A mission is feasible when it has no error; warnings say where tracking will be poorer.
//
// Limits and form: every problem validate_mission(m, effective_limits(p)) would refuse (way-point
// count, NaN/inf, repeated points, way points or start pose outside the operating region, speed
// above the limit, K*L outside its range, link-loss timeout outside its range, policy continue
// without the operator's permission; mission_problems in mission.hpp) is an error at its way
// point, so what the station calls feasible the vehicle accepts. Besides: segments shorter than
// min_segment_m (their direction is noise), a path that doubles back (turn >= 179 deg, its turn
// direction undefined), way points closer to the region's edge than half the vehicle's width,
// speed above what the tracks can give, speed below guidance's floor.
//
// Turning. Hong et al., "A path tracking control algorithm for underwater mining vehicles":
// Eq. 1-3 (forces and moments), Eq. 4-5 (slip), Eq. 6 in Wong's form (traction), Eq. 7-11 (LOS).
//
//  1. Turning moment the soil resists (Eq. 3's lateral term, uniform pressure, the plant's
//     Coulomb-like lateral law in its limit, turning centre at the mass centre):
//        M_r = mu_t W l_c / 4,   W = M g, l_c = 2 l the contact length.
//     A steady turn needs (Eq. 1 and 3 with zero accelerations)
//        F_o - R_o = M_r / (2 b),   F_i - R_i = -M_r / (2 b),
//     R_o = R/2, R_i = R/2 sign(v_i): the outer track's thrust F_o = R/2 + M_r/(2b) and the
//     inner track's F_i must lie within Wong's thrust at max_slip, F_max g(max_slip), with
//     F_max = c A + (W/2) tan(phi) and g(i) = 1 - K/(i l_c) (1 - exp(-i l_c/K)).
//     If they do not, the vehicle cannot turn on this soil at all (error).
//  2. Yaw-rate capability at speed v (Eq. 4-5 solved for the sprocket speed, w = v_track /
//     (r (1 - i))), with the outer slip i_o from g(i_o) = F_o / F_max and the sprocket limit
//     w_max (control.max_sprocket_rad_s, motor_io's limit):
//        psidot_max(v) = min((r w_max (1 - i_o) - v) / b,  (r w_max (1 - |i_i|) + v) / b),
//     and the straight-running top speed v_max = r w_max (1 - i_0), 2 F(i_0) = R.
//     The turn radius the tracks can give at v is R_min(v) = v / psidot_max(v).
//  3. What the guidance asks at interior way point i (tangent law, los.hpp): the path tangent
//     turns by the corner angle dchi_i linearly over 2 h_i, h_i = min(blend/2, d_{i-1}/2, d_i/2)
//     (guidance.tangent_blend_m), so the turn it asks has radius R_blend = 2 h_i / |dchi_i| and
//     yaw rate v_i |dchi_i| / (2 h_i); with guidance.corner_model "fillet" it is the fillet arc's
//     radius R_blend = h_i / tan(|dchi_i| / 2) (Path::project_filleted), a little smaller, unless
//     that is below guidance.min_fillet_radius_m (a hairpin), where guidance keeps the blend. The
//     vehicle flies R_turn = max(R_blend, R_min(v_i)), starting the turn h_i before the way point
//     but late by its heading lag v_i tau (tau = heading_lag_s, the heading loop's time constant,
//     control_presets.hpp: ~0.56 s for the default preset, 1.1 s for trackpilot_start). An arc
//     of radius R_turn started a = h_i - v_i tau before the corner ends, after turning dchi, at
//     this signed distance outside the outgoing segment (the overshoot):
//        e_i = R_turn (1 - cos dchi) - a sin |dchi|                 (plane geometry)
//     e_i > warn_overshoot_m is a warning, e_i > max_overshoot_m an error. A finely sampled arc
//     (R_blend = its radius) gives e_i of a few mm. With the default preset (tau 0.6 s), predicted
//     against simulated (tp-sil, seed 7): 90 deg at 0.1 m/s 0.06 / 0.054 m, 60 deg at 0.2 m/s
//     0.10 / 0.068 m; 170 deg hairpins are under-predicted at 0.1 m/s (0.19 / 0.27 m: the heading
//     loop saturates) and over-predicted at 0.3 m/s (1.14 / 0.62 m, an error either way).
//  4. Settling: linearised LOS on a straight segment, de/ds = -e / Delta (Delta = K L, Eq. 11's
//     look-ahead; tangent law: e' = -v sin(atan(e/Delta))), so the transient of a corner decays
//     over a distance Delta. A segment shorter than Delta between two corners of at least
//     settle_min_turn_deg each leaves more than exp(-1) = 37 % of the first transient when the
//     next corner starts: warning, on the way point where that next corner is. (Consecutive small
//     turns — a sampled curve — are judged by 3, not here.)
//  5. Eq. 11 as published (law paper_los) aims from the vehicle at the path point Delta ahead,
//     so on a curve of local radius R_i = (d_{i-1} + d_i) / (2 |dchi_i|) it settles on a circle
//     about R cos(Delta / R) (DESIGN.md): cut e_i = R (1 - cos(min(Delta/R, pi/2))), warned as
//     above (never an error: the operator chose the law).
//  6. Switching: the executor moves to the next segment when Eq. 7's u reaches 1, there is no
//     switching circle; the only radius is accept_radius_m on the last segment, and one at least
//     as long as the last segment ends the mission as soon as the vehicle reaches it (warning).
//
// Checked against tp-sil (plant + the real controller, default parameters), one corner between
// two 2 m legs, predicted overshoot vs simulated max cross-track: 90 deg at 0.1 m/s 0.15 / 0.14 m;
// 60 deg at 0.2 m/s 0.20 / 0.14 m; 90 deg at 0.3 m/s 0.75 / 0.42 m (error); but 170 deg at
// 0.1 m/s 0.19 / 0.55 m and at 0.05 m/s 0.18 / 0.30 m: for hairpins the heading loop saturates
// (large heading error, F_delta at its limit) and the one-time-constant lag under-predicts, so
// such turns are only warned; keep hairpins slow or round them with more way points.
//
// Limits of the model (why it is a screen, not a proof): the riser/hose force and the soil's
// variation are not included, the lateral resistance is taken at its full (Coulomb) value, and
// the heading lag is one time constant. All inputs are parameters, so a different vehicle or
// soil (deploy/config/vehicle.yaml) changes the answer.
#pragma once

#include <string>
#include <vector>

#include "guidance/mission.hpp"
#include "params/params.hpp"
#include "vehicle/traction.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::guidance {

struct FeasibilityParams {
  tp::vehicle::VehicleParams vehicle;  ///< declared by the caller (usually "vehicle.")
  tp::vehicle::SoilParams soil;        ///< declared by the caller (usually "soil.")
  double gravity_m_s2 = 9.81;          ///< g, for the vehicle's weight (in air, as the test bed)
  double max_sprocket_rad_s = 10.0;    ///< w_max [rad/s]: control.max_sprocket_rad_s / motor_io
  double max_slip = 0.9;               ///< highest slip the controller asks [-] (control.max_slip)
  /// What may be flown (way-point cap, region, speed cap, K*L, link loss); declared by the caller
  /// (MissionLimits::declare). Its max_speed_m_s is the operator's cap; the tracks' own top speed
  /// applies as well (effective_limits).
  MissionLimits limits;
  double min_speed_m_s = 0.02;   ///< guidance.min_speed_m_s [m/s]
  double tangent_blend_m = 0.3;  ///< guidance.tangent_blend_m [m]
  std::string corner_model = "fillet";
  double min_fillet_radius_m =
      0.1;  ///< guidance.min_fillet_radius_m [m]  ///< guidance.corner_model: "fillet" or "blend"
  double heading_lag_s = 0.6;         ///< tau: time constant of the heading loop [s]
  double min_yaw_rate_rad_s = 0.05;   ///< below this steering authority at v: warning [rad/s]
  double warn_overshoot_m = 0.1;      ///< predicted overshoot / cut above this: warning [m]
  double max_overshoot_m = 0.3;       ///< predicted overshoot above this: error [m]
  double min_segment_m = 0.01;        ///< shorter segments: warning [m]
  double settle_min_turn_deg = 20.0;  ///< corners at least this sharp need to settle [deg]

  /// Declares the scalar parameters above (not vehicle/soil/limits) under `prefix`.
  void declare(tp::params::Registry& r, const std::string& prefix = "feasibility.");
  /// Throws tp::params::ParamError on a contradiction (also validates vehicle, soil, limits).
  void validate() const;
};

enum class Severity { Warning, Error };

struct Finding {
  int waypoint = -1;  ///< way point index, -1 for the whole mission
  Severity severity = Severity::Error;
  std::string check;   ///< short name: geometry, speed, bed, turn, settle, traction, law, ...
  std::string reason;  ///< for the operator, with the numbers
};

/// "error waypoint 3 [turn]: ..." / "warning mission [law]: ...".
std::string to_string(const Finding& f);

struct FeasibilityReport {
  std::vector<Finding> findings;  ///< in way-point order, mission-level ones first
  std::size_t errors() const;
  std::size_t warnings() const;
  bool feasible() const { return errors() == 0; }
  /// Findings at way point i (-1: mission-level).
  std::vector<Finding> at(int waypoint) const;
};

/// The steady-turn capability of the tracks on the soil (steps 1-2 of the header).
struct TurnCapability {
  double turning_moment_n_m = 0;   ///< M_r
  double outer_force_n = 0;        ///< F_o needed in a steady turn
  double track_force_limit_n = 0;  ///< F_max g(max_slip) of one track
  double outer_slip = 0;           ///< i_o [-]
  double straight_slip = 0;        ///< i_0 [-]
  double max_speed_m_s = 0;        ///< v_max straight, sprocket-limited (0 if !can_move)
  bool can_move = false;           ///< R/2 within the track force limit (straight running)
  bool can_turn = false;           ///< F_o within the track force limit
  bool can_pivot = false;          ///< the inner track can also push backwards (|F_i| in limit)
};

/// Steps 1-2 of the header for the parameters' vehicle and soil.
TurnCapability turn_capability(const FeasibilityParams& p);

/// psidot_max(v) [rad/s] of step 2 (<= 0 when v leaves no sprocket headroom); 0 if !can_turn.
double max_yaw_rate_rad_s(double speed_m_s, const FeasibilityParams& p);

/// p.limits with max_speed_m_s lowered to the tracks' straight-running top speed
/// r w_max (1 - i_0) (when they can move at all): what the station validates a mission with.
MissionLimits effective_limits(const FeasibilityParams& p);

/// Runs every check; never throws on a bad mission (that is what the findings are for), throws
/// tp::params::ParamError on bad parameters.
FeasibilityReport check_feasibility(const Mission& m, const FeasibilityParams& p);

}  // namespace tp::guidance
