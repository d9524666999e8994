// tp::vision — the vehicle's planar pose from its tag, using the known level tag plane.
//
// A perspective-n-point fit of one small, nearly frontal square has two minima of almost equal
// error (the planar ambiguity; Schweighofer & Pinz, PAMI 2006; the "pose flips" AprilTag users
// report), and picking the wrong one tilts the tag by tens of degrees. The vehicle's tag is level
// at a known height z_m, so the pose has three unknowns, not six: each undistorted corner ray is
// intersected with the plane z = z_m and a 2-D rigid transform (Umeyama 1991, without scale) is
// fitted from the tag's known corner layout to the four plane points. That fit has a single
// closed-form minimum: it cannot flip.
//
// Covariance: the corner noise (at least corner_sigma_px, more when this fit's residual or the
// fixed-tag fit's residual in the same frame says so) is
// propagated through the undistortion, the ray-plane intersection and the fit, so it grows with
// distance and obliquity and shrinks with the tag's size in pixels; the camera pose covariance is
// propagated as well (it is common to every frame, a bias, and dominates a well-seen tag).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "params/params.hpp"
#include "vision/calibration.hpp"
#include "vision/camera_pose.hpp"
#include "vision/detector.hpp"
#include "vision/tag_map.hpp"
#include "vision/types.hpp"

namespace tp::vision {

struct VehiclePoseParams {
  /// Floor on the corner noise of a detection [px] (AprilTag's edge refinement reaches about
  /// 0.1-0.3 px on sharp tags).
  double corner_sigma_px = 0.25;
  double border_margin_px = 4.0;  ///< corners closer than this to the image edge: no fix [px]
  /// Largest relative difference between the tag's measured edge on the plane and its size.
  double max_scale_error = 0.06;
  double max_fit_residual_px = 1.5;  ///< RMS corner misfit of the rigid fit allowed [px]
  double bed_margin_m = 0.5;         ///< fixes farther than this outside the bed are refused [m]
  /// Unmodelled error added to the covariance: tag mounting survey, tilt of the vehicle top.
  double position_floor_std_m = 0.002;
  double yaw_floor_std_rad = 0.002;
  bool include_camera_pose_covariance = true;  ///< propagate the camera pose uncertainty

  void declare(tp::params::Registry& r, const std::string& prefix = "vision.vehicle_pose.");
  void validate() const;
};

/// A vehicle fix and how it was seen.
struct VehicleFix {
  Pose2 pose;                              ///< mass centre, world frame
  cv::Matx33d cov = cv::Matx33d::zeros();  ///< of (x_m, y_m, yaw_rad) [m^2, m rad, rad^2]
  Pose2 tag_pose;                          ///< tag centre and u-axis yaw, world frame
  double tag_size_px = 0.0;                ///< mean edge of the detected quad [px]
  double distance_m = 0.0;                 ///< camera centre to tag centre [m]
  double fit_residual_px = 0.0;            ///< RMS corner misfit of the rigid fit [px]
  double scale_ratio = 1.0;                ///< measured / known tag size on the plane
  double corner_sigma_px = 0.0;            ///< corner noise used for the covariance [px]
};

struct VehiclePoseResult {
  VisionStatus status = VisionStatus::kNoVehicleTag;
  std::string reason;
  VehicleFix fix;  ///< meaningful only when status is kOk
  bool ok() const { return status == VisionStatus::kOk; }
};

/// Vehicle pose from one detection of the vehicle tag seen from `camera`. Statuses: kOk,
/// kVehicleTagAtBorder, kVehicleTagInconsistent, kVehicleOutsideBed. The calibration must be
/// valid and match the frame.
VehiclePoseResult estimate_vehicle_pose(const Detection& detection, const CameraPose& camera,
                                        const CameraCalibration& calibration, const TagMap& map,
                                        const VehiclePoseParams& params);

/// The plane method alone: the level tag's centre and u-axis yaw (world frame) and the RMS misfit
/// [m] from the four undistorted corners (normalised coordinates, detector order) of a tag of
/// edge size_m at height z_m. Returns false when a ray misses the plane (parallel or behind).
bool tag_pose_on_plane(const std::array<cv::Point2d, 4>& normalized_corners,
                       const CameraPose& camera, double z_m, double size_m, Pose2* tag_pose,
                       double* residual_m, double* scale_ratio);

}  // namespace tp::vision
