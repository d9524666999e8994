// tp::camera_sim — the viewing ray of every pixel of a distorting pinhole camera.
//
// Rendering goes from the (distorted) output pixel to the scene, so the distortion model has to
// be inverted per pixel; it is done once per camera by Newton's method on OpenCV's model
// (k1 k2 p1 p2 k3), exact to 1e-12 in normalised coordinates, so that the renderer and OpenCV's
// projectPoints agree to far below a pixel.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/calibration.hpp"

namespace tp::camera_sim {

/// Forward distortion of normalised coordinates (OpenCV's model, up to five coefficients).
cv::Point2d distort_normalized(const cv::Point2d& undistorted, const std::vector<double>& dist);

/// Inverse of distort_normalized by Newton's method; false if it does not converge.
bool undistort_normalized(const cv::Point2d& distorted, const std::vector<double>& dist,
                          cv::Point2d* undistorted);

class RayMap {
 public:
  /// Throws tp::vision::VisionError for more than five distortion coefficients or a distortion
  /// that cannot be inverted inside the image.
  explicit RayMap(const tp::vision::CameraCalibration& calibration);

  int width() const { return width_; }
  int height() const { return height_; }
  /// Undistorted normalised coordinates (x/z, y/z, camera frame) of the centre of pixel (u, v).
  const cv::Vec2f& at(int u, int v) const { return rays_[std::size_t(v) * width_ + u]; }
  /// Mean focal length [px], for pixel footprints.
  double focal_px() const { return focal_px_; }

 private:
  int width_ = 0, height_ = 0;
  double focal_px_ = 1.0;
  std::vector<cv::Vec2f> rays_;
};

}  // namespace tp::camera_sim
