#include "vision/pipeline_params.hpp"

#include <cmath>

namespace tp::vision {

void PipelineParams::declare(tp::params::Registry& r, const std::string& p) {
  detector.declare(r, p + "detector.");
  camera_pose.declare(r, p + "camera_pose.");
  vehicle_pose.declare(r, p + "vehicle_pose.");
  r.add(p + "reuse_camera_pose", &reuse_camera_pose,
        "keep the last good camera pose when too few fixed tags are seen (fixed camera)")
      .add(p + "max_camera_pose_age_frames", &max_camera_pose_age_frames, "frames", 0, 1000000000,
           "a cached camera pose older than this is not used (0: no limit)")
      .add(p + "track_vehicle_window", &track_vehicle_window,
           "detect in a window around the last vehicle tag between full-frame detections")
      .add(p + "full_frame_period", &full_frame_period, "frames", 1, 100000,
           "frames between full-frame detections when tracking")
      .add(p + "window_margin_tag_sizes", &window_margin_tag_sizes, "-", 0.2, 20.0,
           "tracking window: last tag box grown by this many tag sizes each side")
      .add(p + "min_frame_contrast", &min_frame_contrast, "grey levels", 0.0, 255.0,
           "frames whose sampled grey levels span less than this are refused as blank");
}

void PipelineParams::validate() const {
  detector.validate();
  camera_pose.validate();
  vehicle_pose.validate();
  using tp::params::require;
  require(max_camera_pose_age_frames >= 0,
          "vision: max_camera_pose_age_frames must be >= 0 (0: no limit)");
  require(!track_vehicle_window || reuse_camera_pose,
          "vision: track_vehicle_window needs reuse_camera_pose (windowed frames see no fixed "
          "tags)");
  require(!track_vehicle_window || max_camera_pose_age_frames == 0 ||
              max_camera_pose_age_frames >= full_frame_period,
          "vision: max_camera_pose_age_frames is shorter than full_frame_period: every windowed "
          "frame would find its camera pose too old");
  require(full_frame_period >= 1, "vision: full_frame_period must be at least 1");
  require(std::isfinite(window_margin_tag_sizes) && window_margin_tag_sizes > 0,
          "vision: window_margin_tag_sizes must be positive");
  require(std::isfinite(min_frame_contrast) && min_frame_contrast >= 0,
          "vision: min_frame_contrast must be >= 0");
}

}  // namespace tp::vision
