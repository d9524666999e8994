#include "guidance/los.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace tp::guidance {
namespace {

// Below this the vehicle stands on its LOS point and Eq. 11's atan2(0, 0) has no direction.
constexpr double kMinLosDistance_m = 1e-9;

Law resolve_law(const std::string& override_law, Law mission_law) {
  if (override_law == "mission") {
    return mission_law;
  }
  return parse_law(override_law);
}

// Checked before the Path is built so the reasons come from the mission and parameter checks.
std::vector<Waypoint> checked_waypoints(const Mission& mission, const GuidanceParams& params) {
  validate_mission(mission);
  params.validate();
  return mission.waypoints;
}

}  // namespace

void GuidanceParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "law", &law, "desired-heading law: the mission's own, or an override",
        {"mission", "paper_los", "tangent_los"})
      .add(p + "min_speed_m_s", &min_speed_m_s, "m/s", 0.0, 1.0,
           "speed floor while running, so a path ending at speed 0 is finished")
      .add(p + "heading_rate_filter_tau_s", &heading_rate_filter_tau_s, "s", 0.0, 60.0,
           "low-pass time constant on d(psi_d)/dt; 0 = unfiltered")
      .add(p + "max_heading_rate_rad_s", &max_heading_rate_rad_s, "rad/s", 1e-3, 10.0,
           "bound on the differentiated psi_d before the low-pass")
      .add(p + "ilos_gain", &ilos_gain, "-", 0.0, 10.0,
           "ILOS integral gain sigma (tangent_los only: Eq. 11 has no integral and ignores it); "
           "0 = plain LOS")
      .add(p + "ilos_max_offset_m", &ilos_max_offset_m, "m", 1e-3, 10.0,
           "anti-windup bound on the ILOS offset sigma*y_int")
      .add(p + "tangent_blend_m", &tangent_blend_m, "m", 0.0, 10.0,
           "length over which the path tangent turns across a way point (tangent_los)")
      .add(p + "corner_model", &corner_model,
           "tangent_los corners: blend the tangent, or follow a fillet arc with curvature "
           "feed-forward",
           {"blend", "fillet"})
      .add(p + "curvature_preview_s", &curvature_preview_s, "s", 0.0, 10.0,
           "lead of the curvature feed-forward over the path (corner_model fillet)")
      .add(p + "min_fillet_radius_m", &min_fillet_radius_m, "m", 0.0, 100.0,
           "corners needing a tighter fillet keep the linear blend (corner_model fillet)");
}

void GuidanceParams::validate() const {
  using tp::params::require;
  require(law == "mission" || law == "paper_los" || law == "tangent_los",
          "guidance.law: '" + law + "' is not mission, paper_los or tangent_los");
  require(std::isfinite(min_speed_m_s) && min_speed_m_s >= 0,
          "guidance.min_speed_m_s must be finite and >= 0");
  require(std::isfinite(heading_rate_filter_tau_s) && heading_rate_filter_tau_s >= 0,
          "guidance.heading_rate_filter_tau_s must be finite and >= 0");
  require(std::isfinite(max_heading_rate_rad_s) && max_heading_rate_rad_s > 0,
          "guidance.max_heading_rate_rad_s must be finite and > 0");
  require(std::isfinite(ilos_gain) && ilos_gain >= 0, "guidance.ilos_gain must be >= 0");
  require(std::isfinite(ilos_max_offset_m) && ilos_max_offset_m > 0,
          "guidance.ilos_max_offset_m must be > 0");
  require(std::isfinite(tangent_blend_m) && tangent_blend_m >= 0,
          "guidance.tangent_blend_m must be >= 0");
  require(corner_model == "blend" || corner_model == "fillet",
          "guidance.corner_model: '" + corner_model + "' is not blend or fillet");
  require(std::isfinite(curvature_preview_s) && curvature_preview_s >= 0,
          "guidance.curvature_preview_s must be finite and >= 0");
  require(std::isfinite(min_fillet_radius_m) && min_fillet_radius_m >= 0,
          "guidance.min_fillet_radius_m must be finite and >= 0");
}

LosGuidance::LosGuidance(const Mission& mission, const GuidanceParams& params)
    : mission_(mission),
      params_(params),
      path_(checked_waypoints(mission, params)),
      law_(resolve_law(params.law, mission.law)),
      fillet_(law_ == Law::TangentLos && params.corner_model == "fillet") {}

void LosGuidance::reset_rate_filter() {
  state_.have_prev = false;
  state_.rate_rad_s = 0;
}

GuidanceOutput LosGuidance::update(double x_m, double y_m, double yaw_rad, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0)) {
    throw std::invalid_argument("guidance: dt_s must be finite and > 0");
  }
  return compute(x_m, y_m, yaw_rad, dt_s, state_);
}

GuidanceOutput LosGuidance::peek(double x_m, double y_m, double yaw_rad) const {
  State scratch = state_;
  GuidanceOutput out = compute(x_m, y_m, yaw_rad, 0.0, scratch);
  out.reference.speed_m_s = 0;
  out.reference.heading_rate_rad_s = 0;
  return out;
}

