// VisionPipeline behaviour on rendered frames: colour input, stage timings, the cached camera
// pose, the tracking window and reset.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "params/params.hpp"
#include "sim/camera/bed_renderer.hpp"
#include "vision/pipeline.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;
using tv::testing::kDeg;

namespace {

class Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new tv::TagMap(tv::testing::deployed_tag_map());
    renderer_ = new cs::BedRenderer(cs::CameraSimParams{}, *map_);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete map_;
  }
  static tv::TagMap* map_;
  static cs::BedRenderer* renderer_;
};
tv::TagMap* Pipeline::map_ = nullptr;
cs::BedRenderer* Pipeline::renderer_ = nullptr;

}  // namespace

TEST_F(Pipeline, ReportsStageTimesDetectionsAndTheCameraPose) {
  tv::VisionPipeline p(tv::PipelineParams{}, *map_, renderer_->calibration());
  const tv::Pose2 truth{2.4, 1.1, -0.7};
  const tv::FrameResult r = p.process(renderer_->render(truth, 0));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(r.frame_index, 1u);
  EXPECT_EQ(r.detections.size(), 7u);  // six fixed tags and the vehicle's
  EXPECT_EQ(r.camera_pose.tag_ids.size(), 6u);
  EXPECT_EQ(r.camera_pose_source, tv::CameraPoseSource::kFresh);
  EXPECT_FALSE(r.windowed);
  EXPECT_EQ(r.detect_region, cv::Rect(0, 0, 1280, 960));
  EXPECT_GT(r.times.detect_ms, 0.0);
  EXPECT_GT(r.times.camera_pose_ms, 0.0);
  EXPECT_GT(r.times.vehicle_pose_ms, 0.0);
  EXPECT_GE(r.times.total_ms, r.times.gray_ms + r.times.detect_ms + r.times.camera_pose_ms +
                                  r.times.vehicle_pose_ms - 1e-6);
  EXPECT_NEAR(r.fix.distance_m, std::hypot(std::hypot(2.4 - 3.0, 1.1 - 1.85), 4.1), 0.05);
  EXPECT_NEAR(r.fix.tag_size_px, 0.3 * renderer_->calibration().fx() / 4.1, 3.0);
  EXPECT_EQ(p.process(renderer_->render(truth, 1)).frame_index, 2u);
}

TEST_F(Pipeline, TakesColourFramesLikeGrey) {
  tv::VisionPipeline p(tv::PipelineParams{}, *map_, renderer_->calibration());
  const tv::Pose2 truth{4.4, 2.7, 2.9};
  const cv::Mat grey = renderer_->render(truth, 0);
  cv::Mat bgr, bgra;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(grey, bgra, cv::COLOR_GRAY2BGRA);
  const tv::FrameResult a = p.process(grey), b = p.process(bgr), c = p.process(bgra);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_NEAR(a.fix.pose.x_m, b.fix.pose.x_m, 1e-9);
  EXPECT_NEAR(a.fix.pose.yaw_rad, c.fix.pose.yaw_rad, 1e-9);
}

TEST_F(Pipeline, TheTrackingWindowFollowsTheVehicleAndRefreshesTheCamera) {
  tv::PipelineParams pp;
  pp.track_vehicle_window = true;
  pp.full_frame_period = 5;
  tv::VisionPipeline p(pp, *map_, renderer_->calibration());
  int windowed = 0, full = 0;
  for (int k = 0; k < 12; ++k) {
    // 0.1 m/s at 30 frames per second, turning slowly.
    const tv::Pose2 truth{1.5 + 0.0033 * k, 1.2 + 0.002 * k, 0.4 + 0.01 * k};
    const tv::FrameResult r = p.process(renderer_->render(truth, k));
    ASSERT_TRUE(r.ok()) << k << ": " << r.reason;
    EXPECT_LT(tv::testing::position_error_m(r.fix.pose, truth), 0.002);
    EXPECT_LT(tv::testing::yaw_error_rad(r.fix.pose, truth), 0.4 * kDeg);
    if (r.windowed) {
      ++windowed;
      EXPECT_EQ(r.camera_pose_source, tv::CameraPoseSource::kCached);
      EXPECT_LT(r.detect_region.area(), 1280 * 960 / 10);
      EXPECT_EQ(r.detections.size(), 1u);
    } else {
      ++full;
      EXPECT_EQ(r.camera_pose_source, tv::CameraPoseSource::kFresh);
    }
  }
  // Frames 1, 6, 11 are full (the first, then every 5th); the rest windowed.
  EXPECT_EQ(full, 3);
  EXPECT_EQ(windowed, 9);
  // When the vehicle jumps out of the window, the same frame falls back to the full image.
  const tv::Pose2 far{4.8, 3.0, -2.0};
  const tv::FrameResult jump = p.process(renderer_->render(far, 50));
  ASSERT_TRUE(jump.ok()) << jump.reason;
  EXPECT_FALSE(jump.windowed);
  EXPECT_LT(tv::testing::position_error_m(jump.fix.pose, far), 0.002);
}

