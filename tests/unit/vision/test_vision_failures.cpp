// Failure cases: each gives a clear status and a reason, and never a wrong fix.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "sim/camera/bed_renderer.hpp"
#include "sim/camera/image_effects.hpp"
#include "vision/pipeline.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;
using tv::testing::kDeg;

namespace {

class Failures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new tv::TagMap(tv::testing::deployed_tag_map());
    renderer_ = new cs::BedRenderer(cs::CameraSimParams{}, *map_);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete map_;
  }
  static tv::VisionPipeline pipeline(const tv::PipelineParams& p = {}) {
    return tv::VisionPipeline(p, *map_, renderer_->calibration());
  }
  /// A fix, when there is one, is right: within 5 mm and 0.5 degrees.
  static void expect_no_wrong_fix(const tv::FrameResult& r, const tv::Pose2& truth) {
    if (!r.ok()) {
      EXPECT_FALSE(r.reason.empty());
      return;
    }
    EXPECT_LT(tv::testing::position_error_m(r.fix.pose, truth), 0.005);
    EXPECT_LT(tv::testing::yaw_error_rad(r.fix.pose, truth), 0.5 * kDeg);
  }
  static tv::TagMap* map_;
  static cs::BedRenderer* renderer_;
};
tv::TagMap* Failures::map_ = nullptr;
cs::BedRenderer* Failures::renderer_ = nullptr;

const tv::Pose2 kMid{3.6, 1.4, 0.8};

}  // namespace

TEST_F(Failures, TheVehicleTagLeavingTheFrameNeverGivesAWrongFix) {
  // Drive the vehicle off the bed's end, past the image border, 2 cm at a time.
  auto p = pipeline();
  int ok = 0, border = 0, missing = 0;
  for (int i = 0; i <= 25; ++i) {
    const tv::Pose2 truth{0.20 - 0.02 * i, 1.9, 0.3};
    const tv::FrameResult r = p.process(renderer_->render(truth, i));
    expect_no_wrong_fix(r, truth);
    if (r.ok()) ++ok;
    if (r.status == tv::VisionStatus::kVehicleTagAtBorder) ++border;
    if (r.status == tv::VisionStatus::kNoVehicleTag) ++missing;
    EXPECT_TRUE(r.ok() || r.status == tv::VisionStatus::kVehicleTagAtBorder ||
                r.status == tv::VisionStatus::kNoVehicleTag)
        << tv::to_string(r.status);
  }
  std::printf("tag leaving the frame: %d fixes, %d at the border, %d not detected\n", ok, border,
              missing);
  EXPECT_GT(ok, 10);       // fixes while it is in
  EXPECT_GT(border, 0);    // refused while it touches the border
  EXPECT_GT(missing, 10);  // and not detected once cut
  // One half out of the frame, by name.
  const tv::FrameResult cut = p.process(renderer_->render({-0.12, 1.9, 0.3}, 99));
  EXPECT_EQ(cut.status, tv::VisionStatus::kNoVehicleTag);
  EXPECT_EQ(cut.reason, "vehicle tag 0 not detected");
}

