#include "guidance/path.hpp"
#include "math/angle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tp::guidance {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require_finite(double a, double b, const char* what) {
  if (!std::isfinite(a) || !std::isfinite(b)) {
    throw std::invalid_argument(std::string("path: non-finite ") + what);
  }
}

}  // namespace

double wrap_angle_rad(double a_rad) {
  if (!std::isfinite(a_rad)) {
    throw std::invalid_argument("wrap_angle_rad: non-finite angle");
  }
  return tp::math::wrap_angle_rad(a_rad);
}

Path::Path(std::vector<Waypoint> waypoints) : wp_(std::move(waypoints)) {
  if (wp_.size() < 2) {
    throw MissionError("path: needs at least two way points");
  }
  cum_.push_back(0.0);
  for (std::size_t i = 0; i < wp_.size(); ++i) {
    if (!std::isfinite(wp_[i].x_m) || !std::isfinite(wp_[i].y_m) ||
        !std::isfinite(wp_[i].speed_m_s)) {
      throw MissionError("path: waypoint " + std::to_string(i) + ": not finite");
    }
    if (i == 0) {
      continue;
    }
    const double dx = wp_[i].x_m - wp_[i - 1].x_m;
    const double dy = wp_[i].y_m - wp_[i - 1].y_m;
    const double d = std::hypot(dx, dy);
    if (!(d >= 1e-6)) {
      throw MissionError("path: waypoint " + std::to_string(i) + ": zero-length segment");
    }
    len_.push_back(d);
    cum_.push_back(cum_.back() + d);
    heading_.push_back(std::atan2(dy, dx));
  }
}

SegmentProjection Path::project(std::size_t n, double x_m, double y_m) const {
  require_finite(x_m, y_m, "point");
  const Waypoint& a = wp_.at(n);
  const Waypoint& b = wp_.at(n + 1);
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  const double d2 = len_[n] * len_[n];
  SegmentProjection p;
  p.segment = n;
  p.u = ((x_m - a.x_m) * dx + (y_m - a.y_m) * dy) / d2;  // Eq. 7
  p.u_clamped = std::clamp(p.u, 0.0, 1.0);
  p.on_line = {a.x_m + p.u * dx, a.y_m + p.u * dy};  // Eq. 8-9
  p.on_segment = {a.x_m + p.u_clamped * dx, a.y_m + p.u_clamped * dy};
  p.speed_m_s = a.speed_m_s + p.u_clamped * (b.speed_m_s - a.speed_m_s);  // Eq. 10
  // z of (direction x (point - a)) / |direction|: positive when the point is to the left.
  p.cross_track_m = (dx * (y_m - a.y_m) - dy * (x_m - a.x_m)) / len_[n];
  return p;
}

double Path::along_track_m(const SegmentProjection& p) const {
  const std::size_t n = p.segment;
  const double lo = n == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
  const double hi = n + 1 == segment_count() ? std::numeric_limits<double>::infinity() : 1.0;
  return cum_.at(n) + std::clamp(p.u, lo, hi) * len_.at(n);
}

std::size_t Path::segment_at(double s_m) const {
  if (!std::isfinite(s_m)) {
    throw std::invalid_argument("path: non-finite along-track distance");
  }
  // First way point strictly beyond s; the segment starts one before it.
  const auto it = std::upper_bound(cum_.begin(), cum_.end(), s_m);
  const auto i = static_cast<std::size_t>(std::distance(cum_.begin(), it));
  return std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, segment_count() - 1);
}

Point2 Path::point_at(double s_m) const {
  const std::size_t n = segment_at(s_m);
  const double t = (s_m - cum_[n]) / len_[n];  // may be < 0 or > 1 only on the end segments
  const Waypoint& a = wp_[n];
  const Waypoint& b = wp_[n + 1];
  return {a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)};
}

std::size_t Path::nearer_corner(double s_m) const {
  const std::size_t n = segment_at(s_m);
  // Way point n (between segments n-1 and n) or n+1 (between n and n+1).
  return s_m - cum_[n] < cum_[n + 1] - s_m ? n : n + 1;
}

double Path::tangent_heading_rad(double s_m, double blend_m) const {
  if (!std::isfinite(blend_m) || blend_m < 0) {
    throw std::invalid_argument("path: blend_m must be finite and >= 0");
  }
  const std::size_t n = segment_at(s_m);
  const std::size_t i = nearer_corner(s_m);
  if (i == 0 || i + 1 >= wp_.size()) {
    return heading_[n];  // end points have no corner
  }
  const double h = std::min({blend_m / 2, len_[i - 1] / 2, len_[i] / 2});
  const double ds = s_m - cum_[i];
  if (h <= 0 || std::abs(ds) >= h) {
    return heading_[n];
  }
  const double turn = wrap_angle_rad(heading_[i] - heading_[i - 1]);
  return wrap_angle_rad(heading_[i - 1] + turn * (ds + h) / (2 * h));
}