TEST_F(Pipeline, ResetForgetsTheCameraPose) {
  cs::CameraSimParams masked;
  masked.draw_fixed_tags = false;
  const cs::BedRenderer no_tags(masked, *map_);
  tv::VisionPipeline p(tv::PipelineParams{}, *map_, renderer_->calibration());
  const tv::Pose2 truth{3.3, 2.2, 1.0};
  ASSERT_TRUE(p.process(renderer_->render(truth, 0)).ok());
  EXPECT_TRUE(p.has_camera_pose());
  EXPECT_TRUE(p.process(no_tags.render(truth, 1)).ok());
  p.reset();
  EXPECT_FALSE(p.has_camera_pose());
  EXPECT_EQ(p.process(no_tags.render(truth, 2)).status, tv::VisionStatus::kNoFixedTags);
}

TEST_F(Pipeline, RefusesAMapOfAnotherFamily) {
  tv::TagMap other = *map_;
  other.family = "tag25h9";
  EXPECT_THROW(tv::VisionPipeline(tv::PipelineParams{}, other, renderer_->calibration()),
               tv::VisionError);
}

TEST_F(Pipeline, TheDeployedSimCameraFilesMatchTheRenderer) {
  // deploy/config/vision/sim_camera_WxH.yaml are the simulated camera's exact intrinsics.
  for (const auto& [w, h] : {std::pair{640, 480}, {1280, 960}, {1920, 1080}}) {
    const std::string path = tv::testing::source_path(
        "deploy/config/vision/sim_camera_" + std::to_string(w) + "x" + std::to_string(h) + ".yaml");
    const tv::CameraCalibration file = tv::load_calibration(path);
    const tv::CameraCalibration truth = cs::CameraSimParams{}.at_resolution(w, h).calibration();
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(file.camera_matrix.val[i], truth.camera_matrix.val[i], 1e-6) << path;
    }
    ASSERT_EQ(file.distortion.size(), truth.distortion.size()) << path;
    for (std::size_t i = 0; i < truth.distortion.size(); ++i) {
      EXPECT_NEAR(file.distortion[i], truth.distortion[i], 1e-12) << path;
    }
  }
}

TEST(DeployedConfig, TheVisionAndSimCameraSettingsLoadAndValidate) {
  tv::PipelineParams vision;
  tp::params::Registry r;
  vision.declare(r, "vision.");
  r.load_yaml_file(tv::testing::source_path("deploy/config/vision/vision.yaml"));
  EXPECT_NO_THROW(vision.validate());
  EXPECT_TRUE(vision.track_vehicle_window);
  EXPECT_EQ(vision.full_frame_period, 15);
  cs::CameraSimParams camera;
  tp::params::Registry rc;
  camera.declare(rc, "camera_sim.");
  rc.load_yaml_file(tv::testing::source_path("deploy/config/vision/camera_sim.yaml"));
  EXPECT_NO_THROW(camera.validate());
  // The file's intrinsics are the defaults that sim_camera_1280x960.yaml was written from.
  const tv::CameraCalibration a = camera.calibration(), b = cs::CameraSimParams{}.calibration();
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(a.camera_matrix.val[i], b.camera_matrix.val[i]);
  EXPECT_DOUBLE_EQ(camera.vehicle_height_m, tv::testing::deployed_tag_map().vehicle_tag.z_m);
}
