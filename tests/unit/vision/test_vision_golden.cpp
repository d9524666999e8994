// Golden images: frames rendered with known vehicle poses over the whole bed; the pipeline must
// recover the vehicle pose and the camera pose within the bounds measured and stated here.
//
// Measured (this renderer, tag36h11, 0.3 m tags, camera 4.5 m over the bed centre tilted about
// 1.4 degrees, default detector settings (decimate 2), noise 3 grey levels, 2 px motion blur
// (scaled with the width), gain and offset jitter), maximum over every pose of the grid:
//   1280x960 (45 poses): vehicle 0.38 mm, 0.18 deg; camera position 0.58 mm, angle 0.006 deg
//   640x480 (15 poses):  vehicle 1.3 mm, 0.13 deg;  camera 3.6 mm, 0.047 deg
//   1920x1080 (12 poses): vehicle 0.26 mm, 0.07 deg; camera 0.60 mm, 0.006 deg
// The bounds asserted are several times those (1280x960: 2 mm, 0.4 deg; camera 3 mm, 0.03 deg),
// so that they hold on other platforms and seeds.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/camera/bed_renderer.hpp"
#include "vision/pipeline.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;
using tv::testing::kDeg;

namespace {

cs::CameraSimParams mild(int w, int h) {
  cs::CameraSimParams p = cs::CameraSimParams{}.at_resolution(w, h);
  p.noise_std = 3.0;
  p.blur_length_px = 2.0 * w / 1280.0;
  p.blur_angle_rad = 0.6;
  p.gain_jitter = 0.05;
  p.offset_jitter_grey = 5.0;
  p.seed = 11;
  return p;
}

struct Bounds {
  double vehicle_m, vehicle_rad, camera_m, camera_rad;
};

struct Measured {
  int frames = 0, fixes = 0;
  double vehicle_m = 0, vehicle_rad = 0, camera_m = 0, camera_rad = 0;
};

/// Renders a grid of poses over the bed (nx x ny, yaw varying) and runs one pipeline over them.
Measured run_grid(int w, int h, int nx, int ny) {
  const tv::TagMap map = tv::testing::deployed_tag_map();
  const cs::BedRenderer renderer(mild(w, h), map);
  tv::VisionPipeline pipeline(tv::PipelineParams{}, map, renderer.calibration());
  Measured m;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      // x in [0.7, 5.3], y in [0.65, 3.05]: the vehicle's box stays on the bed at any yaw.
      const double x = 0.7 + 4.6 * i / (nx - 1), y = 0.65 + 2.4 * j / (ny - 1);
      const double yaw = tv::wrap_angle_rad(-3.0 + 2.39 * m.frames);
      const tv::Pose2 truth{x, y, yaw};
      const tv::FrameResult r = pipeline.process(renderer.render(truth, m.frames));
      ++m.frames;
      EXPECT_TRUE(r.ok()) << "at (" << x << ", " << y << ", " << yaw
                          << "): " << tv::to_string(r.status) << ": " << r.reason;
      if (!r.ok()) continue;
      ++m.fixes;
      EXPECT_EQ(r.camera_pose_source, tv::CameraPoseSource::kFresh);
      m.vehicle_m = std::max(m.vehicle_m, tv::testing::position_error_m(r.fix.pose, truth));
      m.vehicle_rad = std::max(m.vehicle_rad, tv::testing::yaw_error_rad(r.fix.pose, truth));
      m.camera_m = std::max(
          m.camera_m, tv::testing::camera_position_error_m(r.camera_pose, renderer.camera_pose()));
      m.camera_rad = std::max(
          m.camera_rad, tv::testing::camera_angle_error_rad(r.camera_pose, renderer.camera_pose()));
    }
  }
  std::printf("%dx%d: %d/%d fixes; vehicle max %.2f mm %.3f deg; camera max %.2f mm %.4f deg\n", w,
              h, m.fixes, m.frames, m.vehicle_m * 1e3, m.vehicle_rad / kDeg, m.camera_m * 1e3,
              m.camera_rad / kDeg);
  return m;
}

void expect_within(const Measured& m, const Bounds& b) {
  EXPECT_EQ(m.fixes, m.frames);
  EXPECT_LT(m.vehicle_m, b.vehicle_m);
  EXPECT_LT(m.vehicle_rad, b.vehicle_rad);
  EXPECT_LT(m.camera_m, b.camera_m);
  EXPECT_LT(m.camera_rad, b.camera_rad);
}

}  // namespace

TEST(GoldenImages, VehicleAndCameraPoseOverTheWholeBedAt1280x960) {
  // 9 x 5 positions, each with another yaw: bounds 2 mm, 0.4 deg; camera 3 mm, 0.03 deg.
  expect_within(run_grid(1280, 960, 9, 5), {0.002, 0.4 * kDeg, 0.003, 0.03 * kDeg});
}

TEST(GoldenImages, At640x480) {
  expect_within(run_grid(640, 480, 5, 3), {0.005, 1.5 * kDeg, 0.015, 0.2 * kDeg});
}

TEST(GoldenImages, At1920x1080) {
  expect_within(run_grid(1920, 1080, 4, 3), {0.002, 0.4 * kDeg, 0.003, 0.03 * kDeg});
}

TEST(GoldenImages, TheRenderedCornersAreWhereTheGeometrySays) {
  // The detector on the renderer, corner by corner against the true projection: no systematic
  // offset (this is what DetectorParams::corner_offset_px = -0.5 corrects) and a small spread.
  const tv::TagMap map = tv::testing::deployed_tag_map();
  cs::CameraSimParams p;
  p.noise_std = 0.0;
  const cs::BedRenderer renderer(p, map);
  tv::TagDetector detector(tv::DetectorParams{});
  double sx = 0, sy = 0, s2 = 0;
  int n = 0;
  for (int k = 0; k < 6; ++k) {
    const tv::Pose2 v{1.2 + 0.7 * k, 0.9 + 0.35 * k, -2.5 + 0.9 * k};
    for (const auto& d : detector.detect(renderer.render(v, k))) {
      std::array<cv::Point3d, 4> world;
      if (d.id == map.vehicle_tag.id) {
        const tv::Pose2 t = tv::tag_pose_from_vehicle(map.vehicle_tag, v);
        world = tv::FixedTag{0, map.vehicle_tag.size_m, t.x_m, t.y_m, t.yaw_rad}.corners_world();
        for (auto& q : world) q.z = map.vehicle_tag.z_m;
      } else {
        ASSERT_NE(map.find_fixed(d.id), nullptr) << "false detection of id " << d.id;
        world = map.find_fixed(d.id)->corners_world();
      }
      for (int i = 0; i < 4; ++i) {
        const cv::Point2d e = d.corners_px[i] - renderer.project(world[i]);
        sx += e.x;
        sy += e.y;
        s2 += e.dot(e);
        ++n;
      }
    }
  }
  ASSERT_GT(n, 100);
  std::printf("corner error over %d corners: mean (%.3f, %.3f) px, RMS %.3f px\n", n, sx / n,
              sy / n, std::sqrt(s2 / n));
  EXPECT_LT(std::abs(sx / n), 0.05);
  EXPECT_LT(std::abs(sy / n), 0.05);
  EXPECT_LT(std::sqrt(s2 / n), 0.2);
}
