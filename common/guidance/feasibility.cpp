#include "guidance/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "guidance/path.hpp"

namespace tp::guidance {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRepeated_m = 1e-6;  // mission.cpp's zero-length segment
constexpr double kDoublesBack_rad = 179.0 * kPi / 180.0;
constexpr double kMinTurn_rad = 1e-6;  // straight through

double deg(double rad) {
  return rad * 180.0 / kPi;
}

// Fixed-point numbers for the operator: enough digits to compare with the thresholds.
std::string f(double v, int digits = 2) {
  std::ostringstream s;
  if (!std::isfinite(v)) {
    s << v;
  } else {
    s << std::fixed << std::setprecision(digits) << v;
  }
  return s.str();
}

// The slip at which Wong's shear ratio g reaches `ratio` (g is odd, increasing); -1 when the
// ratio is not reached within [0, max_slip].
double slip_for_ratio(double ratio, double max_slip, double k_m, double lc_m) {
  const double r = std::abs(ratio);
  if (r > tp::vehicle::wong_shear_ratio(max_slip, k_m, lc_m)) {
    return -1;
  }
  double lo = 0, hi = max_slip;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tp::vehicle::wong_shear_ratio(mid, k_m, lc_m) < r ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Ctx {
  const Mission& m;
  const FeasibilityParams& p;
  FeasibilityReport& out;
  void add(int wp, Severity s, const char* check, const std::string& why) const {
    out.findings.push_back({wp, s, check, why});
  }
};

bool finite_wp(const Waypoint& w) {
  return std::isfinite(w.x_m) && std::isfinite(w.y_m) && std::isfinite(w.speed_m_s);
}

}  // namespace

void FeasibilityParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "gravity_m_s2", &gravity_m_s2, "m/s^2", 0.1, 100.0,
        "g for the vehicle's weight (in air on the test bed; less the buoyancy at sea)")
      .add(p + "max_sprocket_rad_s", &max_sprocket_rad_s, "rad/s", 0.01, 1000.0,
           "sprocket speed limit (control.max_sprocket_rad_s, motor_io's limit)")
      .add(p + "max_slip", &max_slip, "-", 0.01, 0.99, "highest slip the controller asks")
      .add(p + "min_speed_m_s", &min_speed_m_s, "m/s", 0.0, 1.0,
           "guidance.min_speed_m_s: slower way points are raised to it")
      .add(p + "tangent_blend_m", &tangent_blend_m, "m", 0.0, 10.0,
           "guidance.tangent_blend_m: length over which the tangent turns at a way point")
      .add(p + "corner_model", &corner_model, "guidance.corner_model: how the tangent law turns",
           {"fillet", "blend"})
      .add(p + "min_fillet_radius_m", &min_fillet_radius_m, "m", 0.0, 100.0,
           "guidance.min_fillet_radius_m: tighter corners keep the linear blend")
      .add(p + "heading_lag_s", &heading_lag_s, "s", 0.0, 60.0,
           "time constant of the heading loop (delays the start of a turn)")
      .add(p + "min_yaw_rate_rad_s", &min_yaw_rate_rad_s, "rad/s", 0.0, 10.0,
           "warn when the tracks leave less steering than this at a way point's speed")
      .add(p + "warn_overshoot_m", &warn_overshoot_m, "m", 0.0, 100.0,
           "predicted corner overshoot (or paper-law cut) above this is a warning")
      .add(p + "max_overshoot_m", &max_overshoot_m, "m", 0.0, 100.0,
           "predicted corner overshoot above this is an error")
      .add(p + "min_segment_m", &min_segment_m, "m", 0.0, 100.0,
           "segments shorter than this are a warning (their direction is noise)")
      .add(p + "settle_min_turn_deg", &settle_min_turn_deg, "deg", 0.0, 180.0,
           "corners this sharp need the LOS distance K*L to settle before the next one");
}

