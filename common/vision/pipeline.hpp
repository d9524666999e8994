// tp::vision — one camera frame in, one vehicle fix (or a clear reason for none) out.
//
//   frame -> grey -> AprilTag detection -> camera pose from the fixed tags (re-estimated whenever
//   enough are seen, else the last good one: the camera is fixed) -> vehicle pose on the level
//   tag plane -> fix + covariance, with the time each stage took.
//
// Never a wrong fix: every failure (blank or malformed frame, calibration for another frame size,
// no or too few fixed tags, a camera pose that does not reproject, no vehicle tag, a tag cut by
// the border or inconsistent with its known size and level plane, a fix off the bed) comes back
// as a status and a sentence, with no pose.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/calibration.hpp"
#include "vision/camera_pose.hpp"
#include "vision/detector.hpp"
#include "vision/pipeline_params.hpp"
#include "vision/tag_map.hpp"
#include "vision/types.hpp"
#include "vision/vehicle_pose.hpp"

namespace tp::vision {

/// Wall time of each stage of one frame [ms] (steady clock; for benchmarks and health only,
/// nothing the pipeline computes depends on it).
struct StageTimes {
  double gray_ms = 0.0;          ///< colour conversion and frame checks
  double detect_ms = 0.0;        ///< AprilTag detector
  double camera_pose_ms = 0.0;   ///< fixed-tag PnP (0 when the cached pose is used)
  double vehicle_pose_ms = 0.0;  ///< plane fit and covariance
  double total_ms = 0.0;         ///< the whole process() call
};

enum class CameraPoseSource { kNone, kFresh, kCached };

struct FrameResult {
  VisionStatus status = VisionStatus::kBadFrame;
  std::string reason;  ///< empty when ok
  bool ok() const { return status == VisionStatus::kOk; }

  VehicleFix fix;  ///< pose (world frame) and covariance; meaningful only when ok()

  CameraPose camera_pose;  ///< the camera pose used (valid unless camera_pose_source is kNone)
  CameraPoseSource camera_pose_source = CameraPoseSource::kNone;
  int camera_pose_age_frames = 0;           ///< frames since that pose was estimated
  std::vector<int> rejected_fixed_tag_ids;  ///< fixed tags left out of the camera pose
  std::vector<Detection> detections;        ///< every accepted detection of this frame
  bool windowed = false;                    ///< detection ran only in the tracking window
  cv::Rect detect_region;                   ///< where the detector ran [px]
  std::uint64_t frame_index = 0;            ///< 1 for the first frame processed
  StageTimes times;
};

class VisionPipeline {
 public:
  /// Validates everything (throws tp::params::ParamError or VisionError with the reason),
  /// including that the tag map and the detector use the same family.
  VisionPipeline(const PipelineParams& params, TagMap map, CameraCalibration calibration);

  /// Processes one frame: 8-bit grey, BGR or BGRA, of the calibration's size. Never throws for a
  /// bad frame: the result says why there is no fix.
  FrameResult process(const cv::Mat& frame);

  /// Forgets the cached camera pose and the tracking window (e.g. after the camera was moved).
  void reset();

  bool has_camera_pose() const { return camera_.has_value(); }
  const PipelineParams& params() const { return params_; }
  const TagMap& tag_map() const { return map_; }
  const CameraCalibration& calibration() const { return calibration_; }

 private:
  bool cached_pose_usable() const;
  bool camera_step(FrameResult* r);
  void vehicle_step(FrameResult* r);

  PipelineParams params_;
  TagMap map_;
  CameraCalibration calibration_;
  TagDetector detector_;
  std::optional<CameraPose> camera_;
  int camera_age_frames_ = 0;
  std::optional<cv::Rect> window_;  // where to look for the vehicle tag next
  int frames_since_full_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace tp::vision
