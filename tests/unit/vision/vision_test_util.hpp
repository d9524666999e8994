// Helpers shared by the vision tests: the deployed tag map and pose error measures.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <opencv2/calib3d.hpp>

#include "vision/camera_pose.hpp"
#include "vision/tag_map.hpp"
#include "vision/types.hpp"

namespace tp::vision::testing {

inline std::string source_path(const std::string& rel) {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return std::string(d ? d : ".") + "/" + rel;
}

/// deploy/config/vision/tag_map.yaml: the tests run on the map the system uses.
inline TagMap deployed_tag_map() {
  return load_tag_map(source_path("deploy/config/vision/tag_map.yaml"));
}

inline double position_error_m(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

inline double yaw_error_rad(const Pose2& a, const Pose2& b) {
  return std::abs(wrap_angle_rad(a.yaw_rad - b.yaw_rad));
}

inline double camera_position_error_m(const CameraPose& a, const CameraPose& b) {
  return cv::norm(a.position_world() - b.position_world());
}

/// Angle of the rotation between two camera orientations [rad].
inline double camera_angle_error_rad(const CameraPose& a, const CameraPose& b) {
  const cv::Matx33d d = a.rotation() * b.rotation().t();
  cv::Vec3d r;
  cv::Rodrigues(d, r);
  return cv::norm(r);
}

/// Normalised estimation error squared of a fix against the truth.
inline double nees(const Pose2& est, const cv::Matx33d& cov, const Pose2& truth) {
  const cv::Vec3d e(est.x_m - truth.x_m, est.y_m - truth.y_m,
                    wrap_angle_rad(est.yaw_rad - truth.yaw_rad));
  return (e.t() * cov.inv() * e)(0);
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace tp::vision::testing
