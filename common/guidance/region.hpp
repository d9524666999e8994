// tp::guidance — the operating region: where the vehicle may be, in the world frame.
//
// An axis-aligned rectangle [x_min_m, x_max_m] x [y_min_m, y_max_m] (world frame of mission.hpp:
// x along the bed's length, y across it). The default is the paper's soil bin, 6.0 m x 3.7 m with
// its origin at a bed corner (Hong et al., test bed; deploy/config/vision/tag_map.yaml).
//
// Used three ways: a mission's way points and start pose must lie inside it (validate_mission
// with MissionLimits, and the station's feasibility check); guidance holds at its boundary at
// run time; motor_io stops the tracks when the fused pose is outside it by more than a margin.
// Every query treats a non-finite coordinate as outside (never as inside by a NaN comparison).
#pragma once

#include <string>
#include <utility>

#include "params/params.hpp"

namespace tp::guidance {

struct OperatingRegion {
  double x_min_m = 0.0;  ///< [m] world x lower bound
  double x_max_m = 6.0;  ///< [m] world x upper bound (the bed's 6.0 m length)
  double y_min_m = 0.0;  ///< [m] world y lower bound
  double y_max_m = 3.7;  ///< [m] world y upper bound (the bed's 3.7 m width)

  /// Whether (x, y) [m, world] lies inside the rectangle grown by margin_m on every side
  /// (a negative margin shrinks it). Edges count as inside; NaN/inf is never inside.
  bool contains(double x_m, double y_m, double margin_m = 0.0) const;
  /// [m] 0 inside or on the edge, else the Euclidean distance to the rectangle; +inf for a
  /// non-finite coordinate.
  double distance_outside_m(double x_m, double y_m) const;
  /// [m] Inside: the distance to the nearest edge (>= 0). Outside: minus distance_outside_m.
  /// -inf for a non-finite coordinate.
  double edge_distance_m(double x_m, double y_m) const;
  /// The point of the rectangle nearest to (x, y) [m, world]: (x, y) itself when inside.
  /// Non-finite input gives the rectangle's centre.
  std::pair<double, double> clamp(double x_m, double y_m) const;
  /// "[0.00, 6.00] x [0.00, 3.70] m", for messages.
  std::string describe() const;

  /// Declares x_min_m, x_max_m, y_min_m, y_max_m under `prefix` (bounds +-1e6 m).
  void declare(tp::params::Registry& r, const std::string& prefix = "region.");
  /// Throws tp::params::ParamError unless every bound is finite and min < max on both axes.
  void validate() const;
};

}  // namespace tp::guidance
