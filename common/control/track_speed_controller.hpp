// tp::control — track-speed controller of Hong et al., "A path tracking control algorithm for
// underwater mining vehicles", Eq. 12-25.
//
//   e_v = v_d - v                                                   (12)
//   e_psi = wrap(psi_d - psi)                                       (13)
//   F_sigma = F_L + F_R = M (k_vP e_v + k_vI int e_v dt)            (18)
//   F_delta = F_L - F_R = -(I/b) (k_psiD edot_psi + k_psiP e_psi)   (19)
//   F_L = (F_sigma + F_delta)/2,  F_R = (F_sigma - F_delta)/2       (20-21)
//   i_{L,R} from the net-force/slip curve (Fig. 11, SlipCurve)
//   w_L = (v_d - b psidot_d)/(r (1 - i_L)) - k_psi e_psi            (24)
//   w_R = (v_d + b psidot_d)/(r (1 - i_R)) + k_psi e_psi            (25)
//
// Sign of Eq. 19, checked against Eq. 16 (I psi_ddot = (F_R - F_L) b): Eq. 15 with psi_d constant
// asks psi_ddot = k_psiD edot + k_psiP e, so F_L - F_R = -(I/b)(...). A positive heading error
// (target to the left, counter-clockwise) makes F_delta negative, F_R > F_L, and the right track
// faster — the same direction as the +k_psi e_psi of Eq. 25. The printed signs are consistent.
//
// What the paper leaves open, and how it is closed here:
//  - edot_psi = psidot_d - yaw_rate, with the MEASURED yaw rate (gyro), not a differentiated
//    heading; psidot_d comes from guidance (the paper: differentiated, low-pass filtered psi_d).
//  - Each track's desired slip is curve.slip_for_total_force(2 * F_track): the curve is the total
//    of both tracks in straight runs (see deploy/config/slip_curve_paper.yaml).
//  - A track whose reference ground speed (v_d -/+ b psidot_d) is negative runs backwards; a
//    positive slip then pushes it backwards (Eq. 4-5 keep their form for negative speeds), so its
//    lookup is done with the force sign flipped. This covers reverse driving and pivot turns.
//  - Force limits: each track's net force is kept inside [min_force_n, max_force_n]/2 of the curve.
//    Heading comes first: F_delta is limited to what the tracks can give, then F_sigma is limited
//    to what is left. Path tracking depends on heading; a speed error only delays the vehicle.
//  - Anti-windup by conditional integration: int e_v is not advanced while F_sigma (or a sprocket)
//    is in a limit that e_v would push further into; the integral can overrun by one step at most.
//    The integral's force M k_vI int e_v is also clamped to +-integral_force_limit_n.
//  - Desired slips are clamped to <= max_slip (< 1) so 1/(1 - i) stays finite.
//  - Sprocket saturation scales BOTH speeds by the same factor, which keeps their ratio and so the
//    commanded turn radius.
//  - Any non-finite input, an absurd one (|speed| > 100 m/s, |rate| > 100 rad/s, |angle| > 1e6
//    rad) or a bad dt gives a zero command with valid = false and the reason; the integral is
//    left untouched.
#pragma once

#include <string>

#include "control/slip_curve.hpp"
#include "params/params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::control {

/// The five gains of Eq. 18, 19, 24-25 (Table 3 names in brackets). Defaults: preset "trackpilot".
struct ControlGains {
  double k_v_p = 4.2;      ///< k_vP [1/s] (k_sigma1), Eq. 14/18
  double k_v_i = 3.26;     ///< k_vI [1/s^2] (k_sigma2), Eq. 14/18
  double k_psi_d = 22.5;   ///< k_psiD [1/s] (k_delta1), Eq. 15/19
  double k_psi_p = 31.25;  ///< k_psiP [1/s^2] (k_delta2), Eq. 15/19
  double k_psi = 10.7;     ///< k_psi [(rad/s)/rad] direct heading term, Eq. 24-25 (Table 2's "k_v")
};

