#include "guidance/mission.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tp::guidance {
namespace {

// Shorter segments than this are treated as repeated way points: Eq. 7 divides by d_n^2.
constexpr double kMinSegmentLength_m = 1e-6;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string id_problem(const std::string& id) {
  if (id.empty()) {
    return "id is empty";
  }
  if (id.size() > kMaxMissionIdLength) {
    return "id '" + id.substr(0, 20) + "...' is " + std::to_string(id.size()) +
           " characters, more than " + std::to_string(kMaxMissionIdLength);
  }
  for (const char c : id) {
    // The id travels in topics and log file names: printable, no blanks.
    if (c <= ' ' || c > '~') {
      return "id '" + id + "' contains a blank or non-printable character";
    }
  }
  return "";
}

bool finite_pose(const Pose2& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad);
}

// One pass over the mission; `lim` null checks the form only. Every way point's first problem,
// then the mission-level ones, so a report lists them in the operator's reading order.
std::vector<MissionProblem> problems(const Mission& m, const MissionLimits* lim) {
  std::vector<MissionProblem> out;
  auto add = [&](int wp, const char* check, std::string why) {
    out.push_back({wp, check, std::move(why)});
  };
  if (auto why = id_problem(m.id); !why.empty()) add(-1, "mission", why);
  const auto& w = m.waypoints;
  const std::size_t cap =
      lim ? std::min<std::size_t>(kMaxMissionWaypoints,
                                  static_cast<std::size_t>(std::max(lim->max_waypoints, 0)))
          : kMaxMissionWaypoints;
  if (w.size() < 2) {
    add(-1, "geometry", "needs at least two way points, has " + std::to_string(w.size()));
  } else if (w.size() > cap) {
    // Nothing per way point: a mission this long is not looked at further.
    add(-1, "geometry",
        "has " + std::to_string(w.size()) + " way points, more than the limit of " +
            std::to_string(cap) + (lim ? " (mission.max_waypoints)" : " (the Mission topic's)"));
    return out;
  }
  if (lim && m.start && finite_pose(*m.start) &&
      !lim->region.contains(m.start->x_m, m.start->y_m)) {
    add(-1, "region",
        "start pose (" + num(m.start->x_m) + ", " + num(m.start->y_m) +
            ") m is outside the operating region " + lim->region.describe());
  }
  for (std::size_t k = 0; k < w.size(); ++k) {
    const int i = static_cast<int>(k);
    const Waypoint& q = w[k];
    if (!std::isfinite(q.x_m) || !std::isfinite(q.y_m) || !std::isfinite(q.speed_m_s)) {
      add(i, "geometry",
          "not a finite number (x_m " + num(q.x_m) + ", y_m " + num(q.y_m) + ", speed_m_s " +
              num(q.speed_m_s) + ")");
    } else if (lim && !lim->region.contains(q.x_m, q.y_m)) {
      add(i, "region",
          "(" + num(q.x_m) + ", " + num(q.y_m) + ") m is outside the operating region " +
              lim->region.describe() + ", " + num(lim->region.distance_outside_m(q.x_m, q.y_m)) +
              " m beyond it");
    } else if (q.speed_m_s < 0) {
      add(i, "speed", "negative speed_m_s " + num(q.speed_m_s));
    } else if (q.speed_m_s == 0 && k + 1 < w.size()) {
      add(i, "speed", "zero speed_m_s before the last way point (the vehicle would stop there)");
    } else if (lim && !(q.speed_m_s <= lim->max_speed_m_s)) {
      add(i, "speed",
          "speed_m_s " + num(q.speed_m_s) + " is above the limit " + num(lim->max_speed_m_s) +
              " m/s");
    } else if (k > 0 && std::isfinite(w[k - 1].x_m) && std::isfinite(w[k - 1].y_m) &&
               std::hypot(q.x_m - w[k - 1].x_m, q.y_m - w[k - 1].y_m) < kMinSegmentLength_m) {
      add(i, "geometry",
          "zero-length segment from waypoint " + std::to_string(k - 1) + " (same position)");
    }
  }
  // Each factor on its own: a negative K times a negative L is positive but meaningless.
  const double kl = m.los_k * m.vehicle_length_m;
  if (!std::isfinite(m.los_k) || !std::isfinite(m.vehicle_length_m) || !(m.los_k > 0) ||
      !(m.vehicle_length_m > 0) || !std::isfinite(kl)) {
    add(-1, "los",
        "LOS distance K*L = " + num(m.los_k) + " * " + num(m.vehicle_length_m) +
            " must be positive and finite (los_k > 0 and vehicle_length_m > 0)");
  } else if (lim && (kl < lim->min_lookahead_m || kl > lim->max_lookahead_m)) {
    add(-1, "los",
        "LOS distance K*L = " + num(m.los_k) + " * " + num(m.vehicle_length_m) + " = " + num(kl) +
            " m is outside [" + num(lim->min_lookahead_m) + ", " + num(lim->max_lookahead_m) +
            "] m (mission.min_lookahead_m, max_lookahead_m)");
  }
  if (!std::isfinite(m.accept_radius_m) || m.accept_radius_m < 0) {
    add(-1, "mission", "accept_radius_m " + num(m.accept_radius_m) + " must be finite and >= 0");
  }
  if (!std::isfinite(m.link_loss_timeout_s) || !(m.link_loss_timeout_s > 0)) {
    add(-1, "link_loss",
        "link_loss timeout_s " + num(m.link_loss_timeout_s) + " must be finite and > 0");
  } else if (lim && (m.link_loss_timeout_s < lim->min_link_loss_timeout_s ||
                     m.link_loss_timeout_s > lim->max_link_loss_timeout_s)) {
    add(-1, "link_loss",
        "link_loss timeout_s " + num(m.link_loss_timeout_s) + " is outside [" +
            num(lim->min_link_loss_timeout_s) + ", " + num(lim->max_link_loss_timeout_s) + "] s");
  }
  if (lim && m.link_loss == LinkLossPolicy::Continue && !lim->allow_link_loss_continue) {
    add(-1, "link_loss",
        "link_loss policy 'continue' (drive on without an operator) needs the operator's "
        "explicit permission (tp-station --allow-link-loss-continue / "
        "mission.allow_link_loss_continue)");
  }
  if (m.start && !finite_pose(*m.start)) {
    add(-1, "mission", "start pose is not finite");
  }
  return out;
}

