// tp::baselines — Regulated Pure Pursuit in the style of Nav2, for a skid-steered tracked vehicle.
//
// Coulter, "Implementation of the Pure Pursuit Path Tracking Algorithm", CMU-RI-TR-92-01 (1992):
// steer along the arc through the vehicle and a "carrot" point on the path a look-ahead distance
// away; with the carrot at (x_c, y_c) in the body frame,
//   kappa = 2 y_c / (x_c^2 + y_c^2),   r_yaw = v kappa.
// Macenski, Singh, Martin, Gines, "Regulated Pure Pursuit for Robot Path Tracking", Autonomous
// Robots 47 (2023) (the Nav2 nav2_regulated_pure_pursuit_controller) adds:
//   - a look-ahead scaled by speed:  L = clamp(|v| t_L, L_min, L_max)       (Sec. 3.2)
//   - the carrot where the circle of radius L about the vehicle leaves the path, interpolated
//     between path points (Nav2's use_interpolation)                          (Sec. 3.1)
//   - the curvature heuristic: below a turning radius R_min the linear speed is scaled by
//     (1/|kappa|) / R_min, but not below a floor                              (Sec. 3.3)
// Parameter defaults are Nav2's where they carry over to a 0.9 m vehicle (the speed floor is
// Nav2's half-of-cruise ratio at this vehicle's 0.1 m/s). Not implemented, because the paper's
// manoeuvres do not need them: collision/cost regulation (no costmap), approach-speed scaling
// (the mission executor ends the run within its accept radius) and rotate-to-heading (every
// mission starts on its path, heading along it).
// Then the kinematic mapping of track_command.hpp (no slip model). The carrot is searched from
// the guidance's along-track position forward, never back, so a closed path is followed once.
#pragma once

#include <string>

#include "baselines/track_command.hpp"
#include "guidance/path.hpp"
#include "params/params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::baselines {

struct RppParams {
  bool use_velocity_scaled_lookahead = true;  ///< L = clamp(|v| t_L, L_min, L_max), else L
  double lookahead_m = 0.6;                   ///< fixed L when not speed scaled [m] (Nav2)
  double lookahead_time_s = 1.5;              ///< t_L [s] (Nav2)
  double min_lookahead_m = 0.3;               ///< L_min [m] (Nav2)
  double max_lookahead_m = 0.9;               ///< L_max [m] (Nav2)
  bool use_regulated_speed = true;            ///< the curvature heuristic (Nav2)
  double regulated_min_radius_m = 0.9;        ///< R_min [m] (Nav2)
  double regulated_min_speed_m_s = 0.05;      ///< speed floor of the heuristic [m/s]
  double max_yaw_rate_rad_s = 1.0;            ///< |r_yaw| limit [rad/s]
  double max_sprocket_rad_s = 10.0;           ///< |omega| limit of either sprocket [rad/s]

  void declare(tp::params::Registry& r, const std::string& prefix = "rpp.");
  /// Throws tp::params::ParamError naming the contradiction.
  void validate() const;
};

/// One look-ahead evaluation: where the carrot is and what the law makes of it.
struct RppLookahead {
  double lookahead_m = 0.0;  ///< L used [m]
  tp::guidance::Point2 carrot;
  double carrot_s_m = 0.0;       ///< along-track distance of the carrot [m]
  double carrot_x_body_m = 0.0;  ///< carrot in the body frame (x forward) [m]
  double carrot_y_body_m = 0.0;  ///< carrot in the body frame (y left) [m]
  double curvature_1_m = 0.0;    ///< kappa [1/m], left turn positive
  double speed_m_s = 0.0;        ///< regulated linear speed [m/s]
};

class RegulatedPurePursuit {
 public:
  /// Validates the parameters and the vehicle (throws tp::params::ParamError).
  RegulatedPurePursuit(const RppParams& params, const tp::vehicle::VehicleParams& vehicle,
                       tp::guidance::Path path);

  /// One step: sprocket speeds for `in`. dt_s [s] must be finite and > 0. Never NaN: bad input
  /// gives a zero command with valid = false and the reason.
  TrackCommand update(const PathTrackingInputs& in, double dt_s);

  /// The look-ahead part of update() for a finite `in` (no checks, no state).
  RppLookahead lookahead(const PathTrackingInputs& in) const;

  /// Stateless; kept so every baseline has the same interface.
  void reset() {}

  const RppParams& params() const { return params_; }
  const tp::guidance::Path& path() const { return path_; }

 private:
  RppParams params_;
  double half_gauge_m_;
  double sprocket_radius_m_;
  tp::guidance::Path path_;
};

/// The first path point at or past along-track s_from_m [m] whose distance from (x_m, y_m) is
/// at least radius_m [m] (> 0), interpolated on its segment; the last segment is extended, so it
/// always exists. If the point at s_from_m is already that far away, it is that point. Returns
/// the along-track distance of the point [m].
double first_point_beyond(const tp::guidance::Path& path, double s_from_m, double x_m, double y_m,
                          double radius_m);

}  // namespace tp::baselines