void FeasibilityParams::validate() const {
  using tp::params::require;
  vehicle.validate();
  soil.validate();
  require(corner_model == "fillet" || corner_model == "blend",
          "feasibility: corner_model '" + corner_model + "' is not fillet or blend");
  require(warn_overshoot_m <= max_overshoot_m,
          "feasibility: warn_overshoot_m must not exceed max_overshoot_m");
  limits.validate();
}

std::string to_string(const Finding& fd) {
  std::string s = fd.severity == Severity::Error ? "error" : "warning";
  s += fd.waypoint < 0 ? " mission" : " waypoint " + std::to_string(fd.waypoint);
  return s + " [" + fd.check + "]: " + fd.reason;
}

std::size_t FeasibilityReport::errors() const {
  return static_cast<std::size_t>(std::count_if(
      findings.begin(), findings.end(), [](auto& x) { return x.severity == Severity::Error; }));
}

std::size_t FeasibilityReport::warnings() const {
  return findings.size() - errors();
}

std::vector<Finding> FeasibilityReport::at(int waypoint) const {
  std::vector<Finding> r;
  std::copy_if(findings.begin(), findings.end(), std::back_inserter(r),
               [&](const Finding& x) { return x.waypoint == waypoint; });
  return r;
}

TurnCapability turn_capability(const FeasibilityParams& p) {
  const auto& v = p.vehicle;
  const auto& soil = p.soil;
  TurnCapability c;
  const double weight_n = v.mass_kg * p.gravity_m_s2;
  const double lc_m = 2.0 * v.contact_half_length_m;
  const double k_m = soil.shear_deformation_modulus_m;
  const double f_max = tp::vehicle::max_traction_n(soil, v, 0.5 * weight_n);
  c.track_force_limit_n = f_max * tp::vehicle::wong_shear_ratio(p.max_slip, k_m, lc_m);
  c.turning_moment_n_m = soil.lateral_resistance_coeff * weight_n * lc_m / 4.0;
  const double half_r = 0.5 * soil.motion_resistance_n;
  c.outer_force_n = half_r + c.turning_moment_n_m / (2.0 * v.half_gauge_m);
  c.straight_slip = f_max > 0 ? slip_for_ratio(half_r / f_max, p.max_slip, k_m, lc_m) : -1;
  c.can_move = c.straight_slip >= 0;
  if (!c.can_move) {
    return c;
  }
  c.max_speed_m_s = v.sprocket_radius_m * p.max_sprocket_rad_s * (1.0 - c.straight_slip);
  c.outer_slip = slip_for_ratio(c.outer_force_n / f_max, p.max_slip, k_m, lc_m);
  c.can_turn = c.outer_slip >= 0;
  // A pivoting inner track runs backwards: its resistance flips and it must push as hard as the
  // outer one (|F_i| = R/2 + M_r/(2b)).
  c.can_pivot = c.can_turn;
  return c;
}

double max_yaw_rate_rad_s(double speed_m_s, const FeasibilityParams& p) {
  const TurnCapability c = turn_capability(p);
  if (!c.can_turn || !std::isfinite(speed_m_s)) {
    return 0;
  }
  const double b = p.vehicle.half_gauge_m;
  const double top = p.vehicle.sprocket_radius_m * p.max_sprocket_rad_s;
  const double v = std::abs(speed_m_s);
  const double outer = (top * (1.0 - c.outer_slip) - v) / b;
  // Inner limit only matters when it runs backwards (yaw rate above v/b).
  const double inner = c.can_pivot ? (v + top * (1.0 - c.outer_slip)) / b : v / b;
  return std::min(outer, inner);
}

MissionLimits effective_limits(const FeasibilityParams& p) {
  MissionLimits l = p.limits;
  const TurnCapability cap = turn_capability(p);
  if (cap.can_move) l.max_speed_m_s = std::min(l.max_speed_m_s, cap.max_speed_m_s);
  return l;
}