TEST_F(Failures, NoFixedTagsInViewGivesNoFix) {
  cs::CameraSimParams masked;
  masked.draw_fixed_tags = false;  // covered, or the lights are only on the vehicle
  const cs::BedRenderer r(masked, *map_);
  auto p = pipeline();
  const tv::FrameResult res = p.process(r.render(kMid, 0));
  EXPECT_EQ(res.status, tv::VisionStatus::kNoFixedTags);
  EXPECT_EQ(res.reason, "no fixed tag in view and no camera pose is cached yet");
  EXPECT_EQ(res.camera_pose_source, tv::CameraPoseSource::kNone);
  // With the tags once seen, the fixed camera's pose is reused and the fix is right.
  EXPECT_TRUE(p.process(renderer_->render(kMid, 1)).ok());
  const tv::FrameResult cached = p.process(r.render(kMid, 2));
  ASSERT_TRUE(cached.ok()) << cached.reason;
  EXPECT_EQ(cached.camera_pose_source, tv::CameraPoseSource::kCached);
  EXPECT_EQ(cached.camera_pose_age_frames, 1);
  expect_no_wrong_fix(cached, kMid);
  // ... unless reuse is off, or the cached pose is too old.
  tv::PipelineParams fresh_only;
  fresh_only.reuse_camera_pose = false;
  auto strict = pipeline(fresh_only);
  EXPECT_TRUE(strict.process(renderer_->render(kMid, 1)).ok());
  EXPECT_EQ(strict.process(r.render(kMid, 2)).status, tv::VisionStatus::kNoFixedTags);
  tv::PipelineParams short_memory;
  short_memory.max_camera_pose_age_frames = 2;
  auto aging = pipeline(short_memory);
  EXPECT_TRUE(aging.process(renderer_->render(kMid, 1)).ok());
  EXPECT_TRUE(aging.process(r.render(kMid, 2)).ok());
  EXPECT_TRUE(aging.process(r.render(kMid, 3)).ok());
  const tv::FrameResult old = aging.process(r.render(kMid, 4));
  EXPECT_EQ(old.status, tv::VisionStatus::kNoFixedTags);
  EXPECT_NE(old.reason.find("too old"), std::string::npos) << old.reason;
}

TEST_F(Failures, TooFewFixedTags) {
  // Only one fixed tag left visible (the others painted over with soil grey).
  tv::PipelineParams pp;
  pp.camera_pose.min_fixed_tags = 2;
  auto p = pipeline(pp);
  cv::Mat img = renderer_->render(kMid, 0);
  for (const auto& t : map_->fixed_tags) {
    if (t.id == 2) continue;
    const cv::Point2d c = renderer_->project({t.x_m, t.y_m, 0.0});
    cv::rectangle(img, cv::Rect(int(c.x) - 45, int(c.y) - 45, 90, 90), cv::Scalar(140), -1);
  }
  const tv::FrameResult r = p.process(img);
  EXPECT_EQ(r.status, tv::VisionStatus::kTooFewFixedTags);
  EXPECT_EQ(r.reason, "1 fixed tag(s) in view, 2 needed and no camera pose is cached yet");
}

TEST_F(Failures, HeavyMotionBlurGivesNoFix) {
  const auto blurred = [&](double length, int frame) {
    cs::ImageEffects e;
    e.blur_length_px = length;
    e.blur_angle_rad = 0.4;
    e.noise_std = 2.0;
    return cs::apply_effects(renderer_->render_radiance(kMid), e, 1, frame);
  };
  int refused = 0;
  for (double length : {6.0, 10.0, 15.0, 25.0, 40.0}) {
    auto pipe = pipeline();
    const tv::FrameResult res = pipe.process(blurred(length, 0));
    std::printf("blur %.0f px: %s %s\n", length, tv::to_string(res.status), res.reason.c_str());
    expect_no_wrong_fix(res, kMid);
    if (length >= 15.0) {
      EXPECT_FALSE(res.ok());
      ++refused;
    }
  }
  EXPECT_EQ(refused, 3);
  // With a cached camera pose, the blurred frame names the vehicle tag.
  auto pipe = pipeline();
  ASSERT_TRUE(pipe.process(renderer_->render(kMid, 0)).ok());
  EXPECT_EQ(pipe.process(blurred(25.0, 1)).status, tv::VisionStatus::kNoVehicleTag);
}

TEST_F(Failures, CalibrationForAnotherFrameSize) {
  auto p = pipeline();
  const cs::BedRenderer small(cs::CameraSimParams{}.at_resolution(640, 480), *map_);
  const tv::FrameResult r = p.process(small.render(kMid, 0));
  EXPECT_EQ(r.status, tv::VisionStatus::kBadCalibration);
  EXPECT_EQ(r.reason, "calibration is for 1280x960 but the frame is 640x480");
}

