// tp::vision — the tag map: fixed AprilTags at surveyed places on the bed (they define the world
// frame) and the tag on the vehicle's top.
//
// A tag lies flat, printed face up. Its own plane frame has u along the printed tag's right and v
// along its up (the printed image's top), so looking down on it u, v, z form a right-handed
// frame like x, y, z. A tag's yaw is the world angle of its u axis; size_m is the edge of the
// black border (the square the detector finds), not of the white margin around it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/types.hpp"

namespace YAML {
class Node;
}

namespace tp::vision {

/// A tag fixed on the bed plane z = 0.
struct FixedTag {
  int id = -1;
  double size_m = 0.3;
  double x_m = 0.0;  ///< centre, world frame [m]
  double y_m = 0.0;
  double yaw_rad = 0.0;  ///< world angle of the tag's u axis [rad]

  /// Corners in the world frame [m] in the detector's order (see tag_corners_local).
  std::array<cv::Point3d, 4> corners_world() const;
};

/// The tag on the vehicle's top, level, at a known height.
struct VehicleTag {
  int id = 0;
  double size_m = 0.3;
  double z_m = 0.4;  ///< height of the tag plane above the bed plane z = 0 [m]
  /// Tag centre relative to the vehicle mass centre, body frame (x forward, y left) [m].
  double offset_x_m = 0.0;
  double offset_y_m = 0.0;
  double yaw_offset_rad = 0.0;  ///< angle of the tag's u axis from body x [rad]
};

struct TagMap {
  std::string family = "tag36h11";
  double bed_length_m = 6.0;  ///< along world x [m]
  double bed_width_m = 3.7;   ///< along world y [m]
  std::vector<FixedTag> fixed_tags;
  VehicleTag vehicle_tag;

  /// Throws VisionError naming the fault: unknown family, ids outside the family or repeated,
  /// non-positive or non-finite sizes, overlapping fixed tags, no fixed tags, a tag far off the
  /// bed.
  void validate() const;
  /// The fixed tag with `id`, or nullptr.
  const FixedTag* find_fixed(int id) const;
};

/// Parses a tag map from YAML (keys: family, bed {length_m, width_m}, fixed_tags [ {id, size_m,
/// x_m, y_m, yaw_rad} ], vehicle_tag {id, size_m, z_m, offset_x_m, offset_y_m, yaw_offset_rad})
/// and validates it. Unknown keys are errors. `where` names the source in messages.
TagMap parse_tag_map(const YAML::Node& root, const std::string& where);
/// Same, from a file.
TagMap load_tag_map(const std::string& path);

/// Corners of a square tag of edge size_m in its plane frame (u right, v up) [m], in AprilTag's
/// order: (-h,-h), (h,-h), (h,h), (-h,h) with h = size_m / 2.
std::array<cv::Point2d, 4> tag_corners_local(double size_m);

/// Where the vehicle tag is (centre x, y [m] and yaw of its u axis [rad], world frame) when the
/// vehicle's mass centre is at `vehicle`.
Pose2 tag_pose_from_vehicle(const VehicleTag& tag, const Pose2& vehicle);
/// Inverse of tag_pose_from_vehicle: the vehicle pose whose tag is at `tag_pose`.
Pose2 vehicle_pose_from_tag(const VehicleTag& tag, const Pose2& tag_pose);

}  // namespace tp::vision
