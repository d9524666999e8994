#include "baselines/los_kinematic.hpp"

#include <algorithm>
#include <cmath>

namespace tp::baselines {

using tp::params::require;

void LosKinematicParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "k_heading_1_s", &k_heading_1_s, "1/s", 0.0, 1000.0,
        "k: commanded yaw rate per radian of heading error")
      .add(p + "use_rate_feedforward", &use_rate_feedforward,
           "add the desired heading rate from guidance")
      .add(p + "max_yaw_rate_rad_s", &max_yaw_rate_rad_s, "rad/s", 1e-3, 100.0,
           "limit of the commanded yaw rate")
      .add(p + "max_sprocket_rad_s", &max_sprocket_rad_s, "rad/s", 0.01, 1000.0,
           "limit of either sprocket speed (both scaled together)");
}

void LosKinematicParams::validate() const {
  require(std::isfinite(k_heading_1_s) && k_heading_1_s >= 0,
          "los_kinematic.k_heading_1_s must be finite and >= 0");
  require(std::isfinite(max_yaw_rate_rad_s) && max_yaw_rate_rad_s > 0,
          "los_kinematic.max_yaw_rate_rad_s must be finite and > 0");
  require(std::isfinite(max_sprocket_rad_s) && max_sprocket_rad_s > 0,
          "los_kinematic.max_sprocket_rad_s must be finite and > 0");
  require(k_heading_1_s > 0 || use_rate_feedforward,
          "los_kinematic: k_heading_1_s = 0 without the rate feed-forward never turns");
}

LosKinematic::LosKinematic(const LosKinematicParams& params,
                           const tp::vehicle::VehicleParams& vehicle)
    : params_(params),
      half_gauge_m_(vehicle.half_gauge_m),
      sprocket_radius_m_(vehicle.sprocket_radius_m) {
  params_.validate();
  check_vehicle(vehicle, "los_kinematic");
}

TrackCommand LosKinematic::update(const PathTrackingInputs& in, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0)) {
    return rejected("los_kinematic: dt_s must be finite and > 0");
  }
  if (auto why = check_inputs(in, "los_kinematic"); !why.empty()) return rejected(why);
  double rate = params_.k_heading_1_s * wrap_rad(in.psi_d_rad - in.psi_rad);
  if (params_.use_rate_feedforward) rate += in.psi_rate_d_rad_s;
  const double limited = std::clamp(rate, -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  TrackCommand c = kinematic_track_command(in.v_d_m_s, limited, half_gauge_m_, sprocket_radius_m_,
                                           params_.max_sprocket_rad_s);
  c.yaw_rate_cmd_rad_s = rate;
  c.rate_limited = limited != rate;
  return c;
}

}  // namespace tp::baselines