TEST_F(Failures, CorruptedIntrinsicsAreRefusedBeforeAnyFrame) {
  tv::CameraCalibration c = renderer_->calibration();
  c.camera_matrix(0, 0) = -c.camera_matrix(0, 0);
  EXPECT_THROW(tv::VisionPipeline(tv::PipelineParams{}, *map_, c), tv::VisionError);
  c = renderer_->calibration();
  c.camera_matrix(1, 2) = 5000;
  EXPECT_THROW(tv::VisionPipeline(tv::PipelineParams{}, *map_, c), tv::VisionError);
  c = renderer_->calibration();
  c.distortion[1] = std::nan("");
  EXPECT_THROW(tv::VisionPipeline(tv::PipelineParams{}, *map_, c), tv::VisionError);
}

TEST_F(Failures, AWrongFocalLengthOrDistortionShowsInTheFixedTags) {
  const auto with = [&](tv::CameraCalibration c) {
    auto p = tv::VisionPipeline(tv::PipelineParams{}, *map_, c);
    return p.process(renderer_->render(kMid, 0));
  };
  // The right calibration: about 0.1 px RMS over the fixed tags.
  const tv::FrameResult good = with(renderer_->calibration());
  ASSERT_TRUE(good.ok());
  EXPECT_LT(good.camera_pose.rms_reprojection_px, 0.3);
  for (double scale : {0.85, 1.15, 1.3}) {
    tv::CameraCalibration c = renderer_->calibration();
    c.camera_matrix(0, 0) *= scale;
    c.camera_matrix(1, 1) *= scale;
    const tv::FrameResult r = with(c);
    EXPECT_EQ(r.status, tv::VisionStatus::kBadCameraPose) << "focal x" << scale;
    EXPECT_NE(r.reason.find("fixed-tag reprojection error"), std::string::npos) << r.reason;
  }
  tv::CameraCalibration no_distortion = renderer_->calibration();
  no_distortion.distortion = {0, 0, 0, 0, 0};
  EXPECT_EQ(with(no_distortion).status, tv::VisionStatus::kBadCameraPose);
  // Small errors pass the check; the fix stays within the golden bound's order (measured:
  // 2 % focal error -> 5 mm at this pose).
  tv::CameraCalibration slightly = renderer_->calibration();
  slightly.camera_matrix(0, 0) *= 1.02;
  slightly.camera_matrix(1, 1) *= 1.02;
  const tv::FrameResult r = with(slightly);
  if (r.ok()) {
    EXPECT_LT(tv::testing::position_error_m(r.fix.pose, kMid), 0.01);
  }
}

TEST_F(Failures, AWrongCalibrationFileDropsTheCachedCameraPose) {
  // Fixed tags seen but not fitting: the old camera pose is not trusted any more either.
  tv::CameraCalibration c = renderer_->calibration();
  c.distortion = {0, 0, 0, 0, 0};
  auto p = tv::VisionPipeline(tv::PipelineParams{}, *map_, c);
  EXPECT_EQ(p.process(renderer_->render(kMid, 0)).status, tv::VisionStatus::kBadCameraPose);
  EXPECT_FALSE(p.has_camera_pose());
}