Path::Corner Path::corner(std::size_t i, double blend_m, double min_radius_m) const {
  Corner c;
  if (i == 0 || i + 1 >= wp_.size()) {
    return c;
  }
  const double turn = wrap_angle_rad(heading_[i] - heading_[i - 1]);
  c.h_m = std::min({blend_m / 2, len_[i - 1] / 2, len_[i] / 2});
  // Below 1e-9 rad the radius is beyond any path's size: no corner. A reversal (|turn| = pi) has
  // no tangent arc; like a corner tighter than min_radius_m it is "sharp" (the linear blend).
  if (!(c.h_m > 0) || std::abs(turn) < 1e-9) {
    return c;
  }
  c.turn_rad = turn;
  c.sign = turn > 0 ? 1.0 : -1.0;
  c.rho_m = std::abs(turn) > kPi - 1e-6 ? 0.0 : c.h_m / std::tan(std::abs(turn) / 2);
  if (!(c.rho_m > 0) || c.rho_m < min_radius_m) {
    c.sharp = true;
    return c;
  }
  c.rounded = true;
  const double h0 = heading_[i - 1];
  const double tx = wp_[i].x_m - c.h_m * std::cos(h0);  // first tangent point
  const double ty = wp_[i].y_m - c.h_m * std::sin(h0);
  c.centre = {tx - c.sign * c.rho_m * std::sin(h0), ty + c.sign * c.rho_m * std::cos(h0)};
  return c;
}

FilletProjection Path::project_filleted(const SegmentProjection& p, double s_m, double x_m,
                                        double y_m, double blend_m, double min_radius_m) const {
  require_finite(x_m, y_m, "point");
  if (!std::isfinite(blend_m) || blend_m < 0 || !std::isfinite(min_radius_m)) {
    throw std::invalid_argument("path: blend_m must be finite and >= 0");
  }
  FilletProjection out;
  out.cross_track_m = p.cross_track_m;
  out.tangent_rad = heading_.at(p.segment);
  const std::size_t i = nearer_corner(s_m);
  const Corner c = corner(i, blend_m, min_radius_m);
  if (c.sharp) {
    out.tangent_rad = tangent_heading_rad(s_m, blend_m);
    out.curvature_1_m = fillet_curvature_1_m(s_m, blend_m, min_radius_m);
    return out;
  }
  if (!c.rounded) {
    return out;
  }
  // Between the tangent points: past the first along the incoming segment and short of the
  // second along the outgoing one.
  const double h0 = heading_[i - 1];
  const double h1 = heading_[i];
  const double along_in = (x_m - wp_[i].x_m) * std::cos(h0) + (y_m - wp_[i].y_m) * std::sin(h0);
  const double along_out = (x_m - wp_[i].x_m) * std::cos(h1) + (y_m - wp_[i].y_m) * std::sin(h1);
  if (along_in < -c.h_m || along_out > c.h_m) {
    return out;
  }
  const double rx = x_m - c.centre.x_m;
  const double ry = y_m - c.centre.y_m;
  const double d = std::hypot(rx, ry);
  if (!(d > 1e-9)) {
    return out;  // on the centre: every direction is as near; keep the segment's
  }
  out.on_arc = true;
  out.cross_track_m = c.sign * (c.rho_m - d);
  out.tangent_rad = wrap_angle_rad(std::atan2(ry, rx) + c.sign * kPi / 2);
  out.curvature_1_m = c.sign / c.rho_m;
  return out;
}

double Path::fillet_curvature_1_m(double s_m, double blend_m, double min_radius_m) const {
  if (!std::isfinite(s_m) || !std::isfinite(blend_m) || blend_m < 0 ||
      !std::isfinite(min_radius_m)) {
    throw std::invalid_argument("path: s_m and blend_m must be finite, blend_m >= 0");
  }
  const std::size_t i = nearer_corner(s_m);
  const Corner c = corner(i, blend_m, min_radius_m);
  if ((!c.rounded && !c.sharp) || std::abs(s_m - cum_[i]) >= c.h_m) {
    return 0.0;
  }
  // The linear blend turns the tangent by turn over 2 h of s: that is its curvature.
  return c.sharp ? c.turn_rad / (2 * c.h_m) : c.sign / c.rho_m;
}

PolylineDistance Path::distance_to_path(double x_m, double y_m) const {
  require_finite(x_m, y_m, "point");
  PolylineDistance best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < segment_count(); ++n) {
    const SegmentProjection p = project(n, x_m, y_m);
    const double d = std::hypot(x_m - p.on_segment.x_m, y_m - p.on_segment.y_m);
    if (d < best.distance_m) {
      best.distance_m = d;
      best.segment = n;
      best.along_track_m = cum_[n] + p.u_clamped * len_[n];
      best.nearest = p.on_segment;
    }
  }
  return best;
}

}  // namespace tp::guidance
