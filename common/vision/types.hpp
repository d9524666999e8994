// tp::vision — the small types shared by the vision library: errors, poses and health.
//
// Frames (CONVENTIONS): world x along the bed's 6.0 m length, y across its 3.7 m width, z up,
// origin at a bed corner; yaw counter-clockwise from world +x, wrapped to (-pi, pi]. Image pixels
// follow OpenCV: x right, y down, the centre of the top-left pixel is (0, 0).
#pragma once

#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace tp::vision {

/// Bad input to the vision library (frame, calibration, tag map, settings); the message says why.
struct VisionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Why a frame gave no vehicle fix. Retired values are never reused.
enum class VisionStatus {
  kOk = 0,
  kBadFrame = 1,                ///< empty, wrong type or too small
  kBadCalibration = 2,          ///< calibration does not match the frame
  kNoFixedTags = 3,             ///< no fixed tag seen and no usable camera pose cached
  kTooFewFixedTags = 4,         ///< fewer fixed tags than needed and no usable cached pose
  kBadCameraPose = 5,           ///< fixed-tag reprojection error too large (calibration/map wrong)
  kNoVehicleTag = 6,            ///< vehicle tag not detected
  kVehicleTagAtBorder = 7,      ///< vehicle tag corners touch the image border
  kVehicleTagDuplicate = 8,     ///< more than one detection carries the vehicle tag id
  kVehicleTagInconsistent = 9,  ///< the tag seen on the level plane is not the known square
  kVehicleOutsideBed = 10,      ///< the fix lies outside the bed by more than the margin
};

/// Stable lower-case name of a status ("ok", "no_vehicle_tag", ...).
const char* to_string(VisionStatus s);

/// A planar pose in the world frame: mass-centre position [m] and yaw [rad] in (-pi, pi].
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// Angle wrapped to (-pi, pi] [rad]; the input must be finite.
double wrap_angle_rad(double a_rad);

}  // namespace tp::vision
