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

// Every reason names the mission, so a rejection in a log or on the operator's screen is
// self-explaining.
struct Fail {
  std::string prefix;
  [[noreturn]] void operator()(const std::string& why) const { throw MissionError(prefix + why); }
};

void check_id(const std::string& id, const Fail& fail) {
  if (id.empty()) {
    fail("id is empty");
  }
  if (id.size() > kMaxMissionIdLength) {
    fail("id '" + id.substr(0, 20) + "...' is " + std::to_string(id.size()) +
         " characters, more than " + std::to_string(kMaxMissionIdLength));
  }
  for (const char c : id) {
    // The id travels in topics and log file names: printable, no blanks.
    if (c <= ' ' || c > '~') {
      fail("id '" + id + "' contains a blank or non-printable character");
    }
  }
}

}  // namespace

void validate_mission(const Mission& m) {
  const Fail fail{"mission '" + m.id.substr(0, kMaxMissionIdLength) + "': "};
  check_id(m.id, fail);
  const auto& w = m.waypoints;
  if (w.size() < 2) {
    fail("needs at least two way points, has " + std::to_string(w.size()));
  }
  for (std::size_t i = 0; i < w.size(); ++i) {
    const std::string at = "waypoint " + std::to_string(i) + ": ";
    if (!std::isfinite(w[i].x_m) || !std::isfinite(w[i].y_m) || !std::isfinite(w[i].speed_m_s)) {
      fail(at + "not a finite number (x_m " + num(w[i].x_m) + ", y_m " + num(w[i].y_m) +
           ", speed_m_s " + num(w[i].speed_m_s) + ")");
    }
    if (w[i].speed_m_s < 0) {
      fail(at + "negative speed_m_s " + num(w[i].speed_m_s));
    }
    if (w[i].speed_m_s == 0 && i + 1 < w.size()) {
      fail(at + "zero speed_m_s before the last way point (the vehicle would stop there)");
    }
    if (i > 0) {
      const double len = std::hypot(w[i].x_m - w[i - 1].x_m, w[i].y_m - w[i - 1].y_m);
      if (len < kMinSegmentLength_m) {
        fail(at + "zero-length segment from waypoint " + std::to_string(i - 1) +
             " (same position)");
      }
    }
  }
  // Each factor on its own: a negative K times a negative L is positive but meaningless.
  if (!std::isfinite(m.los_k) || !std::isfinite(m.vehicle_length_m) || !(m.los_k > 0) ||
      !(m.vehicle_length_m > 0)) {
    fail("LOS distance K*L = " + num(m.los_k) + " * " + num(m.vehicle_length_m) +
         " must be positive and finite (los_k > 0 and vehicle_length_m > 0)");
  }
  if (!std::isfinite(m.accept_radius_m) || m.accept_radius_m < 0) {
    fail("accept_radius_m " + num(m.accept_radius_m) + " must be finite and >= 0");
  }
  if (!std::isfinite(m.link_loss_timeout_s) || !(m.link_loss_timeout_s > 0)) {
    fail("link_loss timeout_s " + num(m.link_loss_timeout_s) + " must be finite and > 0");
  }
  if (m.start && (!std::isfinite(m.start->x_m) || !std::isfinite(m.start->y_m) ||
                  !std::isfinite(m.start->yaw_rad))) {
    fail("start pose is not finite");
  }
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
