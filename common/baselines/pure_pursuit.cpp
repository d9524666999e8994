#include "baselines/pure_pursuit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tp::baselines {

using tp::params::require;

void RppParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "use_velocity_scaled_lookahead", &use_velocity_scaled_lookahead,
        "look-ahead = clamp(|v| lookahead_time, min, max); else lookahead_m")
      .add(p + "lookahead_m", &lookahead_m, "m", 1e-3, 100.0,
           "fixed look-ahead distance when not speed scaled")
      .add(p + "lookahead_time_s", &lookahead_time_s, "s", 0.0, 1000.0,
           "look-ahead time t_L of the speed-scaled look-ahead")
      .add(p + "min_lookahead_m", &min_lookahead_m, "m", 1e-3, 100.0,
           "lower clamp of the speed-scaled look-ahead")
      .add(p + "max_lookahead_m", &max_lookahead_m, "m", 1e-3, 100.0,
           "upper clamp of the speed-scaled look-ahead")
      .add(p + "use_regulated_speed", &use_regulated_speed,
           "slow down below regulated_min_radius_m (curvature heuristic)")
      .add(p + "regulated_min_radius_m", &regulated_min_radius_m, "m", 1e-3, 1000.0,
           "turn radius below which the speed is scaled down")
      .add(p + "regulated_min_speed_m_s", &regulated_min_speed_m_s, "m/s", 0.0, 10.0,
           "floor of the regulated speed (never above the desired speed)")
      .add(p + "max_yaw_rate_rad_s", &max_yaw_rate_rad_s, "rad/s", 1e-3, 100.0,
           "limit of the commanded yaw rate")
      .add(p + "max_sprocket_rad_s", &max_sprocket_rad_s, "rad/s", 0.01, 1000.0,
           "limit of either sprocket speed (both scaled together)");
}

void RppParams::validate() const {
  const double v[] = {lookahead_m,        lookahead_time_s,       min_lookahead_m,
                      max_lookahead_m,    regulated_min_radius_m, regulated_min_speed_m_s,
                      max_yaw_rate_rad_s, max_sprocket_rad_s};
  for (double x : v) require(std::isfinite(x), "rpp: every parameter must be finite");
  require(lookahead_m > 0, "rpp.lookahead_m must be > 0");
  require(lookahead_time_s >= 0, "rpp.lookahead_time_s must be >= 0");
  require(min_lookahead_m > 0, "rpp.min_lookahead_m must be > 0");
  require(max_lookahead_m >= min_lookahead_m,
          "rpp.max_lookahead_m must be >= rpp.min_lookahead_m (the clamp would be empty)");
  require(regulated_min_radius_m > 0, "rpp.regulated_min_radius_m must be > 0");
  require(regulated_min_speed_m_s >= 0, "rpp.regulated_min_speed_m_s must be >= 0");
  require(max_yaw_rate_rad_s > 0, "rpp.max_yaw_rate_rad_s must be > 0");
  require(max_sprocket_rad_s > 0, "rpp.max_sprocket_rad_s must be > 0");
}

double first_point_beyond(const tp::guidance::Path& path, double s_from_m, double x_m, double y_m,
                          double radius_m) {
  const double s0 = std::clamp(s_from_m, 0.0, path.length_m());
  const auto at0 = path.point_at(s0);
  if (std::hypot(at0.x_m - x_m, at0.y_m - y_m) >= radius_m) return s0;
  // Inside the circle at s0, so the path leaves it at the larger root of
  // |A + tau u - X|^2 = R^2 on the first segment where that root lies inside the segment.
  const std::size_t last = path.segment_count() - 1;
  for (std::size_t n = path.segment_at(s0); n <= last; ++n) {
    const auto& a = path.waypoint(n);
    const auto& b = path.waypoint(n + 1);
    const double len = path.segment_length_m(n);
    const double ux = (b.x_m - a.x_m) / len, uy = (b.y_m - a.y_m) / len;
    const double ax = a.x_m - x_m, ay = a.y_m - y_m;
    const double half_b = ax * ux + ay * uy;
    const double c = ax * ax + ay * ay - radius_m * radius_m;
    const double disc = half_b * half_b - c;
    const double s_n = path.cumulative_length_m(n);
    const double tau_hi = n == last ? std::numeric_limits<double>::infinity() : len;
    if (disc >= 0) {
      const double tau = -half_b + std::sqrt(disc);
      if (tau >= std::max(s0 - s_n, 0.0) && tau <= tau_hi) return s_n + tau;
    }
  }
  // Unreachable: the extended last segment always leaves a circle its start lies inside.
  return path.length_m() + radius_m;
}

RegulatedPurePursuit::RegulatedPurePursuit(const RppParams& params,
                                           const tp::vehicle::VehicleParams& vehicle,
                                           tp::guidance::Path path)
    : params_(params),
      half_gauge_m_(vehicle.half_gauge_m),
      sprocket_radius_m_(vehicle.sprocket_radius_m),
      path_(std::move(path)) {
  params_.validate();
  check_vehicle(vehicle, "rpp");
}

RppLookahead RegulatedPurePursuit::lookahead(const PathTrackingInputs& in) const {
  const auto& p = params_;
  RppLookahead out;
  out.lookahead_m = p.use_velocity_scaled_lookahead
                        ? std::clamp(std::abs(in.v_m_s) * p.lookahead_time_s, p.min_lookahead_m,
                                     p.max_lookahead_m)
                        : p.lookahead_m;
  out.carrot_s_m = first_point_beyond(path_, in.along_track_m, in.x_m, in.y_m, out.lookahead_m);
  out.carrot = path_.point_at(out.carrot_s_m);
  const double dx = out.carrot.x_m - in.x_m, dy = out.carrot.y_m - in.y_m;
  const double c = std::cos(in.psi_rad), s = std::sin(in.psi_rad);
  out.carrot_x_body_m = c * dx + s * dy;
  out.carrot_y_body_m = -s * dx + c * dy;
  // The chord is at least the look-ahead (> 0) by construction of the carrot.
  const double chord2 = dx * dx + dy * dy;
  out.curvature_1_m = 2.0 * out.carrot_y_body_m / chord2;

  out.speed_m_s = in.v_d_m_s;
  if (p.use_regulated_speed && std::abs(out.curvature_1_m) > 1.0 / p.regulated_min_radius_m) {
    const double radius_m = 1.0 / std::abs(out.curvature_1_m);
    out.speed_m_s = std::min(in.v_d_m_s, std::max(in.v_d_m_s * radius_m / p.regulated_min_radius_m,
                                                  p.regulated_min_speed_m_s));
  }
  return out;
}

TrackCommand RegulatedPurePursuit::update(const PathTrackingInputs& in, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0)) return rejected("rpp: dt_s must be finite and > 0");
  if (auto why = check_inputs(in, "rpp"); !why.empty()) return rejected(why);
  const RppLookahead la = lookahead(in);
  const double rate = la.speed_m_s * la.curvature_1_m;
  const double limited = std::clamp(rate, -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  TrackCommand c = kinematic_track_command(la.speed_m_s, limited, half_gauge_m_, sprocket_radius_m_,
                                           params_.max_sprocket_rad_s);
  c.yaw_rate_cmd_rad_s = rate;
  c.curvature_1_m = la.curvature_1_m;
  c.rate_limited = limited != rate;
  return c;
}

}  // namespace tp::baselines
