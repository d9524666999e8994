// tp::vision — parameters of the per-frame vision pipeline (VisionPipeline).
#pragma once

#include <string>

#include "params/params.hpp"
#include "vision/camera_pose.hpp"
#include "vision/detector.hpp"
#include "vision/vehicle_pose.hpp"

namespace tp::vision {

struct PipelineParams {
  DetectorParams detector;         ///< "<prefix>detector."
  CameraPoseParams camera_pose;    ///< "<prefix>camera_pose."
  VehiclePoseParams vehicle_pose;  ///< "<prefix>vehicle_pose."
  /// The camera is fixed: when too few fixed tags are seen (the vehicle hides them), keep using
  /// the last camera pose that passed its checks.
  bool reuse_camera_pose = true;
  /// A cached camera pose older than this many frames is not used; 0: no limit.
  int max_camera_pose_age_frames = 0;
  /// Detect only in a window around the vehicle tag's last position (a few milliseconds instead
  /// of the full-frame detector), with a full-frame detection (which also re-estimates the
  /// camera pose) every full_frame_period frames and whenever the window loses the tag.
  bool track_vehicle_window = false;
  int full_frame_period = 30;  ///< frames between full-frame detections when tracking
  /// The tracking window is the last tag's bounding box grown by this many tag sizes each side.
  double window_margin_tag_sizes = 1.0;
  /// Frames whose grey levels span less than this (sampled) are refused as blank (black frame,
  /// lens cap, dead sensor) [grey levels].
  double min_frame_contrast = 10.0;

  void declare(tp::params::Registry& r, const std::string& prefix = "vision.");
  /// Validates every part; throws tp::params::ParamError naming the contradiction.
  void validate() const;
};

}  // namespace tp::vision
