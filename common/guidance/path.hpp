// tp::guidance — geometry of a way-point path (a polyline in the world frame).
//
// Hong et al., "A path tracking control algorithm for underwater mining vehicles", Eq. 7-10:
//   u   = ((x - x_n)(x_{n+1} - x_n) + (y - y_n)(y_{n+1} - y_n)) / d_n^2        (7)
//   x_d = x_n + u (x_{n+1} - x_n),  y_d = y_n + u (y_{n+1} - y_n)              (8), (9)
//   v_d = v_n + u (v_{n+1} - v_n)                                              (10)
// plus what the LOS laws need around it: the point a given distance further along the path, the
// signed cross-track error and the distance to the whole polyline (the true tracking error).
//
// Along-track distance s [m] is measured along the polyline from way point 0. Before way point 0
// and past the last way point the path is extended straight along the first / last segment, so
// a look-ahead point exists everywhere.
#pragma once

#include <cstddef>
#include <vector>

#include "guidance/mission.hpp"

namespace tp::guidance {

struct Point2 {
  double x_m = 0;
  double y_m = 0;
};

/// The projection of a point on one segment (Eq. 7-10).
struct SegmentProjection {
  std::size_t segment = 0;   ///< n: the segment from way point n to n+1
  double u = 0;              ///< Eq. 7, unclamped: < 0 before way point n, > 1 past way point n+1
  double u_clamped = 0;      ///< u limited to [0, 1]
  Point2 on_line;            ///< Eq. 8-9 with u: the foot of the perpendicular on the line
  Point2 on_segment;         ///< Eq. 8-9 with u_clamped: the nearest point of the segment
  double speed_m_s = 0;      ///< Eq. 10 with u_clamped (no extrapolation past the way points)
  double cross_track_m = 0;  ///< signed distance from the line, positive left of the direction
};

/// Where a point is relative to the filleted path (Path::project_filleted).
struct FilletProjection {
  double cross_track_m = 0;  ///< signed distance from the filleted path, positive left
  double tangent_rad = 0;    ///< path direction at the nearest point, (-pi, pi]
  double curvature_1_m = 0;  ///< signed curvature there [1/m], positive turning left
  bool on_arc = false;       ///< the nearest point lies on a corner's arc
};

/// The nearest point of the whole polyline.
struct PolylineDistance {
  double distance_m = 0;  ///< >= 0
  std::size_t segment = 0;
  double along_track_m = 0;  ///< s of the nearest point, in [0, length_m()]
  Point2 nearest;
};

class Path {
 public:
  /// Throws MissionError when fewer than two way points, a non-finite value or a zero-length
  /// segment would make the geometry undefined (validate_mission checks the same and more).
  explicit Path(std::vector<Waypoint> waypoints);

  std::size_t waypoint_count() const { return wp_.size(); }
  std::size_t segment_count() const { return wp_.size() - 1; }
  const Waypoint& waypoint(std::size_t i) const { return wp_.at(i); }
  const std::vector<Waypoint>& waypoints() const { return wp_; }

  /// d_n: length of segment n [m].
  double segment_length_m(std::size_t n) const { return len_.at(n); }
  /// Along-track distance of way point i from way point 0 [m].
  double cumulative_length_m(std::size_t i) const { return cum_.at(i); }
  double length_m() const { return cum_.back(); }
  /// Direction of segment n, counter-clockwise from world +x, in (-pi, pi] [rad].
  double segment_heading_rad(std::size_t n) const { return heading_.at(n); }

  /// Eq. 7-10 for the world point (x_m, y_m) on segment n.
  SegmentProjection project(std::size_t n, double x_m, double y_m) const;

  /// Along-track distance [m] of a projection on segment n: u is clamped to [0, 1] except that
  /// it may go below 0 on the first segment and above 1 on the last, where the path is extended.
  double along_track_m(const SegmentProjection& p) const;