GuidanceOutput LosGuidance::compute(double x_m, double y_m, double yaw_rad, double dt_s,
                                    State& st) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad)) {
    throw std::invalid_argument("guidance: non-finite pose");
  }
  const std::size_t last = path_.segment_count() - 1;
  // Advance while the vehicle is past the end of the active segment (u >= 1), never back: a
  // path that crosses itself must not capture the vehicle on a later or earlier pass.
  SegmentProjection p = path_.project(st.segment, x_m, y_m);
  while (p.u >= 1 && p.segment < last) {
    p = path_.project(p.segment + 1, x_m, y_m);
  }
  st.segment = p.segment;

  const double delta_m = mission_.lookahead_m();
  const double s_m = path_.along_track_m(p);
  GuidanceOutput out;
  Status& status = out.status;
  status.segment = p.segment;
  status.u = p.u;
  status.nearest = path_.point_at(s_m);
  status.los = path_.point_ahead(s_m, delta_m);
  status.cross_track_m = p.cross_track_m;
  status.along_track_m = s_m;
  status.progress = std::clamp(s_m / path_.length_m(), 0.0, 1.0);
  status.remaining_m = std::max(path_.length_m() - s_m, 0.0);

  const Waypoint& end = path_.waypoints().back();
  // The radius test only on the last segment: a closed path starts where it ends.
  const bool at_end = p.segment == last && (p.u >= 1 || std::hypot(x_m - end.x_m, y_m - end.y_m) <=
                                                            mission_.accept_radius_m);

  double psi_rad = 0;
  double offset_m = 0;
  double e_m = p.cross_track_m;  // the cross-track error the law steers on
  double chi_rad = 0;            // tangent law: the path tangent chi_t
  double correction_rad = 0;     // tangent law: psi_d minus chi_t
  if (law_ == Law::PaperLos) {
    const double dx = status.los.x_m - x_m;
    const double dy = status.los.y_m - y_m;
    if (std::hypot(dx, dy) > kMinLosDistance_m) {
      psi_rad = wrap_angle_rad(std::atan2(dy, dx));  // Eq. 11
    } else {
      psi_rad = path_.tangent_heading_rad(s_m, 0.0);
    }
  } else {
    offset_m = params_.ilos_gain * st.y_int;
    if (fillet_) {
      const FilletProjection f = path_.project_filleted(p, s_m, x_m, y_m, params_.tangent_blend_m,
                                                        params_.min_fillet_radius_m);
      chi_rad = f.tangent_rad;
      e_m = f.cross_track_m;
    } else {
      chi_rad = path_.tangent_heading_rad(s_m, params_.tangent_blend_m);
    }
    correction_rad = -std::atan((e_m + offset_m) / delta_m);
    psi_rad = wrap_angle_rad(chi_rad + correction_rad);
  }

  if (st.complete || at_end) {
    if (!st.complete) {
      st.held_heading_rad = psi_rad;
    }
    st.complete = true;
    st.have_prev = false;
    st.rate_rad_s = 0;
    status.complete = true;
    out.reference = {0.0, st.held_heading_rad, 0.0};
    status.heading_error_rad = wrap_angle_rad(st.held_heading_rad - yaw_rad);
    return out;
  }

  const double speed_m_s = std::max(p.speed_m_s, params_.min_speed_m_s);
  if (dt_s > 0) {
    if (law_ == Law::TangentLos && params_.ilos_gain > 0) {
      const double e = e_m;
      const double denom = (e + offset_m) * (e + offset_m) + delta_m * delta_m;
      const double y_max = params_.ilos_max_offset_m / params_.ilos_gain;
      st.y_int = std::clamp(st.y_int + dt_s * speed_m_s * delta_m * e / denom, -y_max, y_max);
    }
    // "fillet" differentiates only the LOS correction; the path's own turning is fed forward.
    const double differentiated_rad = fillet_ ? correction_rad : psi_rad;
    if (st.have_prev) {
      const double raw_rad_s =
          std::clamp(wrap_angle_rad(differentiated_rad - st.prev_psi_rad) / dt_s,
                     -params_.max_heading_rate_rad_s, params_.max_heading_rate_rad_s);
      const double tau = params_.heading_rate_filter_tau_s;
      const double alpha = tau > 0 ? dt_s / (tau + dt_s) : 1.0;
      st.rate_rad_s += alpha * (raw_rad_s - st.rate_rad_s);
    }
    st.prev_psi_rad = differentiated_rad;
    st.have_prev = true;
  }
  double rate_rad_s = st.rate_rad_s;
  if (fillet_) {
    // The path turns at kappa ds/dt; ds/dt = U cos(psi - chi_t) for a vehicle at speed U, and
    // none when it faces away (a vehicle pivoting on the spot must not be told to keep turning).
    const double progress = std::max(0.0, std::cos(yaw_rad - chi_rad));
    const double kappa =
        path_.fillet_curvature_1_m(s_m + speed_m_s * params_.curvature_preview_s,
                                   params_.tangent_blend_m, params_.min_fillet_radius_m);
    rate_rad_s += std::clamp(speed_m_s * progress * kappa, -params_.max_heading_rate_rad_s,
                             params_.max_heading_rate_rad_s);
  }
  out.reference = {speed_m_s, psi_rad, rate_rad_s};
  status.heading_error_rad = wrap_angle_rad(psi_rad - yaw_rad);
  return out;
}

}  // namespace tp::guidance
