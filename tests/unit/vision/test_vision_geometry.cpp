// tp_vision without rendering: the tag map and the plane method on hand-computed geometry.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "vision/calibration.hpp"
#include "vision/tag_map.hpp"
#include "vision/vehicle_pose.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;
using tv::testing::kDeg;

namespace {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// A straight-down camera at C over the bed: camera x = world x, camera y = -world y.
tv::CameraPose nadir_camera(const cv::Vec3d& C) {
  tv::CameraPose p;
  const cv::Matx33d R(1, 0, 0, 0, -1, 0, 0, 0, -1);
  cv::Rodrigues(R, p.rvec);
  p.tvec = -(R * C);
  return p;
}

tv::CameraCalibration pinhole(double f) {
  tv::CameraCalibration c;
  c.width_px = 1280;
  c.height_px = 960;
  c.camera_matrix = cv::Matx33d(f, 0, 640, 0, f, 480, 0, 0, 1);
  c.distortion = {0, 0, 0, 0, 0};
  return c;
}

/// A detection of a level tag of edge size_m centred at (x, y, z) with u-axis yaw, seen by the
/// nadir camera with focal f (no distortion), principal point (640, 480).
tv::Detection nadir_detection(const cv::Vec3d& C, double f, double x, double y, double z,
                              double yaw, double size_m) {
  tv::Detection d;
  d.id = 0;
  const auto q = tv::tag_corners_local(size_m);
  for (int i = 0; i < 4; ++i) {
    const double wx = x + std::cos(yaw) * q[i].x - std::sin(yaw) * q[i].y;
    const double wy = y + std::sin(yaw) * q[i].x + std::cos(yaw) * q[i].y;
    d.corners_px[i] = {640 + f * (wx - C[0]) / (C[2] - z), 480 - f * (wy - C[1]) / (C[2] - z)};
  }
  return d;
}

}  // namespace

// --- the tag map
// -----------------------------------------------------------------------------------

TEST(TagMap, TheDeployedMapLoads) {
  const tv::TagMap m = tv::testing::deployed_tag_map();
  EXPECT_EQ(m.family, "tag36h11");
  EXPECT_EQ(m.fixed_tags.size(), 6u);
  EXPECT_DOUBLE_EQ(m.bed_length_m, 6.0);
  EXPECT_DOUBLE_EQ(m.bed_width_m, 3.7);
  EXPECT_EQ(m.vehicle_tag.id, 0);
  EXPECT_DOUBLE_EQ(m.vehicle_tag.z_m, 0.4);
  ASSERT_NE(m.find_fixed(3), nullptr);
  EXPECT_DOUBLE_EQ(m.find_fixed(3)->x_m, 5.7);
  EXPECT_EQ(m.find_fixed(0), nullptr);  // the vehicle's tag is not a fixed tag
}

TEST(TagMap, CornersFollowTheDetectorOrder) {
  tv::FixedTag t{1, 0.2, 2.0, 1.0, 0.0};
  auto c = t.corners_world();
  EXPECT_NEAR(c[0].x, 1.9, 1e-12);  // printed bottom-left
  EXPECT_NEAR(c[0].y, 0.9, 1e-12);
  EXPECT_NEAR(c[2].x, 2.1, 1e-12);  // printed top-right
  EXPECT_NEAR(c[2].y, 1.1, 1e-12);
  t.yaw_rad = M_PI / 2;  // printed right now points along +y
  c = t.corners_world();
  EXPECT_NEAR(c[0].x, 2.1, 1e-12);
  EXPECT_NEAR(c[0].y, 0.9, 1e-12);
  EXPECT_NEAR(c[1].x, 2.1, 1e-12);
  EXPECT_NEAR(c[1].y, 1.1, 1e-12);
}