FeasibilityReport check_feasibility(const Mission& m, const FeasibilityParams& p) {
  p.validate();
  FeasibilityReport report;
  const Ctx cx{m, p, report};
  const auto& w = m.waypoints;
  const TurnCapability cap = turn_capability(p);
  const MissionLimits& lim = p.limits;
  const double delta_m = m.los_k * m.vehicle_length_m;
  const bool delta_ok = std::isfinite(delta_m) && m.los_k > 0 && m.vehicle_length_m > 0 &&
                        delta_m >= lim.min_lookahead_m && delta_m <= lim.max_lookahead_m;

  // Everything validate_mission refuses (form and limits), at its way point: one rule for the
  // station's verdict and guidance's acceptance. bad[i]: way point i already has an error.
  const auto problems = mission_problems(m, lim);
  std::vector<bool> bad(w.size(), false);
  for (const auto& pr : problems) {
    cx.add(pr.waypoint, Severity::Error, pr.check.c_str(), pr.reason);
    if (pr.waypoint >= 0) bad[static_cast<std::size_t>(pr.waypoint)] = true;
  }
  if (w.size() >
      std::min<std::size_t>(kMaxMissionWaypoints, static_cast<std::size_t>(lim.max_waypoints))) {
    return report;  // too long to look at further (mission_problems did not either)
  }
  const int n = static_cast<int>(w.size());
  if (!cap.can_move) {
    cx.add(-1, Severity::Error, "traction",
           "the tracks cannot overcome the motion resistance R = " +
               f(p.soil.motion_resistance_n, 0) + " N on this soil (limit 2 x " +
               f(cap.track_force_limit_n, 0) + " N at slip " + f(p.max_slip) + ")");
  }
  if (std::abs(m.vehicle_length_m - p.vehicle.length_m) > 1e-6 &&
      std::isfinite(m.vehicle_length_m)) {
    cx.add(-1, Severity::Warning, "los",
           "vehicle_length_m " + f(m.vehicle_length_m) + " m differs from the vehicle's " +
               f(p.vehicle.length_m) + " m: the LOS distance K*L is not what was intended");
  }

  // Per way point, beyond the limits: the tracks' own top speed, speed floor, steering headroom,
  // closeness to the region's edge.
  std::vector<bool> ok(w.size(), true);
  const double overhang_m = 0.5 * p.vehicle.width_m;
  for (int i = 0; i < n; ++i) {
    const Waypoint& q = w[i];
    // Model checks only between points inside the region (1e308 would make them inf/NaN).
    ok[i] = finite_wp(q) && lim.region.contains(q.x_m, q.y_m);
    if (bad[i]) continue;
    const bool last = i + 1 == n;
    if (cap.can_move && q.speed_m_s > cap.max_speed_m_s) {
      cx.add(i, Severity::Error, "speed",
             "speed " + f(q.speed_m_s, 3) + " m/s is above the tracks' top speed " +
                 f(cap.max_speed_m_s, 3) + " m/s (sprocket limit " + f(p.max_sprocket_rad_s, 1) +
                 " rad/s x r " + f(p.vehicle.sprocket_radius_m, 3) + " m at the straight slip " +
                 f(cap.straight_slip, 3) + ")");
    } else if (q.speed_m_s > 0 && q.speed_m_s < p.min_speed_m_s && !last) {
      cx.add(i, Severity::Warning, "speed",
             "speed " + f(q.speed_m_s, 3) + " m/s is below guidance's floor " +
                 f(p.min_speed_m_s, 3) + " m/s, which the vehicle will drive instead");
    } else if (cap.can_turn && q.speed_m_s > 0 &&
               max_yaw_rate_rad_s(q.speed_m_s, p) < p.min_yaw_rate_rad_s) {
      cx.add(i, Severity::Warning, "speed",
             "at " + f(q.speed_m_s, 3) + " m/s the tracks leave only " +
                 f(max_yaw_rate_rad_s(q.speed_m_s, p), 3) +
                 " rad/s of yaw rate to steer with (sprocket limit)");
    }
    const double edge = lim.region.edge_distance_m(q.x_m, q.y_m);
    if (edge >= 0 && edge < overhang_m) {
      cx.add(i, Severity::Warning, "region",
             "(" + f(q.x_m) + ", " + f(q.y_m) + ") m is " + f(edge) +
                 " m from the edge of the operating region " + lim.region.describe() +
                 ": the body (half width " + f(overhang_m) + " m) reaches past it");
    }
  }

  // Segments.
  std::vector<double> len(w.size() > 1 ? w.size() - 1 : 0, 0.0);
  std::vector<double> heading(len.size(), 0.0);
  std::vector<bool> seg_ok(len.size(), false);
  for (int s = 0; s + 1 < n; ++s) {
    if (!ok[s] || !ok[s + 1]) {
      continue;
    }
    const double dx = w[s + 1].x_m - w[s].x_m;
    const double dy = w[s + 1].y_m - w[s].y_m;
    len[s] = std::hypot(dx, dy);
    if (len[s] < kRepeated_m) {
      continue;  // an error of mission_problems' (zero-length segment)
    }
    seg_ok[s] = true;
    heading[s] = std::atan2(dy, dx);
    if (len[s] < p.min_segment_m) {
      cx.add(s + 1, Severity::Warning, "geometry",
             "segment " + std::to_string(s) + " is only " + f(len[s], 4) +
                 " m long: its direction is dominated by position noise");
    }
  }

  // Corners (interior way points).
  std::vector<double> turn(w.size(), 0.0);
  std::vector<bool> turn_ok(w.size(), false);
  bool turn_traction_reported = false;
  std::vector<double> cut_m(w.size(), 0.0), cut_r_m(w.size(), 0.0);
  for (int i = 1; i + 1 < n; ++i) {
    if (!seg_ok[i - 1] || !seg_ok[i]) {
      continue;
    }
    const double dchi = wrap_angle_rad(heading[i] - heading[i - 1]);
    const double a_turn = std::abs(dchi);
    turn[i] = dchi;
    turn_ok[i] = true;
    if (a_turn < kMinTurn_rad) {
      continue;
    }
    if (a_turn >= kDoublesBack_rad) {
      cx.add(i, Severity::Error, "turn",
             "the path doubles back (turn of " + f(deg(a_turn), 1) +
                 " deg): the direction of the turn is undefined");
      continue;
    }
    if (!cap.can_turn) {
      if (!turn_traction_reported && a_turn > kPi / 180) {
        cx.add(
            i, Severity::Error, "traction",
            "the tracks cannot turn on this soil: a steady turn needs " + f(cap.outer_force_n, 0) +
                " N from the outer track (R/2 + M_r/(2b), M_r = " + f(cap.turning_moment_n_m, 0) +
                " N m), the limit is " + f(cap.track_force_limit_n, 0) + " N");
        turn_traction_reported = true;
      }
      continue;
    }
    if (!delta_ok || !cap.can_move) {
      continue;
    }
    const double v = std::max(w[i].speed_m_s, p.min_speed_m_s);
    const double omega_cap = max_yaw_rate_rad_s(v, p);
    const double r_min = omega_cap > 0 ? v / omega_cap : std::numeric_limits<double>::infinity();
    const bool paper = m.law == Law::PaperLos;
    // The tangent law turns its heading over 2h; Eq. 11 turns it while the LOS point sweeps the
    // corner, over about the look-ahead Delta.
    const double h =
        paper ? 0.5 * delta_m : std::min({0.5 * p.tangent_blend_m, 0.5 * len[i - 1], 0.5 * len[i]});
    const double r_fillet = h / std::tan(0.5 * a_turn);
    const double r_blend = !paper && p.corner_model == "fillet" && r_fillet >= p.min_fillet_radius_m
                               ? r_fillet
                               : 2.0 * h / a_turn;
    const double r_turn = std::max(r_blend, r_min);
    const double lead = h - v * p.heading_lag_s;
    const double overshoot = r_turn * (1.0 - std::cos(a_turn)) - lead * std::sin(a_turn);
    const std::string head = "turn of " + f(deg(a_turn), 1) + " deg at " + f(v, 3) + " m/s: ";
    std::string why;
    if (r_min > r_blend) {
      why = "guidance asks a " + f(r_blend) + " m radius (yaw rate " + f(v / r_blend, 2) +
            " rad/s), the tracks give at most " + f(omega_cap, 2) + " rad/s (radius " + f(r_min) +
            " m) at this speed; ";
    }
    why += "predicted overshoot " + f(overshoot) + " m (radius " + f(r_turn) + " m, heading lag " +
           f(p.heading_lag_s, 1) + " s)";
    if (overshoot > p.max_overshoot_m) {
      cx.add(i, Severity::Error, "turn",
             head + why + " > " + f(p.max_overshoot_m) + " m: slow down or round the corner");
    } else if (overshoot > p.warn_overshoot_m) {
      cx.add(i, Severity::Warning, "turn", head + why + " > " + f(p.warn_overshoot_m) + " m");
    }
    if (paper) {
      const double r_loc = 0.5 * (len[i - 1] + len[i]) / a_turn;
      const double cut = r_loc * (1.0 - std::cos(std::min(delta_m / r_loc, 0.5 * kPi)));
      cut_m[i] = cut;
      cut_r_m[i] = r_loc;
    }
  }
  // One paper-law finding per run of consecutive cutting corners (a sampled curve), at its worst.
  for (int i = 1; i + 1 < n; ++i) {
    if (!(cut_m[i] > p.warn_overshoot_m)) {
      continue;
    }
    int j = i, worst = i;
    while (j + 1 < n - 1 && cut_m[j + 1] > p.warn_overshoot_m) {
      ++j;
      worst = cut_m[j] > cut_m[worst] ? j : worst;
    }
    cx.add(worst, Severity::Warning, "law",
           "paper_los (Eq. 11) aims " + f(delta_m) + " m ahead from the vehicle: on the curve " +
               (j > i ? "of way points " + std::to_string(i) + "-" + std::to_string(j)
                      : std::string("at this way point")) +
               " (local radius " + f(cut_r_m[worst]) + " m) it cuts inside by about " +
               f(cut_m[worst]) + " m; tangent_los does not");
    i = j;
  }

  // Settling between corners.
  if (delta_ok) {
    const double min_turn = p.settle_min_turn_deg * kPi / 180.0;
    for (int s = 1; s + 2 < n; ++s) {
      if (!turn_ok[s] || !turn_ok[s + 1] || !seg_ok[s]) {
        continue;
      }
      if (std::abs(turn[s]) >= min_turn && std::abs(turn[s + 1]) >= min_turn && len[s] < delta_m) {
        const double left = std::exp(-len[s] / delta_m);
        cx.add(s + 1, Severity::Warning, "settle",
               "segment " + std::to_string(s) + " (" + f(len[s]) +
                   " m) is shorter than the LOS distance K*L = " + f(delta_m) +
                   " m between turns of " + f(deg(std::abs(turn[s])), 0) + " and " +
                   f(deg(std::abs(turn[s + 1])), 0) + " deg: " + f(100 * left, 0) +
                   " % of the first turn's transient is left when this one starts");
      }
    }
  }

  // Switching: only the end of the path has a radius.
  if (n >= 2 && seg_ok[n - 2] && std::isfinite(m.accept_radius_m) &&
      m.accept_radius_m >= len[n - 2]) {
    cx.add(n - 1, Severity::Warning, "switch",
           "accept_radius_m " + f(m.accept_radius_m, 3) +
               " m is not shorter than the last "
               "segment (" +
               f(len[n - 2], 3) +
               " m): the mission ends as soon as the vehicle "
               "reaches that segment");
  }

  std::stable_sort(report.findings.begin(), report.findings.end(),
                   [](const Finding& a, const Finding& b) { return a.waypoint < b.waypoint; });
  return report;
}

}  // namespace tp::guidance
