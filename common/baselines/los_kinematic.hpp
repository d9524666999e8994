// tp::baselines — LOS guidance with a plain kinematic track-speed law: what an engineer builds
// first, and what the paper's slip model (Hong et al., Eq. 16-25) is meant to improve on.
//
// The desired heading psi_d and its rate come from trackpilot's guidance (common/guidance/los.hpp:
// Fossen's tangent LOS, Handbook of Marine Craft Hydrodynamics and Motion Control, 2011, Sec.
// 10.3.2, or the paper's Eq. 11). The track-speed law has no slip model and no force model:
//   psidot_cmd = k (psi_d - psi) + psidot_d,
//   omega_L = (v_d - b psidot_cmd) / r,   omega_R = (v_d + b psidot_cmd) / r,
// i.e. Eq. 24-25 with i_L = i_R = 0 and a yaw-rate (not sprocket-speed) heading gain. A first-
// order heading loop: the error decays at k [1/s] if the tracks gave their kinematic yaw rate;
// on soft soil they give less (slip, lateral resistance), which is what the comparison shows.
#pragma once

#include <string>

#include "baselines/track_command.hpp"
#include "params/params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::baselines {

struct LosKinematicParams {
  double k_heading_1_s = 1.0;        ///< k [1/s]: yaw rate per radian of heading error
  bool use_rate_feedforward = true;  ///< add psidot_d from guidance
  double max_yaw_rate_rad_s = 1.0;   ///< |psidot_cmd| limit [rad/s]
  double max_sprocket_rad_s = 10.0;  ///< |omega| limit of either sprocket [rad/s]

  void declare(tp::params::Registry& r, const std::string& prefix = "los_kinematic.");
  /// Throws tp::params::ParamError naming the bad value.
  void validate() const;
};

class LosKinematic {
 public:
  /// Validates the parameters and the vehicle (throws tp::params::ParamError).
  LosKinematic(const LosKinematicParams& params, const tp::vehicle::VehicleParams& vehicle);

  /// One step: uses v_d, psi_d, psidot_d and psi of `in`. dt_s [s] must be finite and > 0.
  /// Never NaN: bad input gives a zero command with valid = false and the reason.
  TrackCommand update(const PathTrackingInputs& in, double dt_s);

  /// Stateless; kept so every baseline has the same interface.
  void reset() {}

  const LosKinematicParams& params() const { return params_; }

 private:
  LosKinematicParams params_;
  double half_gauge_m_;
  double sprocket_radius_m_;
};

}  // namespace tp::baselines
