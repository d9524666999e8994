// tp_vision without rendering: parameters, tag layouts against the real detector, the detector's
// input checks and calibration files (the tag map and the plane method: test_vision_geometry).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "params/params.hpp"
#include "vision/calibration.hpp"
#include "vision/detector.hpp"
#include "vision/pipeline_params.hpp"
#include "vision/tag_family.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;

namespace {

std::string temp_file(const std::string& name) {
  return ::testing::TempDir() + "/tp_vision_" + std::to_string(::getpid()) + "_" + name;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

tv::CameraCalibration pinhole(double f) {
  tv::CameraCalibration c;
  c.width_px = 1280;
  c.height_px = 960;
  c.camera_matrix = cv::Matx33d(f, 0, 640, 0, f, 480, 0, 0, 1);
  c.distortion = {0, 0, 0, 0, 0};
  return c;
}

}  // namespace

// --- parameters --------------------------------------------------------------------------------

TEST(VisionParams, DefaultsValidateAndEveryMemberIsDeclared) {
  tv::PipelineParams p;
  EXPECT_NO_THROW(p.validate());
  tp::params::Registry r;
  p.declare(r, "vision.");
  EXPECT_TRUE(r.has("vision.detector.family"));
  EXPECT_TRUE(r.has("vision.detector.decimate"));
  EXPECT_TRUE(r.has("vision.camera_pose.max_rms_reprojection_px"));
  EXPECT_TRUE(r.has("vision.vehicle_pose.corner_sigma_px"));
  EXPECT_TRUE(r.has("vision.track_vehicle_window"));
  // 9 detector + 5 camera pose + 8 vehicle pose + 6 pipeline.
  EXPECT_EQ(r.names().size(), 28u);
  r.set("vision.detector.family", "tag25h9");
  EXPECT_EQ(p.detector.family, "tag25h9");
  EXPECT_THROW(r.set("vision.detector.family", "tag99h1"), tp::params::ParamError);
  EXPECT_THROW(r.set("vision.detector.decimate", "0.5"), tp::params::ParamError);
}

TEST(VisionParams, ContradictionsAreRejected) {
  tv::PipelineParams p;
  p.camera_pose.max_point_reprojection_px = 0.5;  // below the RMS limit 0.6
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.track_vehicle_window = true;
  p.reuse_camera_pose = false;  // windowed frames see no fixed tags
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.track_vehicle_window = true;
  p.full_frame_period = 30;
  p.max_camera_pose_age_frames = 10;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.vehicle_pose.corner_sigma_px = 0.0;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.detector.max_hamming = 3;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.detector.decimate = std::nan("");
  EXPECT_THROW(p.validate(), tp::params::ParamError);
}

// --- tag layouts and the detector --------------------------------------------------------------

TEST(TagLayout, EveryFamilyRendersTagsTheDetectorDecodes) {
  for (const auto& family : tv::supported_families()) {
    tv::DetectorParams dp;
    dp.family = family;
    dp.decimate = 1.0;
    dp.max_hamming = 0;
    tv::TagDetector detector(dp);
    const int ncodes = tv::family_size(family);
    for (int id : {0, 7, ncodes - 1}) {
      const tv::TagLayout t = tv::tag_layout(family, id);
      ASSERT_EQ(t.cells.rows, t.total_width);
      const int scale = 16, at = 40;
      cv::Mat big;
      cv::resize(t.cells, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
      cv::Mat canvas(big.rows + 2 * at, big.cols + 2 * at, CV_8U, cv::Scalar(255));
      big.copyTo(canvas(cv::Rect(at, at, big.cols, big.rows)));
      const auto found = detector.detect(canvas);
      ASSERT_EQ(found.size(), 1u) << family << " id " << id;
      EXPECT_EQ(found[0].id, id) << family;
      EXPECT_EQ(found[0].hamming, 0) << family;
      // The quad is the black border: width_at_border cells, centred; pixel edges at k - 0.5.
      const double b0 = at + scale * (t.total_width - t.width_at_border) / 2 - 0.5;
      const double b1 = b0 + scale * t.width_at_border;
      // Detector order: printed bottom-left, bottom-right, top-right, top-left.
      const cv::Point2d expect[4] = {{b0, b1}, {b1, b1}, {b1, b0}, {b0, b0}};
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(found[0].corners_px[k].x, expect[k].x, 0.35) << family << " corner " << k;
        EXPECT_NEAR(found[0].corners_px[k].y, expect[k].y, 0.35) << family << " corner " << k;
      }
      EXPECT_NEAR(found[0].center_px.x, 0.5 * (b0 + b1), 0.35);
    }
  }
}

TEST(TagLayout, RejectsUnknownFamiliesAndIds) {
  EXPECT_NE(error_of([] { tv::tag_layout("tag99h1", 0); }).find("unknown AprilTag family"),
            std::string::npos);
  EXPECT_EQ(tv::family_size("tag16h5"), 30);
  EXPECT_NE(error_of([] { tv::tag_layout("tag16h5", 30); }).find("not in tag16h5"),
            std::string::npos);
  EXPECT_THROW(tv::tag_layout("tag36h11", -1), tv::VisionError);
}

TEST(TagDetector, RejectsFramesItCannotRead) {
  tv::TagDetector d(tv::DetectorParams{});
  EXPECT_NE(error_of([&] { d.detect(cv::Mat()); }).find("empty frame"), std::string::npos);
  EXPECT_NE(error_of([&] { d.detect(cv::Mat(100, 100, CV_8UC3)); }).find("8-bit single-channel"),
            std::string::npos);
  EXPECT_THROW(d.detect(cv::Mat(100, 100, CV_16UC1)), tv::VisionError);
  EXPECT_NE(error_of([&] { d.detect(cv::Mat(20, 200, CV_8UC1, cv::Scalar(0))); }).find("too small"),
            std::string::npos);
  // Nothing to find is not an error.
  EXPECT_TRUE(d.detect(cv::Mat(100, 100, CV_8UC1, cv::Scalar(128))).empty());
}

TEST(TagDetector, WindowDetectionsAreInFullImagePixels) {
  const tv::TagLayout t = tv::tag_layout("tag36h11", 5);
  cv::Mat big;
  cv::resize(t.cells, big, cv::Size(), 12, 12, cv::INTER_NEAREST);
  cv::Mat img(480, 640, CV_8U, cv::Scalar(200));
  big.copyTo(img(cv::Rect(400, 250, big.cols, big.rows)));
  tv::TagDetector d(tv::DetectorParams{});
  const auto full = d.detect(img);
  const auto win = d.detect(img, cv::Rect(350, 200, 250, 250));
  ASSERT_EQ(full.size(), 1u);
  ASSERT_EQ(win.size(), 1u);
  for (int k = 0; k < 4; ++k) {
    // Not identical: the decimation grid sits differently on the tag's hard edges.
    EXPECT_NEAR(win[0].corners_px[k].x, full[0].corners_px[k].x, 0.15);
    EXPECT_NEAR(win[0].corners_px[k].y, full[0].corners_px[k].y, 0.15);
  }
  // A window that misses the tag finds nothing; one hanging off the image is clipped.
  EXPECT_TRUE(d.detect(img, cv::Rect(0, 0, 200, 200)).empty());
  EXPECT_EQ(d.detect(img, cv::Rect(380, 230, 1000, 1000)).size(), 1u);
  // Moving the detector keeps it working (it owns its AprilTag objects).
  tv::TagDetector moved = std::move(d);
  EXPECT_EQ(moved.detect(img).size(), 1u);
}

// --- calibration files ---------------------------------------------------------------------------

TEST(Calibration, SaveLoadRoundTrip) {
  tv::CameraCalibration c = pinhole(900.0);
  c.camera_matrix(1, 1) = 905.0;
  c.camera_matrix(0, 2) = 643.5;
  c.distortion = {-0.12, 0.03, 0.0005, -0.0003, 0.0};
  const std::string path = temp_file("cal.yaml");
  tv::CalibrationInfo info;
  info.views = 12;
  info.rms_reprojection_px = 0.2;
  tv::save_calibration(path, c, info);
  const tv::CameraCalibration back = tv::load_calibration(path);
  EXPECT_EQ(back.width_px, 1280);
  EXPECT_EQ(back.height_px, 960);
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(back.camera_matrix.val[i], c.camera_matrix.val[i]);
  ASSERT_EQ(back.distortion.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(back.distortion[i], c.distortion[i]);
  std::remove(path.c_str());
}

TEST(Calibration, ReadsTheFileOpenCvsCalibrationSampleWrites) {
  // As samples/cpp/calibration.cpp writes it (extra keys are ignored).
  const std::string path = temp_file("sample.yml");
  write(path,
        "%YAML:1.0\n---\ncalibration_time: \"Mon 01 Jan 2024\"\nnframes: 14\n"
        "image_width: 640\nimage_height: 480\nboard_width: 9\nboard_height: 6\n"
        "square_size: 2.5e-02\nflags: 0\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
        "   dt: d\n   data: [ 5.3e+02, 0., 3.2e+02, 0., 5.31e+02, 2.4e+02, 0., 0., 1. ]\n"
        "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
        "   data: [ -0.28, 0.07, 0.001, -0.0002, 0.0 ]\navg_reprojection_error: 0.39\n");
  const tv::CameraCalibration c = tv::load_calibration(path);
  EXPECT_EQ(c.width_px, 640);
  EXPECT_DOUBLE_EQ(c.fx(), 530.0);
  EXPECT_DOUBLE_EQ(c.fy(), 531.0);
  EXPECT_DOUBLE_EQ(c.cx(), 320.0);
  ASSERT_EQ(c.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(c.distortion[0], -0.28);
  std::remove(path.c_str());
}

TEST(Calibration, BadFilesSayWhatIsWrong) {
  const auto load_text = [](const std::string& text) {
    const std::string path = temp_file("bad.yml");
    write(path, text);
    const std::string e = error_of([&] { tv::load_calibration(path); });
    std::remove(path.c_str());
    return e;
  };
  const std::string head = "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 960\n";
  const auto K = [](const std::string& data) {
    return "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ " + data +
           " ]\n";
  };
  const std::string D =
      "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
      "   data: [ -0.1, 0.02, 0., 0., 0. ]\n";
  EXPECT_NE(load_text(head + D).find("missing key 'camera_matrix'"), std::string::npos);
  EXPECT_NE(load_text(head + K("-900, 0, 640, 0, 900, 480, 0, 0, 1") + D)
                .find("focal lengths must be positive"),
            std::string::npos);
  EXPECT_NE(load_text(head + K(".nan, 0, 640, 0, 900, 480, 0, 0, 1") + D).find("not finite"),
            std::string::npos);
  EXPECT_NE(load_text(head + K("900, 0, 1500, 0, 900, 480, 0, 0, 1") + D)
                .find("principal point (1500, 480) lies outside the 1280x960 image"),
            std::string::npos);
  EXPECT_NE(load_text(head + K("900, 0, 640, 0, 900, 480, 0, 0, 1") +
                      "distortion_coefficients: !!opencv-matrix\n   rows: 3\n   cols: 1\n"
                      "   dt: d\n   data: [ 0.1, 0.2, 0.3 ]\n")
                .find("3 distortion coefficients"),
            std::string::npos);
  // Corrupted coefficients: k1 = 40 folds the image over itself.
  EXPECT_NE(load_text(head + K("900, 0, 640, 0, 900, 480, 0, 0, 1") +
                      "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n"
                      "   dt: d\n   data: [ 40.0, 0., 0., 0., 0. ]\n")
                .find("does not invert"),
            std::string::npos);
  EXPECT_NE(load_text("this is not a calibration file at all: [").find("bad.yml"),
            std::string::npos);
  EXPECT_NE(error_of([] { tv::load_calibration("/nonexistent/cal.yaml"); }).find("cannot open"),
            std::string::npos);
}

TEST(Calibration, FrameSizeMismatchIsNamed) {
  const tv::CameraCalibration c = pinhole(900.0);
  EXPECT_NO_THROW(c.check_frame_size(1280, 960));
  EXPECT_EQ(error_of([&] { c.check_frame_size(640, 480); }),
            "calibration is for 1280x960 but the frame is 640x480");
}
