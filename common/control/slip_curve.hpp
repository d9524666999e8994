// tp::control — the identified net-track-force vs slip relation (Hong et al., Fig. 11).
//
// Hong et al. identify, from straight runs under different loads, the SUM of the net forces of
// both tracks (traction minus resistance, N) against track slip, and fit a straight line: zero net
// force at about 3 % slip (the slip needed just to move) and about 589 N at the top of the measured
// range. The controller reads this curve backwards to turn a desired net force into a desired slip
// (between Eq. 21 and Eq. 22).
//
// The curve is stored as points {slip, total net force} and interpolated piecewise-linearly, so a
// straight fit (two or three points), a measured table or a smoothed Wong-type curve all load the
// same way. Both columns must be strictly increasing: the inverse must be a function.
//
// Each track carries half of the total in a straight run, so one track's desired slip is
// slip_for_total_force(2 * F_track_desired).
#pragma once

#include <string>
#include <vector>

namespace tp::control {

/// One point of the curve: slip [-] (Eq. 4-5 definition) and total net force of both tracks [N].
struct SlipForcePoint {
  double slip = 0.0;
  double total_net_force_n = 0.0;
};

/// Result of the inverse lookup. `clamped` is true when the force was outside the curve's force
/// range and the slip was held at the end of the slip range.
struct SlipLookup {
  double slip = 0.0;
  bool clamped = false;
};

class SlipCurve {
 public:
  /// Why `points` cannot form a curve ("" when they can): fewer than 2 points, a non-finite value,
  /// or a column that is not strictly increasing (the point index is named).
  static std::string check_points(const std::vector<SlipForcePoint>& points);

  /// Builds a curve; throws tp::params::ParamError with check_points()'s reason when invalid.
  /// `source` and `fit` are free text carried along for logs (where the points came from).
  static SlipCurve from_points(std::vector<SlipForcePoint> points, std::string source = "",
                               std::string fit = "");

  /// Loads a curve from a file, chosen by extension:
  ///  .yaml/.yml — `points: [[slip, force_n], ...]`, optional `source:` and `fit:` text; any other
  ///               key is an error;
  ///  .csv       — header `slip,total_net_force_n`, one point per line; blank lines and lines
  ///               starting with '#' are skipped.
  /// Throws tp::params::ParamError naming the file (and line for CSV) on any problem.
  static SlipCurve load(const std::string& path);

  /// Total net force of both tracks [N] at `slip` [-], piecewise linear between points. Outside
  /// the slip range the end force is returned (no extrapolation beyond what was identified).
  /// Throws std::invalid_argument for a non-finite slip.
  double total_net_force_n(double slip) const;

  /// Slip [-] that gives total net force `force_n` [N]; a force outside [min_force_n(),
  /// max_force_n()] gives the end slip with `clamped` set. Throws std::invalid_argument for a
  /// non-finite force.
  SlipLookup slip_for_total_force(double force_n) const;

  /// Slip at zero total net force [-]: the steady straight-running slip (3 % for the paper).
  /// When the curve does not reach zero force it is the end slip nearest to it.
  double zero_force_slip() const { return slip_for_total_force(0.0).slip; }

  double min_slip() const { return points_.front().slip; }
  double max_slip() const { return points_.back().slip; }
  double min_force_n() const { return points_.front().total_net_force_n; }
  double max_force_n() const { return points_.back().total_net_force_n; }

  const std::vector<SlipForcePoint>& points() const { return points_; }
  const std::string& source() const { return source_; }
  const std::string& fit() const { return fit_; }

 private:
  SlipCurve() = default;
  std::vector<SlipForcePoint> points_;
  std::string source_;
  std::string fit_;
};

}  // namespace tp::control