/// Parameters of the controller. The vehicle geometry (b, r) used in Eq. 19 and 22-25 comes from
/// tp::vehicle::VehicleParams; the mass and inertia here are the controller's MODEL values in
/// Eq. 18-19, kept separate from the plant's because the paper's gains were tuned with its Table 1
/// inertia (5988 kg m^2), not a physical one (see control/control_presets.hpp).
struct ControllerParams {
  ControlGains gains;
  double model_mass_kg = 167.0;           ///< M in Eq. 18 [kg]
  double model_inertia_kg_m2 = 19.1;      ///< I in Eq. 19 [kg m^2]
  double max_sprocket_rad_s = 10.0;       ///< |w| limit of either sprocket [rad/s]
  double max_slip = 0.9;                  ///< upper clamp of the desired slips [-], < 1
  double integral_force_limit_n = 300.0;  ///< |M k_vI int e_v| limit [N]

  void declare(tp::params::Registry& r, const std::string& prefix = "control.");
  /// Throws tp::params::ParamError naming the bad value or contradiction.
  void validate() const;
};

/// Controller inputs: references from guidance and the measured/estimated state.
struct ControlInputs {
  double v_d_m_s = 0.0;           ///< desired forward speed [m/s] (Eq. 10)
  double psi_d_rad = 0.0;         ///< desired heading, world frame, CCW from +x [rad] (Eq. 11)
  double psi_rate_d_rad_s = 0.0;  ///< desired yaw rate [rad/s] (CCW positive)
  double v_m_s = 0.0;             ///< forward speed of the mass centre, body x [m/s]
  double psi_rad = 0.0;           ///< heading, world frame [rad]
  double yaw_rate_rad_s = 0.0;    ///< measured yaw rate (gyro) [rad/s]
};

struct ControlOutput {
  double left_rad_s = 0.0;     ///< left sprocket speed command [rad/s], forward positive
  double right_rad_s = 0.0;    ///< right sprocket speed command [rad/s]
  double slip_left_d = 0.0;    ///< desired slip of the left track [-]
  double slip_right_d = 0.0;   ///< desired slip of the right track [-]
  double f_sigma_n = 0.0;      ///< F_sigma after limits [N] (Eq. 18)
  double f_delta_n = 0.0;      ///< F_delta after limits [N] (Eq. 19)
  double f_left_n = 0.0;       ///< desired net force of the left track [N] (Eq. 20)
  double f_right_n = 0.0;      ///< desired net force of the right track [N] (Eq. 21)
  double e_v_m_s = 0.0;        ///< e_v [m/s] (Eq. 12)
  double e_psi_rad = 0.0;      ///< e_psi wrapped to (-pi, pi] [rad] (Eq. 13)
  bool force_limited = false;  ///< F_sigma or F_delta was cut to the curve's force range
  bool slip_clamped = false;   ///< a slip lookup fell off the curve or hit max_slip
  bool speed_limited = false;  ///< sprocket speeds were scaled down to max_sprocket_rad_s
  bool saturated = false;      ///< any of the three above
  bool valid = true;           ///< false: bad input, the command is zero
  std::string reason;          ///< why valid is false ("" when valid)
};

class TrackSpeedController {
 public:
  using Inputs = ControlInputs;
  using Output = ControlOutput;

  /// Validates all three; throws tp::params::ParamError on a bad combination (e.g. a curve that
  /// does not reach zero net force, whose zero-force slip is above max_slip).
  TrackSpeedController(const ControllerParams& params, const tp::vehicle::VehicleParams& vehicle,
                       SlipCurve curve);

  /// One control step. `dt_s` [s] > 0 is the time since the previous step (integrates e_v).
  /// Never returns NaN: bad input gives a zero command with valid = false.
  ControlOutput update(const ControlInputs& in, double dt_s);

  /// Clears the velocity integral (e.g. on a new mission or after a stop).
  void reset() { integral_m_ = 0.0; }

  /// int e_v dt [m], for logs and tests.
  double velocity_integral_m() const { return integral_m_; }

  const ControllerParams& params() const { return params_; }
  const SlipCurve& curve() const { return curve_; }

 private:
  ControlOutput compute(const ControlInputs& in, double e_v, double e_psi, double edot_psi,
                        double integral_m, int* sigma_limit_dir) const;
  double clamp_integral(double integral_m) const;

  ControllerParams params_;
  double half_gauge_m_;
  double sprocket_radius_m_;
  SlipCurve curve_;
  double integral_m_ = 0.0;
};

/// Angle wrapped to (-pi, pi] [rad]; the input must be finite.
double wrap_angle_rad(double angle_rad);

}  // namespace tp::control
