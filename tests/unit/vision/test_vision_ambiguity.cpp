// The planar pose ambiguity. A perspective-n-point fit of the vehicle tag alone (IPPE_SQUARE,
// the best of its two solutions, as apriltag_pose and most AprilTag users do) tilts a small,
// nearly frontal tag by 10-20 degrees in many frames: its two minima are almost equally good and
// the noise picks. The plane method cannot: the tag is level by construction and its yaw and
// position stay within a degree and a few millimetres in every one of the same frames.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include <opencv2/calib3d.hpp>

#include "sim/camera/bed_renderer.hpp"
#include "vision/pipeline.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;
using tv::testing::kDeg;

namespace {

struct PnpTag {
  double tilt_rad;  // angle of the tag's normal from vertical
  double yaw_rad;   // world yaw of its u axis
};

/// The tag alone by IPPE_SQUARE through the true camera: AprilTag's own tag frame (x right, y
/// down the printed tag, z into it) has its corners in exactly the order IPPE_SQUARE wants.
PnpTag pnp_alone(const tv::Detection& d, double size_m, const tv::CameraCalibration& cal,
                 const tv::CameraPose& camera) {
  std::vector<cv::Point3d> obj;
  for (const auto& c : tv::tag_corners_local(size_m)) obj.emplace_back(c.x, -c.y, 0.0);
  const std::vector<cv::Point2d> img(d.corners_px.begin(), d.corners_px.end());
  std::vector<cv::Mat> rvecs, tvecs;
  cv::solvePnPGeneric(obj, img, cal.camera_matrix, cal.distortion, rvecs, tvecs, false,
                      cv::SOLVEPNP_IPPE_SQUARE);
  cv::Matx33d R_tag;
  cv::Rodrigues(rvecs.at(0), R_tag);
  const cv::Matx33d R = camera.rotation().t() * R_tag;  // tag frame to world
  // The tag's z points into it, so level means z = -world z.
  return {std::acos(std::min(1.0, -R(2, 2))), std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace

TEST(Ambiguity, ASmallFrontalTagFlipsUnderPnpButNotOnThePlane) {
  // A 0.15 m vehicle tag under the camera at 640x480: about 16 px across.
  tv::TagMap map = tv::testing::deployed_tag_map();
  map.vehicle_tag.size_m = 0.15;
  cs::CameraSimParams p = cs::CameraSimParams{}.at_resolution(640, 480);
  p.noise_std = 4.0;
  const cs::BedRenderer renderer(p, map);
  tv::VisionPipeline pipeline(tv::PipelineParams{}, map, renderer.calibration());
  int seen = 0, flipped = 0;
  double worst_plane_yaw = 0, worst_plane_m = 0, worst_tilt = 0;
  for (int k = 0; k < 40; ++k) {
    const tv::Pose2 truth{3.0, 1.85, tv::wrap_angle_rad(0.3 + 0.1 * k)};
    const tv::FrameResult r = pipeline.process(renderer.render(truth, k));
    const tv::Detection* d = nullptr;
    for (const auto& x : r.detections) {
      if (x.id == map.vehicle_tag.id) d = &x;
    }
    if (!d) continue;  // a 16 px tag is not always decoded
    ++seen;
    const PnpTag pnp = pnp_alone(*d, 0.15, renderer.calibration(), renderer.camera_pose());
    worst_tilt = std::max(worst_tilt, pnp.tilt_rad);
    if (pnp.tilt_rad > 10 * kDeg) ++flipped;
    ASSERT_TRUE(r.ok()) << r.reason;  // the plane method gives a fix whenever the tag is seen
    worst_plane_yaw = std::max(worst_plane_yaw, tv::testing::yaw_error_rad(r.fix.pose, truth));
    worst_plane_m = std::max(worst_plane_m, tv::testing::position_error_m(r.fix.pose, truth));
  }
  std::printf(
      "tag seen in %d frames: PnP alone tilted > 10 deg in %d (worst %.1f deg); plane "
      "method worst %.2f deg, %.1f mm\n",
      seen, flipped, worst_tilt / kDeg, worst_plane_yaw / kDeg, worst_plane_m * 1e3);
  ASSERT_GE(seen, 10);
  EXPECT_GE(flipped, 3);  // the ambiguity is real in this scene
  EXPECT_LT(worst_plane_yaw, 2.0 * kDeg);
  EXPECT_LT(worst_plane_m, 0.005);
}

TEST(Ambiguity, TheTwoPnpMinimaAreNearlyEqualWhereThePlaneHasOne) {
  // Exact projections of a 0.2 m level tag 4.1 m below a nadir camera (f = 450 px: 22 px
  // across) plus 0.3 px corner noise, 300 trials: count how often IPPE's best solution is the
  // tilted twin, and check the plane method on the same corners.
  tv::CameraCalibration cal;
  cal.width_px = 640;
  cal.height_px = 480;
  cal.camera_matrix = cv::Matx33d(450, 0, 320, 0, 450, 240, 0, 0, 1);
  cal.distortion = {0, 0, 0, 0, 0};
  tv::CameraPose cam;
  const cv::Matx33d Rdown(1, 0, 0, 0, -1, 0, 0, 0, -1);
  cv::Rodrigues(Rdown, cam.rvec);
  const cv::Vec3d C(3.0, 1.85, 4.5);
  cam.tvec = -(Rdown * C);
  tv::TagMap map = tv::testing::deployed_tag_map();
  map.vehicle_tag.size_m = 0.2;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.3);
  int flipped = 0;
  double worst_yaw = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double yaw = 0.02 * trial;
    std::vector<cv::Point3d> world;
    for (const auto& q : tv::tag_corners_local(0.2)) {
      world.emplace_back(3.1 + std::cos(yaw) * q.x - std::sin(yaw) * q.y,
                         1.8 + std::sin(yaw) * q.x + std::cos(yaw) * q.y, 0.4);
    }
    std::vector<cv::Point2d> px;
    cv::projectPoints(world, cam.rvec, cam.tvec, cal.camera_matrix, cal.distortion, px);
    tv::Detection d;
    d.id = 0;
    for (int i = 0; i < 4; ++i) d.corners_px[i] = px[i] + cv::Point2d(noise(rng), noise(rng));
    if (pnp_alone(d, 0.2, cal, cam).tilt_rad > 10 * kDeg) ++flipped;
    const auto r = tv::estimate_vehicle_pose(d, cam, cal, map, {});
    ASSERT_TRUE(r.ok()) << r.reason;
    worst_yaw = std::max(worst_yaw, std::abs(tv::wrap_angle_rad(r.fix.pose.yaw_rad - yaw)));
  }
  std::printf("synthetic: PnP alone tilted > 10 deg in %d of 300; plane worst yaw %.2f deg\n",
              flipped, worst_yaw / kDeg);
  EXPECT_GE(flipped, 30);
  EXPECT_LT(worst_yaw, 3.0 * kDeg);
}