  /// The point at along-track distance s_m [m]; s < 0 and s > length_m() extend the first / last
  /// segment in a straight line.
  Point2 point_at(double s_m) const;

  /// The point `distance_m` further along the path than along-track position `s_m`, crossing
  /// into later segments and running on past the end (the LOS point of Eq. 11).
  Point2 point_ahead(double s_m, double distance_m) const { return point_at(s_m + distance_m); }

  /// Path tangent direction at along-track distance s_m [rad, (-pi, pi]], with the corner at each
  /// interior way point rounded: within blend_m/2 of way point i (and never more than half of
  /// either adjacent segment) the heading turns linearly with s from the incoming to the
  /// outgoing segment's direction. On a finely sampled arc this gives the arc's own tangent.
  /// blend_m = 0 gives the segments' own headings with a step at each way point.
  double tangent_heading_rad(double s_m, double blend_m) const;

  /// The path with each interior way point's corner replaced by a circular arc (a fillet)
  /// tangent to both segments at h = min(blend_m/2, half of either segment) from the way point:
  /// radius rho = h / tan(|turn|/2), curvature 1/rho from the first tangent point to the second
  /// and 0 elsewhere, so the path's direction is continuous and its curvature known in closed form
  /// (the yaw-rate feed-forward is then speed x curvature instead of a differentiated heading).
  /// The arc lies rho (1/cos(turn/2) - 1) inside the way point at most. On a finely sampled arc
  /// (h = half a segment) the fillets join into the arc itself.
  /// `p` is the projection on the active segment and s_m its along-track distance; the corner
  /// used is the one nearer to s_m, and the arc when the point lies between its tangent points.
  /// A corner whose fillet radius would be below min_radius_m (a hairpin: rho = h / tan(|turn|/2)
  /// shrinks to nothing as the turn nears 180 deg, and near so small an arc's centre its tangent
  /// direction is noise) is not rounded: there the tangent is tangent_heading_rad's linear blend,
  /// the cross-track error the segment's, and the curvature the blend's own, turn / (2 h).
  FilletProjection project_filleted(const SegmentProjection& p, double s_m, double x_m, double y_m,
                                    double blend_m, double min_radius_m = 0.0) const;

  /// Signed curvature [1/m] of the filleted path at along-track distance s_m of the polyline
  /// (1/rho within h of a way point, 0 elsewhere and beyond the ends; turn / (2 h) at a corner too
  /// sharp for min_radius_m, as project_filleted).
  double fillet_curvature_1_m(double s_m, double blend_m, double min_radius_m = 0.0) const;

  /// The distance from (x_m, y_m) to the nearest point of the whole polyline (not extended).
  PolylineDistance distance_to_path(double x_m, double y_m) const;

  /// Index of the segment containing along-track distance s_m (clamped to the path).
  std::size_t segment_at(double s_m) const;

 private:
  std::vector<Waypoint> wp_;
  std::vector<double> len_;      // per segment
  std::vector<double> cum_;      // per way point
  std::vector<double> heading_;  // per segment

  struct Corner {
    bool rounded = false;  // a fillet exists (interior way point, turn and h > 0)
    bool sharp = false;    // an interior corner with a turn, too sharp for min_radius_m
    double turn_rad = 0;   // heading change across the way point, (-pi, pi]
    double h_m = 0;        // distance of the tangent points from the way point
    double rho_m = 0;      // fillet radius
    double sign = 0;       // +1 left turn, -1 right turn
    Point2 centre;
  };
  // The corner of way point i for blend_m; i must be interior for a fillet.
  Corner corner(std::size_t i, double blend_m, double min_radius_m) const;
  // The way point whose corner is nearer to along-track s_m (may be an end point).
  std::size_t nearer_corner(double s_m) const;
};

/// Wraps an angle to (-pi, pi] [rad].
double wrap_angle_rad(double a_rad);

}  // namespace tp::guidance
