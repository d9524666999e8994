#include "baselines/track_command.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "params/params.hpp"

namespace tp::baselines {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Bounds far beyond any tracked vehicle, there only so that products cannot overflow.
constexpr double kMaxSpeedMS = 100.0;
constexpr double kMaxRateRadS = 100.0;
constexpr double kMaxAngleRad = 1e6;
constexpr double kMaxLengthM = 1e6;

}  // namespace

double wrap_rad(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

void check_vehicle(const tp::vehicle::VehicleParams& vehicle, const std::string& who) {
  tp::params::require(std::isfinite(vehicle.half_gauge_m) && vehicle.half_gauge_m > 0 &&
                          std::isfinite(vehicle.sprocket_radius_m) && vehicle.sprocket_radius_m > 0,
                      who + ": vehicle half_gauge_m and sprocket_radius_m must be finite and > 0");
  vehicle.validate();
}

TrackCommand rejected(std::string reason) {
  TrackCommand c;
  c.valid = false;
  c.reason = std::move(reason);
  return c;
}

std::string check_inputs(const PathTrackingInputs& in, const std::string& who) {
  const std::string bad = tp::params::check_bounded_inputs(
      who, {{"v_d_m_s", in.v_d_m_s, kMaxSpeedMS},
            {"psi_d_rad", in.psi_d_rad, kMaxAngleRad},
            {"psi_rate_d_rad_s", in.psi_rate_d_rad_s, kMaxRateRadS},
            {"along_track_m", in.along_track_m, kMaxLengthM},
            {"x_m", in.x_m, kMaxLengthM},
            {"y_m", in.y_m, kMaxLengthM},
            {"psi_rad", in.psi_rad, kMaxAngleRad},
            {"v_m_s", in.v_m_s, kMaxSpeedMS},
            {"yaw_rate_rad_s", in.yaw_rate_rad_s, kMaxRateRadS}});
  if (!bad.empty()) return bad;
  if (in.v_d_m_s < 0) return who + ": input v_d_m_s is negative (guidance speeds are >= 0)";
  return "";
}

TrackCommand kinematic_track_command(double speed_m_s, double yaw_rate_rad_s, double half_gauge_m,
                                     double sprocket_radius_m, double max_sprocket_rad_s) {
  const double v[] = {speed_m_s, yaw_rate_rad_s, half_gauge_m, sprocket_radius_m,
                      max_sprocket_rad_s};
  for (double x : v) {
    if (!std::isfinite(x)) return rejected("kinematic drive: non-finite input");
  }
  if (std::abs(speed_m_s) > kMaxSpeedMS || std::abs(yaw_rate_rad_s) > kMaxRateRadS) {
    return rejected("kinematic drive: speed or yaw rate beyond +-100");
  }
  if (!(half_gauge_m > 0) || !(sprocket_radius_m > 0) || !(max_sprocket_rad_s > 0)) {
    return rejected("kinematic drive: half gauge, sprocket radius and sprocket limit must be > 0");
  }
  TrackCommand c;
  c.speed_cmd_m_s = speed_m_s;
  c.yaw_rate_cmd_rad_s = yaw_rate_rad_s;
  c.curvature_1_m = speed_m_s != 0.0 ? yaw_rate_rad_s / speed_m_s : 0.0;
  c.left_rad_s = (speed_m_s - half_gauge_m * yaw_rate_rad_s) / sprocket_radius_m;
  c.right_rad_s = (speed_m_s + half_gauge_m * yaw_rate_rad_s) / sprocket_radius_m;
  const double peak = std::max(std::abs(c.left_rad_s), std::abs(c.right_rad_s));
  if (peak > max_sprocket_rad_s) {
    const double k = max_sprocket_rad_s / peak;
    c.left_rad_s *= k;
    c.right_rad_s *= k;
    c.speed_limited = true;
  }
  return c;
}

}  // namespace tp::baselines