TEST(TagMap, VehicleOffsetsRoundTrip) {
  tv::VehicleTag tag;
  tag.offset_x_m = 0.2;
  tag.offset_y_m = 0.1;
  tag.yaw_offset_rad = 0.5;
  const tv::Pose2 v{2.0, 1.0, M_PI / 2};
  const tv::Pose2 t = tv::tag_pose_from_vehicle(tag, v);
  // Body x points along world +y: the offset (0.2, 0.1) lands at (-0.1, +0.2).
  EXPECT_NEAR(t.x_m, 1.9, 1e-12);
  EXPECT_NEAR(t.y_m, 1.2, 1e-12);
  EXPECT_NEAR(t.yaw_rad, M_PI / 2 + 0.5, 1e-12);
  const tv::Pose2 back = tv::vehicle_pose_from_tag(tag, t);
  EXPECT_NEAR(back.x_m, 2.0, 1e-12);
  EXPECT_NEAR(back.y_m, 1.0, 1e-12);
  EXPECT_NEAR(back.yaw_rad, M_PI / 2, 1e-12);
}

TEST(TagMap, BadMapsSayWhatIsWrong) {
  const std::string veh = "vehicle_tag: {id: 0, size_m: 0.3, z_m: 0.4}\n";
  const auto parse = [](const std::string& text) {
    return error_of([&] { tv::parse_tag_map(YAML::Load(text), "map.yaml"); });
  };
  EXPECT_EQ(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: 1, y_m: 1}\n" + veh), "");
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: 1, y_m: 1}\n"
                  "  - {id: 1, size_m: 0.3, x_m: 3, y_m: 1}\n" +
                  veh)
                .find("tag id 1 is used twice"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 0, size_m: 0.3, x_m: 1, y_m: 1}\n" + veh)
                .find("tag id 0 is used twice"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: 1, y_m: 1, z_m: 0}\n" + veh)
                .find("unknown key 'z_m'"),
            std::string::npos);
  EXPECT_NE(parse("family: tag16h5\nfixed_tags:\n  - {id: 31, size_m: 0.3, x_m: 1, y_m: 1}\n" + veh)
                .find("not in tag16h5"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: 1, y_m: 1}\n"
                  "  - {id: 2, size_m: 0.3, x_m: 1.2, y_m: 1}\n" +
                  veh)
                .find("overlap"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: -0.3, x_m: 1, y_m: 1}\n" + veh).find("size_m"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags: []\n" + veh).find("no fixed tags"), std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: 1, y_m: 1}\n")
                .find("missing key 'vehicle_tag'"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: 9, y_m: 1}\n" + veh)
                .find("outside the bed"),
            std::string::npos);
  EXPECT_NE(parse("fixed_tags:\n  - {id: 1, size_m: 0.3, x_m: one, y_m: 1}\n" + veh)
                .find("'x_m' has the wrong type"),
            std::string::npos);
  EXPECT_NE(error_of([] { tv::load_tag_map("/nonexistent/map.yaml"); }).find("cannot read"),
            std::string::npos);
}

// --- the plane method on hand-computed geometry
// ----------------------------------------------------

TEST(PlaneMethod, ExactCornersGiveTheExactPose) {
  const cv::Vec3d C(3.0, 2.0, 5.0);
  const tv::CameraPose cam = nadir_camera(C);
  const double f = 1000.0;
  const tv::Detection d = nadir_detection(C, f, 3.5, 1.5, 1.0, 0.3, 0.2);
  std::array<cv::Point2d, 4> n;
  for (int i = 0; i < 4; ++i) n[i] = {(d.corners_px[i].x - 640) / f, (d.corners_px[i].y - 480) / f};
  tv::Pose2 tag;
  double resid = -1, scale = -1;
  ASSERT_TRUE(tv::tag_pose_on_plane(n, cam, 1.0, 0.2, &tag, &resid, &scale));
  EXPECT_NEAR(tag.x_m, 3.5, 1e-12);
  EXPECT_NEAR(tag.y_m, 1.5, 1e-12);
  EXPECT_NEAR(tag.yaw_rad, 0.3, 1e-12);
  EXPECT_NEAR(resid, 0.0, 1e-12);
  EXPECT_NEAR(scale, 1.0, 1e-12);
  // The same rays on a plane assumed 0.5 m too low: every point moves out from the nadir by
  // (5 - 0.5) / (5 - 1) = 1.125, the tag grows by that, its yaw does not change.
  ASSERT_TRUE(tv::tag_pose_on_plane(n, cam, 0.5, 0.2, &tag, &resid, &scale));
  EXPECT_NEAR(scale, 1.125, 1e-12);
  EXPECT_NEAR(tag.x_m, 3.0 + 0.5 * 1.125, 1e-12);
  EXPECT_NEAR(tag.y_m, 2.0 - 0.5 * 1.125, 1e-12);
  EXPECT_NEAR(tag.yaw_rad, 0.3, 1e-12);
}

