// tp::camera_sim — renders what the overhead camera sees: the soil bed with its fixed tags and
// the vehicle (a box, darker than the soil) with its tag on top, at a given true pose.
//
// Every output pixel's ray (RayMap: the lens distortion inverted exactly) is intersected with the
// scene. Tags are the family's real code bitmaps (tp::vision::tag_layout), anti-aliased by
// sharpening a bilinear lookup to the pixel's footprint, so edges land where the geometry says to
// a small fraction of a pixel. The static part (bed, fixed tags) is rendered once; a frame
// re-renders only the vehicle's window and applies the image effects.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/camera/camera_sim_params.hpp"
#include "sim/camera/ray_map.hpp"
#include "vision/calibration.hpp"
#include "vision/camera_pose.hpp"
#include "vision/tag_map.hpp"

namespace tp::camera_sim {

/// A tag's printed bitmap prepared for anti-aliased lookups in its plane frame (u right, v up).
class TagSampler {
 public:
  TagSampler(const std::string& family, int id, double size_m);
  /// Coverage of the printed square (alpha) and its brightness (0 black .. 1 white) at (u, v)
  /// [m] for a pixel footprint [m]; false (alpha 0) well outside the printed square.
  bool sample(double u_m, double v_m, double footprint_m, float* alpha, float* white) const;
  double half_extent_m() const { return half_extent_m_; }

 private:
  int n_ = 0;
  double cell_m_ = 0.0;
  double half_extent_m_ = 0.0;
  cv::Mat1f value_, mask_;
};

class BedRenderer {
 public:
  /// Validates `params` and `map` (throws tp::params::ParamError / tp::vision::VisionError).
  BedRenderer(const CameraSimParams& params, const tp::vision::TagMap& map);

  /// The 8-bit grey frame with the vehicle's mass centre at `vehicle` (world frame).
  /// Deterministic in (params.seed, frame_index).
  cv::Mat render(const tp::vision::Pose2& vehicle, std::uint64_t frame_index) const;
  /// The scene radiance before blur, lighting and noise (CV_32F, grey levels).
  cv::Mat render_radiance(const tp::vision::Pose2& vehicle) const;

  /// The true intrinsics and camera pose.
  const tp::vision::CameraCalibration& calibration() const { return calibration_; }
  const tp::vision::CameraPose& camera_pose() const { return pose_; }
  const CameraSimParams& params() const { return params_; }
  const tp::vision::TagMap& tag_map() const { return map_; }
  /// Pixel of a world point through the true camera, distortion included [px].
  cv::Point2d project(const cv::Point3d& world_m) const;

 private:
  float ground(double x_m, double y_m) const;
  void draw_vehicle(cv::Mat& img, const tp::vision::Pose2& vehicle) const;

  CameraSimParams params_;
  tp::vision::TagMap map_;
  tp::vision::CameraCalibration calibration_;
  tp::vision::CameraPose pose_;
  RayMap rays_;
  cv::Matx33d R_wc_;
  cv::Vec3d C_;
  cv::Mat1f texture_;  // soil, 4 mm texels over the bed and 1 m around it
  std::vector<std::pair<tp::vision::FixedTag, TagSampler>> fixed_;
  TagSampler vehicle_tag_;
  cv::Mat background_;  // CV_32F radiance of the static scene
};

}  // namespace tp::camera_sim