TEST_F(Failures, EmptyBlackAndMalformedFrames) {
  auto p = pipeline();
  const tv::FrameResult empty = p.process(cv::Mat());
  EXPECT_EQ(empty.status, tv::VisionStatus::kBadFrame);
  EXPECT_EQ(empty.reason, "empty frame");
  const tv::FrameResult black = p.process(cv::Mat(960, 1280, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(black.status, tv::VisionStatus::kBadFrame);
  EXPECT_NE(black.reason.find("frame is blank"), std::string::npos) << black.reason;
  const tv::FrameResult white = p.process(cv::Mat(960, 1280, CV_8UC3, cv::Scalar(255, 255, 255)));
  EXPECT_EQ(white.status, tv::VisionStatus::kBadFrame);
  const tv::FrameResult depth16 = p.process(cv::Mat(960, 1280, CV_16UC1, cv::Scalar(1000)));
  EXPECT_EQ(depth16.status, tv::VisionStatus::kBadFrame);
  EXPECT_NE(depth16.reason.find("8-bit grey, BGR or BGRA expected"), std::string::npos);
  const tv::FrameResult two = p.process(cv::Mat(960, 1280, CV_8UC2, cv::Scalar(9, 200)));
  EXPECT_EQ(two.status, tv::VisionStatus::kBadFrame);
  const tv::FrameResult tiny = p.process(cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(tiny.status, tv::VisionStatus::kBadFrame);
}

TEST_F(Failures, CorruptFramesNeverGiveAFix) {
  auto p = pipeline();
  ASSERT_TRUE(p.process(renderer_->render(kMid, 0)).ok());  // a camera pose is cached
  cv::RNG rng(3);
  for (int k = 0; k < 3; ++k) {
    cv::Mat noise(960, 1280, CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    const tv::FrameResult r = p.process(noise);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.status, tv::VisionStatus::kNoVehicleTag) << r.reason;
  }
  // A frame torn in transmission: the lower half replaced by garbage rows.
  cv::Mat torn = renderer_->render(kMid, 1);
  cv::Mat lower = torn(cv::Rect(0, 480, 1280, 480));
  rng.fill(lower, cv::RNG::UNIFORM, 0, 256);
  expect_no_wrong_fix(p.process(torn), kMid);
  // Rows shifted sideways by a lost packet: the tag is sheared, never fitted as a pose.
  cv::Mat sheared = renderer_->render(kMid, 2);
  const cv::Point2d c = renderer_->project({kMid.x_m, kMid.y_m, 0.4});
  for (int y = int(c.y); y < sheared.rows; ++y) {
    cv::Mat row = sheared.row(y).clone();
    cv::Mat shifted;
    cv::hconcat(row.colRange(1270, 1280), row.colRange(0, 1270), shifted);
    shifted.copyTo(sheared.row(y));
  }
  expect_no_wrong_fix(p.process(sheared), kMid);
}

TEST_F(Failures, TwoVehicleTagsAreNotGuessedBetween) {
  // A second copy of the vehicle's tag in view (a spare lying on the bed).
  auto p2 = pipeline();
  cv::Mat a = renderer_->render(kMid, 0);
  cv::Mat b = renderer_->render({1.5, 2.6, -1.0}, 0);
  // Paste the second vehicle's window into the first frame.
  const cv::Point2d c = renderer_->project({1.5, 2.6, 0.4});
  const cv::Rect win(int(c.x) - 80, int(c.y) - 80, 160, 160);
  b(win).copyTo(a(win));
  const tv::FrameResult r = p2.process(a);
  EXPECT_EQ(r.status, tv::VisionStatus::kVehicleTagDuplicate);
  EXPECT_NE(r.reason.find("detected 2 times"), std::string::npos) << r.reason;
}

TEST_F(Failures, AMovedFixedTagIsLeftOut) {
  // Fixed tag 3 was knocked 10 cm out of its surveyed place: the fit without it passes and the
  // result says which tag was dropped.
  tv::TagMap moved = *map_;
  for (auto& t : moved.fixed_tags) {
    if (t.id == 3) t.x_m -= 0.10;
  }
  const cs::BedRenderer r(cs::CameraSimParams{}, moved);  // the world as it now is
  auto p = pipeline();                                    // the map as surveyed
  const tv::FrameResult res = p.process(r.render(kMid, 0));
  ASSERT_TRUE(res.ok()) << res.reason;
  ASSERT_EQ(res.rejected_fixed_tag_ids.size(), 1u);
  EXPECT_EQ(res.rejected_fixed_tag_ids[0], 3);
  expect_no_wrong_fix(res, kMid);
  // Without the retry the same frame is refused.
  tv::PipelineParams no_retry;
  no_retry.camera_pose.drop_worst_tag = false;
  auto strict = pipeline(no_retry);
  EXPECT_EQ(strict.process(r.render(kMid, 0)).status, tv::VisionStatus::kBadCameraPose);
}
