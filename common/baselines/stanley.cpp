#include "baselines/stanley.hpp"

#include <algorithm>
#include <cmath>

namespace {
constexpr double kHalfPi = 1.57079632679489661923;
}

namespace tp::baselines {

using tp::params::require;

void StanleyParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "k_cross_track_1_s", &k_cross_track_1_s, "1/s", 0.0, 1000.0,
        "k: cross-track gain of atan(k e / (k_soft + |v|))")
      .add(p + "k_soft_m_s", &k_soft_m_s, "m/s", 0.0, 100.0,
           "k_soft: softening speed, keeps the gain finite at rest")
      .add(p + "k_delta_1_s", &k_delta_1_s, "1/s", 1e-3, 1000.0,
           "k_delta: yaw rate per radian of heading correction")
      .add(p + "use_curvature_feedforward", &use_curvature_feedforward,
           "add v_d times the path curvature to the yaw rate")
      .add(p + "tangent_blend_m", &tangent_blend_m, "m", 0.0, 10.0,
           "length over which the path tangent turns across a way point")
      .add(p + "curvature_step_m", &curvature_step_m, "m", 1e-3, 10.0,
           "half-width of the difference quotient of the path curvature")
      .add(p + "max_yaw_rate_rad_s", &max_yaw_rate_rad_s, "rad/s", 1e-3, 100.0,
           "limit of the commanded yaw rate")
      .add(p + "max_sprocket_rad_s", &max_sprocket_rad_s, "rad/s", 0.01, 1000.0,
           "limit of either sprocket speed (both scaled together)");
}

void StanleyParams::validate() const {
  const double v[] = {k_cross_track_1_s, k_soft_m_s,         k_delta_1_s,       tangent_blend_m,
                      curvature_step_m,  max_yaw_rate_rad_s, max_sprocket_rad_s};
  for (double x : v) require(std::isfinite(x), "stanley: every parameter must be finite");
  require(k_cross_track_1_s >= 0, "stanley.k_cross_track_1_s must be >= 0");
  require(k_soft_m_s >= 0, "stanley.k_soft_m_s must be >= 0");
  require(k_delta_1_s > 0, "stanley.k_delta_1_s must be > 0");
  require(tangent_blend_m >= 0, "stanley.tangent_blend_m must be >= 0");
  require(curvature_step_m > 0, "stanley.curvature_step_m must be > 0");
  require(max_yaw_rate_rad_s > 0, "stanley.max_yaw_rate_rad_s must be > 0");
  require(max_sprocket_rad_s > 0, "stanley.max_sprocket_rad_s must be > 0");
}

Stanley::Stanley(const StanleyParams& params, const tp::vehicle::VehicleParams& vehicle,
                 tp::guidance::Path path)
    : params_(params),
      half_gauge_m_(vehicle.half_gauge_m),
      sprocket_radius_m_(vehicle.sprocket_radius_m),
      path_(std::move(path)) {
  params_.validate();
  check_vehicle(vehicle, "stanley");
}

StanleyTerms Stanley::terms(const PathTrackingInputs& in) const {
  const auto& p = params_;
  StanleyTerms t;
  const double s = in.along_track_m;
  t.nearest = path_.point_at(s);
  t.tangent_rad = path_.tangent_heading_rad(s, p.tangent_blend_m);
  const double dx = in.x_m - t.nearest.x_m, dy = in.y_m - t.nearest.y_m;
  t.cross_track_m = -std::sin(t.tangent_rad) * dx + std::cos(t.tangent_rad) * dy;
  t.heading_error_rad = wrap_rad(t.tangent_rad - in.psi_rad);
  const double speed = std::abs(in.v_m_s);
  // k_soft = 0 and v = 0 leave atan(+-inf) = +-pi/2 (or atan(0/0) at e = 0): take the limit.
  const double num = p.k_cross_track_1_s * t.cross_track_m;
  const double den = p.k_soft_m_s + speed;
  const double correction =
      den > 0 ? std::atan(num / den) : (num > 0 ? kHalfPi : (num < 0 ? -kHalfPi : 0.0));
  t.delta_rad = t.heading_error_rad - correction;
  const double h = p.curvature_step_m;
  t.curvature_1_m = wrap_rad(path_.tangent_heading_rad(s + h, p.tangent_blend_m) -
                             path_.tangent_heading_rad(s - h, p.tangent_blend_m)) /
                    (2.0 * h);
  return t;
}

TrackCommand Stanley::update(const PathTrackingInputs& in, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0)) return rejected("stanley: dt_s must be finite and > 0");
  if (auto why = check_inputs(in, "stanley"); !why.empty()) return rejected(why);
  const StanleyTerms t = terms(in);
  double rate = params_.k_delta_1_s * t.delta_rad;
  if (params_.use_curvature_feedforward) rate += in.v_d_m_s * t.curvature_1_m;
  const double limited = std::clamp(rate, -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  TrackCommand c = kinematic_track_command(in.v_d_m_s, limited, half_gauge_m_, sprocket_radius_m_,
                                           params_.max_sprocket_rad_s);
  c.yaw_rate_cmd_rad_s = rate;
  c.rate_limited = limited != rate;
  return c;
}

}  // namespace tp::baselines
