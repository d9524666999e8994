// Helpers shared by the tests that read deploy/missions and fly a kinematic vehicle on them.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>

#include "guidance/los.hpp"
#include "guidance/mission.hpp"

namespace tp::guidance::test {

/// deploy/missions of the source tree (ctest sets TP_SOURCE_DIR; the build's path otherwise).
inline std::string missions_dir() {
  const char* env = std::getenv("TP_SOURCE_DIR");
  return std::string(env ? env : TP_SOURCE_DIR_DEFAULT) + "/deploy/missions";
}

inline Mission load(const std::string& name) {
  return load_mission_file(missions_dir() + "/" + name + ".yaml");
}

struct KinematicRun {
  double max_path_error_m = 0;  ///< max distance to the polyline
  double min_x_m = 1e9, max_x_m = -1e9, min_y_m = 1e9, max_y_m = -1e9;
  double time_s = 0;
  bool completed = false;
};

/// A unicycle that turns to psi_d exactly each step and drives at v_d: guidance alone, with no
/// vehicle dynamics, so what remains is the law's own geometric error. `each(x, y, output)` is
/// called after every step.
template <typename Each>
KinematicRun fly(const Mission& m, const GuidanceParams& p, double dt_s, Each each) {
  LosGuidance g(m, p);
  double x = m.start ? m.start->x_m : m.waypoints[0].x_m;
  double y = m.start ? m.start->y_m : m.waypoints[0].y_m;
  double yaw = m.start ? m.start->yaw_rad : g.path().segment_heading_rad(0);
  KinematicRun r;
  const double limit_s = 3.0 * g.path().length_m() / 0.02 + 100;
  while (r.time_s < limit_s) {
    const auto o = g.update(x, y, yaw, dt_s);
    if (o.status.complete) {
      r.completed = true;
      break;
    }
    yaw = o.reference.heading_rad;
    x += o.reference.speed_m_s * std::cos(yaw) * dt_s;
    y += o.reference.speed_m_s * std::sin(yaw) * dt_s;
    r.time_s += dt_s;
    r.max_path_error_m = std::max(r.max_path_error_m, g.path().distance_to_path(x, y).distance_m);
    r.min_x_m = std::min(r.min_x_m, x);
    r.max_x_m = std::max(r.max_x_m, x);
    r.min_y_m = std::min(r.min_y_m, y);
    r.max_y_m = std::max(r.max_y_m, y);
    each(x, y, o);
  }
  return r;
}

}  // namespace tp::guidance::test