TEST(PlaneMethod, CovarianceIsThePropagatedCornerNoise) {
  // Straight down from 4 m above a 0.2 m tag, f = 1000 px, corner noise 0.5 px: each corner on
  // the plane has sigma 0.5 * 4 / 1000 = 2 mm per axis; the centre (mean of 4) 1 mm; the yaw
  // sigma^2 / sum|q|^2 = 0.002^2 / (8 * 0.1^2) -> 7.07 mrad.
  const cv::Vec3d C(3.0, 2.0, 5.0);
  tv::TagMap map;
  map.fixed_tags = {{1, 0.3, 0.3, 0.3, 0.0}};
  map.vehicle_tag = {0, 0.2, 1.0, 0.0, 0.0, 0.0};
  tv::VehiclePoseParams p;
  p.corner_sigma_px = 0.5;
  p.position_floor_std_m = 0.0;
  p.yaw_floor_std_rad = 0.0;
  const tv::Detection d = nadir_detection(C, 1000.0, 3.5, 1.5, 1.0, 0.3, 0.2);
  const auto r = tv::estimate_vehicle_pose(d, nadir_camera(C), pinhole(1000.0), map, p);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.fix.pose.x_m, 3.5, 1e-9);
  EXPECT_NEAR(r.fix.pose.y_m, 1.5, 1e-9);
  EXPECT_NEAR(r.fix.pose.yaw_rad, 0.3, 1e-9);
  EXPECT_NEAR(std::sqrt(r.fix.cov(0, 0)), 0.001, 1e-6);
  EXPECT_NEAR(std::sqrt(r.fix.cov(1, 1)), 0.001, 1e-6);
  EXPECT_NEAR(std::sqrt(r.fix.cov(2, 2)), 0.002 / std::sqrt(0.08), 1e-6);
  EXPECT_NEAR(r.fix.cov(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(r.fix.cov(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(r.fix.tag_size_px, 50.0, 1e-6);  // 0.2 m at 4 m with f = 1000
  EXPECT_NEAR(r.fix.distance_m, std::sqrt(0.25 + 0.25 + 16.0), 1e-9);
  // Twice as far (camera 8 m above the tag): twice the position sigma, and the tag is half the
  // pixels, so twice the yaw sigma.
  const cv::Vec3d C2(3.0, 2.0, 9.0);
  const auto far = tv::estimate_vehicle_pose(nadir_detection(C2, 1000.0, 3.5, 1.5, 1.0, 0.3, 0.2),
                                             nadir_camera(C2), pinhole(1000.0), map, p);
  ASSERT_TRUE(far.ok()) << far.reason;
  EXPECT_NEAR(std::sqrt(far.fix.cov(0, 0)), 0.002, 1e-6);
  EXPECT_NEAR(std::sqrt(far.fix.cov(2, 2)), 2 * 0.002 / std::sqrt(0.08), 1e-6);
  // The camera pose uncertainty adds: 1 mm of camera x uncertainty moves the fix by 1 mm.
  tv::CameraPose uncertain = nadir_camera(C);
  uncertain.cov(3, 3) = 1e-6;  // tvec x = -C x for this orientation
  const auto with_cam = tv::estimate_vehicle_pose(d, uncertain, pinhole(1000.0), map, p);
  ASSERT_TRUE(with_cam.ok());
  EXPECT_NEAR(with_cam.fix.cov(0, 0), 1e-6 + 1e-6, 1e-9);
}

TEST(PlaneMethod, AMirroredQuadIsNotFittedAsAPose) {
  // A rotation cannot turn a mirror image into the known square: the best rigid fit shrinks it
  // to nothing, and the size check refuses it.
  const cv::Vec3d C(3.0, 2.0, 5.0);
  tv::TagMap map;
  map.fixed_tags = {{1, 0.3, 0.3, 0.3, 0.0}};
  map.vehicle_tag = {0, 0.2, 1.0, 0.0, 0.0, 0.0};
  tv::Detection d = nadir_detection(C, 1000.0, 3.5, 1.5, 1.0, 0.3, 0.2);
  std::swap(d.corners_px[1], d.corners_px[3]);
  const auto r = tv::estimate_vehicle_pose(d, nadir_camera(C), pinhole(1000.0), map, {});
  EXPECT_EQ(r.status, tv::VisionStatus::kVehicleTagInconsistent);
  EXPECT_NE(r.reason.find("but is 0.2 m"), std::string::npos) << r.reason;
}

TEST(PlaneMethod, ATagOfTheWrongSizeIsRefused) {
  // What the detector saw is 0.25 m on the plane but the map says 0.2 m: a false detection or
  // a wrong height, not a pose.
  const cv::Vec3d C(3.0, 2.0, 5.0);
  tv::TagMap map;
  map.fixed_tags = {{1, 0.3, 0.3, 0.3, 0.0}};
  map.vehicle_tag = {0, 0.2, 1.0, 0.0, 0.0, 0.0};
  const tv::Detection d = nadir_detection(C, 1000.0, 3.5, 1.5, 1.0, 0.3, 0.25);
  const auto r = tv::estimate_vehicle_pose(d, nadir_camera(C), pinhole(1000.0), map, {});
  EXPECT_EQ(r.status, tv::VisionStatus::kVehicleTagInconsistent);
  EXPECT_NE(r.reason.find("measures 0.25 m"), std::string::npos) << r.reason;
}

TEST(PlaneMethod, FixesOffTheBedAndAtTheBorderAreRefused) {
  const cv::Vec3d C(3.0, 2.0, 5.0);
  tv::TagMap map;
  map.fixed_tags = {{1, 0.3, 0.3, 0.3, 0.0}};
  map.vehicle_tag = {0, 0.2, 1.0, 0.0, 0.0, 0.0};
  // 7.0 m is 1 m past the bed's end (margin 0.5 m); a short focal length keeps it in view.
  const auto off2 = tv::estimate_vehicle_pose(nadir_detection(C, 150.0, 7.0, 1.5, 1.0, 0.0, 0.2),
                                              nadir_camera(C), pinhole(150.0), map, {});
  EXPECT_EQ(off2.status, tv::VisionStatus::kVehicleOutsideBed) << off2.reason;
  // A corner 2 px from the left edge.
  tv::Detection d = nadir_detection(C, 1000.0, 3.5, 1.5, 1.0, 0.0, 0.2);
  const double shift = d.corners_px[0].x - 2.0;
  for (auto& c : d.corners_px) c.x -= shift;
  const auto at_border = tv::estimate_vehicle_pose(d, nadir_camera(C), pinhole(1000.0), map, {});
  EXPECT_EQ(at_border.status, tv::VisionStatus::kVehicleTagAtBorder);
  EXPECT_NE(at_border.reason.find("within 4 px of the image border"), std::string::npos);
}

TEST(Types, WrapAndStatusNames) {
  EXPECT_NEAR(tv::wrap_angle_rad(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(tv::wrap_angle_rad(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(tv::wrap_angle_rad(M_PI), M_PI);
  EXPECT_NEAR(tv::wrap_angle_rad(10 * kDeg), 10 * kDeg, 1e-15);
  EXPECT_STREQ(tv::to_string(tv::VisionStatus::kNoVehicleTag), "no_vehicle_tag");
  EXPECT_STREQ(tv::to_string(tv::VisionStatus::kBadCameraPose), "bad_camera_pose");
}
