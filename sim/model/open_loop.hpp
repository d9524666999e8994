// tp::sim::OpenLoopSchedule — a pre-scheduled sprocket speed history (omega_L(t), omega_R(t)),
// the input of the open-loop runs of Hong et al., Section 4 (Fig. 4 straight, Fig. 5 turning).
//
// File format (YAML):
//   description: "free text"          # optional
//   points:                           # at least one; t_s strictly increasing, >= 0
//     - {t_s: 0.0, left_rad_s: 0.0, right_rad_s: 0.0}
//     - {t_s: 1.0, left_rad_s: 2.06, right_rad_s: 2.06}
// Speeds are linearly interpolated between points and held at the first/last value outside them
// (so a schedule should end at 0). Unknown keys are errors; errors name the file and point.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace tp::sim {

struct DrivePoint {
  double t_s = 0;          ///< time since the start of the run [s]
  double left_rad_s = 0;   ///< left sprocket speed [rad/s]
  double right_rad_s = 0;  ///< right sprocket speed [rad/s]
};

/// Thrown for a malformed schedule; the message names the file and the point.
struct ScheduleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OpenLoopSchedule {
 public:
  /// Validates: non-empty, finite, t_s >= 0 and strictly increasing, |speed| <= 1000 rad/s.
  explicit OpenLoopSchedule(std::vector<DrivePoint> points, std::string description = "");

  /// Parses the format above; `where` names the source in error messages.
  static OpenLoopSchedule from_yaml(const YAML::Node& root, const std::string& where);
  static OpenLoopSchedule load_file(const std::string& path);

  /// Commanded speeds at time t_s [s] (interpolated; held outside the points). t_s must be finite.
  DrivePoint at(double t_s) const;

  double start_time_s() const { return points_.front().t_s; }
  double end_time_s() const { return points_.back().t_s; }
  const std::vector<DrivePoint>& points() const { return points_; }
  const std::string& description() const { return description_; }

 private:
  std::vector<DrivePoint> points_;
  std::string description_;
};

}  // namespace tp::sim
