// tp::vision — the overhead camera's pose from the fixed tags on the bed.
//
// Every corner of every visible fixed tag is a known world point on z = 0; one perspective-n-point
// fit over all of them (IPPE for a planar target, Collins & Bartoli 2014, then Levenberg-Marquardt)
// gives the camera pose. With several tags spread over the bed the planar two-fold ambiguity of
// a single tag does not arise. The reprojection error checks the calibration and the map: a wrong
// focal length, distortion or a moved tag shows up as pixels of error.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "params/params.hpp"
#include "vision/calibration.hpp"
#include "vision/detector.hpp"
#include "vision/tag_map.hpp"
#include "vision/types.hpp"

namespace tp::vision {

struct CameraPoseParams {
  int min_fixed_tags = 2;  ///< fewer visible fixed tags give no fresh camera pose
  /// RMS reprojection error over all fixed-tag corners above which the pose is rejected [px].
  /// Rendered frames give 0.1-0.25 px (0.5 with heavy blur and noise); a focal length off by
  /// 7 % or more, or a wrong distortion, gives more than 0.6.
  double max_rms_reprojection_px = 0.6;
  double max_point_reprojection_px = 2.0;  ///< worst single corner allowed [px]
  /// When the fit fails the limits, retry without each tag in turn (a tag knocked out of place,
  /// or a false detection of a fixed id) and keep the best fit that passes.
  bool drop_worst_tag = true;
  /// Floor on the corner noise used for the pose covariance [px]: the fit's own residual
  /// underestimates it when only a few tags are seen.
  double min_corner_sigma_px = 0.2;

  void declare(tp::params::Registry& r, const std::string& prefix = "vision.camera_pose.");
  void validate() const;
};

/// The camera's pose: x_camera = R(rvec) x_world + tvec (OpenCV convention, metres, radians).
struct CameraPose {
  cv::Vec3d rvec;
  cv::Vec3d tvec;
  cv::Matx66d cov = cv::Matx66d::zeros();  ///< covariance of (rvec, tvec) [rad^2, m^2]
  double rms_reprojection_px = 0.0;
  double max_reprojection_px = 0.0;
  /// Per-axis corner noise the fit's residual implies (RMS over the 2N - 6 degrees of freedom)
  /// [px]: the same detector on the same frame measures the vehicle tag's corners.
  double corner_sigma_px = 0.0;
  std::vector<int> tag_ids;  ///< fixed tags the fit used

  cv::Matx33d rotation() const;      ///< R: world to camera
  cv::Vec3d position_world() const;  ///< camera centre, world frame [m]
  /// Angle between the optical axis and straight down [rad].
  double tilt_rad() const;
};

struct CameraPoseResult {
  VisionStatus status = VisionStatus::kNoFixedTags;
  std::string reason;
  CameraPose pose;                    ///< meaningful only when status is kOk
  std::vector<int> rejected_tag_ids;  ///< tags dropped to pass the limits, or seen twice
  bool ok() const { return status == VisionStatus::kOk; }
};

/// Camera pose from the detections of fixed tags (detections of other ids are ignored; an id
/// seen twice is not used). Statuses: kOk, kNoFixedTags, kTooFewFixedTags, kBadCameraPose.
/// `calibration` must be valid and match the frame the detections came from.
CameraPoseResult estimate_camera_pose(const std::vector<Detection>& detections, const TagMap& map,
                                      const CameraCalibration& calibration,
                                      const CameraPoseParams& params);

}  // namespace tp::vision