[[noreturn]] void throw_first(const Mission& m, const MissionProblem& p) {
  std::string where = p.waypoint >= 0 ? "waypoint " + std::to_string(p.waypoint) + ": " : "";
  throw MissionError("mission '" + m.id.substr(0, kMaxMissionIdLength) + "': " + where + p.reason);
}

}  // namespace

void MissionLimits::declare(tp::params::Registry& r, const std::string& p,
                            const std::string& region_prefix) {
  r.add(p + "max_waypoints", &max_waypoints, "-", 2, static_cast<int>(kMaxMissionWaypoints),
        "most way points a mission may have (YAML and CSV alike)")
      .add(p + "max_speed_m_s", &max_speed_m_s, "m/s", 0.001, 10.0,
           "no way point faster (the station also caps at the tracks' top speed)")
      .add(p + "min_lookahead_m", &min_lookahead_m, "m", 1e-3, 100.0,
           "smallest LOS distance K*L a mission may set")
      .add(p + "max_lookahead_m", &max_lookahead_m, "m", 1e-3, 1000.0,
           "largest LOS distance K*L a mission may set")
      .add(p + "min_link_loss_timeout_s", &min_link_loss_timeout_s, "s", 0.1, 3600.0,
           "shortest link-loss timeout a mission may set")
      .add(p + "max_link_loss_timeout_s", &max_link_loss_timeout_s, "s", 0.1, 3600.0,
           "longest link-loss timeout a mission may set")
      .add(p + "allow_link_loss_continue", &allow_link_loss_continue,
           "accept missions whose link-loss policy is 'continue' (drive on without an "
           "operator); off unless the operator allows it");
  if (!region_prefix.empty()) region.declare(r, region_prefix);
}

void MissionLimits::validate() const {
  using tp::params::require;
  require(max_waypoints >= 2 && max_waypoints <= static_cast<int>(kMaxMissionWaypoints),
          "mission: max_waypoints must be in [2, " + std::to_string(kMaxMissionWaypoints) + "]");
  require(std::isfinite(max_speed_m_s) && max_speed_m_s > 0,
          "mission: max_speed_m_s must be finite and > 0");
  require(std::isfinite(min_lookahead_m) && min_lookahead_m > 0 && std::isfinite(max_lookahead_m) &&
              min_lookahead_m <= max_lookahead_m,
          "mission: need 0 < min_lookahead_m <= max_lookahead_m");
  require(std::isfinite(min_link_loss_timeout_s) && min_link_loss_timeout_s > 0 &&
              std::isfinite(max_link_loss_timeout_s) &&
              min_link_loss_timeout_s <= max_link_loss_timeout_s,
          "mission: need 0 < min_link_loss_timeout_s <= max_link_loss_timeout_s");
  region.validate();
}

std::vector<MissionProblem> mission_problems(const Mission& m) {
  return problems(m, nullptr);
}

std::vector<MissionProblem> mission_problems(const Mission& m, const MissionLimits& limits) {
  return problems(m, &limits);
}

void validate_mission(const Mission& m) {
  const auto p = problems(m, nullptr);
  if (!p.empty()) throw_first(m, p.front());
}

void validate_mission(const Mission& m, const MissionLimits& limits) {
  const auto p = problems(m, &limits);
  if (!p.empty()) throw_first(m, p.front());
}

const char* to_string(Law law) {
  switch (law) {
    case Law::PaperLos:
      return "paper_los";
    case Law::TangentLos:
      return "tangent_los";
  }
  return "?";
}

Law parse_law(const std::string& text) {
  if (text == "paper_los") {
    return Law::PaperLos;
  }
  if (text == "tangent_los") {
    return Law::TangentLos;
  }
  throw MissionError("law '" + text + "' is not paper_los or tangent_los");
}

std::vector<Waypoint> arc_waypoints(double cx_m, double cy_m, double radius_m,
                                    double start_angle_rad, double sweep_rad, double max_step_rad,
                                    double speed_m_s) {
  if (!std::isfinite(cx_m) || !std::isfinite(cy_m) || !std::isfinite(radius_m) ||
      !std::isfinite(start_angle_rad) || !std::isfinite(sweep_rad) ||
      !std::isfinite(max_step_rad) || !std::isfinite(speed_m_s)) {
    throw MissionError("arc: non-finite input");
  }
  if (!(radius_m > 0)) {
    throw MissionError("arc: radius_m must be > 0");
  }
  if (!(max_step_rad > 0)) {
    throw MissionError("arc: max_step_rad must be > 0");
  }
  if (sweep_rad == 0) {
    throw MissionError("arc: zero sweep");
  }
  // Round up, less a little, so a sweep that is an exact multiple of the step (360/10) is not
  // split one finer by rounding error.
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep_rad) / max_step_rad - 1e-9)));
  std::vector<Waypoint> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double a = start_angle_rad + sweep_rad * k / n;
    out.push_back({cx_m + radius_m * std::cos(a), cy_m + radius_m * std::sin(a), speed_m_s});
  }
  return out;
}

}  // namespace tp::guidance
