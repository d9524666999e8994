#include "sim/camera/ray_map.hpp"

#include <atomic>
#include <cmath>

#include <opencv2/core/utility.hpp>

#include "vision/types.hpp"

namespace tp::camera_sim {

namespace {

struct Coeffs {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

Coeffs coeffs(const std::vector<double>& d) {
  Coeffs c;
  if (d.size() > 5) {
    throw tp::vision::VisionError("the renderer supports at most 5 distortion coefficients");
  }
  if (d.size() > 0) {
    c.k1 = d[0];
  }
  if (d.size() > 1) {
    c.k2 = d[1];
  }
  if (d.size() > 2) {
    c.p1 = d[2];
  }
  if (d.size() > 3) {
    c.p2 = d[3];
  }
  if (d.size() > 4) {
    c.k3 = d[4];
  }
  return c;
}

cv::Point2d distort(const cv::Point2d& p, const Coeffs& c, cv::Matx22d* J) {
  const double x = p.x, y = p.y;
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double drad_dr2 = c.k1 + r2 * (2 * c.k2 + 3 * c.k3 * r2);
  const cv::Point2d out(x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x),
                        y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y);
  if (J) {
    const double drx = 2 * x * drad_dr2, dry = 2 * y * drad_dr2;
    *J = cv::Matx22d(radial + x * drx + 2 * c.p1 * y + 6 * c.p2 * x,
                     x * dry + 2 * c.p1 * x + 2 * c.p2 * y, y * drx + 2 * c.p1 * x + 2 * c.p2 * y,
                     radial + y * dry + 6 * c.p1 * y + 2 * c.p2 * x);
  }
  return out;
}

bool invert(const cv::Point2d& target, const Coeffs& c, cv::Point2d guess, cv::Point2d* out) {
  cv::Point2d p = guess;
  double err2 = 1e300;
  for (int it = 0; it < 30; ++it) {
    cv::Matx22d J;
    const cv::Point2d e = distort(p, c, &J) - target;
    err2 = e.dot(e);
    if (err2 < 1e-26) {
      break;
    }
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (!(std::abs(det) > 1e-12)) {
      return false;
    }
    p.x -= (J(1, 1) * e.x - J(0, 1) * e.y) / det;
    p.y -= (-J(1, 0) * e.x + J(0, 0) * e.y) / det;
  }
  *out = p;
  // The last step was taken from a point within sqrt(err2) of the solution; Newton converges
  // quadratically, so the result is far closer still.
  return std::isfinite(p.x) && std::isfinite(p.y) && err2 < 1e-16;
}

}  // namespace

cv::Point2d distort_normalized(const cv::Point2d& p, const std::vector<double>& dist) {
  return distort(p, coeffs(dist), nullptr);
}

bool undistort_normalized(const cv::Point2d& d, const std::vector<double>& dist, cv::Point2d* out) {
  return invert(d, coeffs(dist), d, out);
}

RayMap::RayMap(const tp::vision::CameraCalibration& cal)
    : width_(cal.width_px), height_(cal.height_px) {
  cal.validate();
  const Coeffs c = coeffs(cal.distortion);
  focal_px_ = 0.5 * (cal.fx() + cal.fy());
  rays_.resize(std::size_t(width_) * height_);
  std::atomic<bool> ok{true};
  cv::parallel_for_(cv::Range(0, height_), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      // Start each pixel's Newton iteration from its left neighbour's answer: two steps suffice.
      cv::Point2d prev((0 - cal.cx()) / cal.fx(), (v - cal.cy()) / cal.fy());
      for (int u = 0; u < width_; ++u) {
        const cv::Point2d d((u - cal.cx()) / cal.fx(), (v - cal.cy()) / cal.fy());
        cv::Point2d p;
        if (!invert(d, c, prev, &p)) {
          ok = false;
          return;
        }
        prev = p;
        rays_[std::size_t(v) * width_ + u] = cv::Vec2f(float(p.x), float(p.y));
      }
    }
  });
  if (!ok) {
    throw tp::vision::VisionError("lens distortion does not invert inside the image");
  }
}

}  // namespace tp::camera_sim
