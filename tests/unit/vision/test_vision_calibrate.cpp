// Calibration: chessboard views rendered with known intrinsics and distortion; the library
// behind tp-calibrate (and tp-calibrate itself, when it is built) must recover them.
//
// Measured with 12 views of a 9x6 board (5 cm squares) at 1280x960, noise 1.5 grey levels:
// fx, fy within 0.01 % (896.53 for 896.47), cx, cy within 0.5 px, k1 -0.1216 for -0.12, RMS
// reprojection error 0.06 px. Bounds below: fx, fy within 0.5 %, cx, cy within 3 px, k1 within
// 0.02.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/camera/camera_sim_params.hpp"
#include "sim/camera/chessboard.hpp"
#include "vision/calibrate.hpp"
#include "vision/calibration.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;
namespace fs = std::filesystem;

namespace {

const tv::ChessboardSpec kBoard{9, 6, 0.05};

/// View i of n: the board spread over the image (corners reach the edges, where distortion
/// shows) and tilted up to about 30 degrees about both axes.
void view(int i, cv::Vec3d* rvec, cv::Vec3d* tvec) {
  const double a = 2 * M_PI * i / 12.0;
  const cv::Vec3d rot(0.5 * std::cos(a), 0.5 * std::sin(a), 0.25 * std::sin(2 * a));
  cv::Matx33d R;
  cv::Rodrigues(rot, R);
  const double z = 0.75 + 0.15 * (i % 3);
  const cv::Vec3d centre(0.32 * z * std::cos(a + 0.4), 0.24 * z * std::sin(a + 0.4), z);
  const cv::Vec3d board_centre(0.5 * (kBoard.inner_cols - 1) * kBoard.square_m,
                               0.5 * (kBoard.inner_rows - 1) * kBoard.square_m, 0.0);
  *rvec = rot;
  *tvec = centre - R * board_centre;
}

std::vector<cv::Mat> render_views(const tv::CameraCalibration& truth, int n) {
  const cs::ChessboardRenderer r(truth, kBoard);
  std::vector<cv::Mat> images;
  for (int i = 0; i < n; ++i) {
    cv::Vec3d rv, tv_;
    view(i, &rv, &tv_);
    images.push_back(r.render(rv, tv_, 100 + i));
  }
  return images;
}

void expect_close(const tv::CameraCalibration& got, const tv::CameraCalibration& truth) {
  EXPECT_NEAR(got.fx() / truth.fx(), 1.0, 0.005);
  EXPECT_NEAR(got.fy() / truth.fy(), 1.0, 0.005);
  EXPECT_NEAR(got.cx(), truth.cx(), 3.0);
  EXPECT_NEAR(got.cy(), truth.cy(), 3.0);
  ASSERT_GE(got.distortion.size(), 2u);
  EXPECT_NEAR(got.distortion[0], truth.distortion[0], 0.02);
}

}  // namespace

TEST(Calibrate, RecoversTheIntrinsicsOfTheSimulatedCamera) {
  const tv::CameraCalibration truth = cs::CameraSimParams{}.calibration();
  const auto images = render_views(truth, 12);
  const tv::CalibrationRun run = tv::calibrate_from_images(images, kBoard);
  EXPECT_EQ(run.views_used, 12);
  for (bool f : run.board_found) EXPECT_TRUE(f);
  const auto& c = run.calibration;
  std::printf(
      "RMS %.3f px; fx %.2f (%.2f) fy %.2f (%.2f) cx %.2f (%.2f) cy %.2f (%.2f) k1 %.4f "
      "(%.4f) k2 %.4f (%.4f)\n",
      run.rms_px, c.fx(), truth.fx(), c.fy(), truth.fy(), c.cx(), truth.cx(), c.cy(), truth.cy(),
      c.distortion[0], truth.distortion[0], c.distortion[1], truth.distortion[1]);
  EXPECT_LT(run.rms_px, 0.3);
  expect_close(c, truth);
  EXPECT_EQ(c.width_px, 1280);
  EXPECT_EQ(c.height_px, 960);
}

TEST(Calibrate, TooFewBoardsIsAnError) {
  const tv::CameraCalibration truth = cs::CameraSimParams{}.calibration();
  auto images = render_views(truth, 4);
  images.push_back(cv::Mat(960, 1280, CV_8UC1, cv::Scalar(90)));  // no board in view
  try {
    tv::calibrate_from_images(images, kBoard);
    FAIL() << "calibrated from 4 boards";
  } catch (const tv::VisionError& e) {
    EXPECT_STREQ(e.what(), "board 9x6 found in 4 of 5 images; at least 6 needed");
  }
  EXPECT_THROW(tv::calibrate_from_images({}, kBoard), tv::VisionError);
  EXPECT_THROW((tv::ChessboardSpec{6, 6, 0.05}.validate()), tv::VisionError);  // square: ambiguous
  EXPECT_THROW((tv::ChessboardSpec{9, 6, 0.0}.validate()), tv::VisionError);
}

TEST(Calibrate, TheChessboardRendererPutsCornersWhereTheCameraModelSays) {
  const tv::CameraCalibration truth = cs::CameraSimParams{}.calibration();
  const cs::ChessboardRenderer r(truth, kBoard);
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    cv::Vec3d rv, tv_;
    view(i * 4, &rv, &tv_);
    std::vector<cv::Point2f> found;
    ASSERT_TRUE(tv::find_chessboard(r.render(rv, tv_, i), kBoard, &found));
    const auto expected = r.corners(rv, tv_);
    ASSERT_EQ(found.size(), expected.size());
    // The board is symmetric under a half turn: OpenCV may list the corners from either end.
    double forward = 0, backward = 0;
    for (std::size_t k = 0; k < found.size(); ++k) {
      forward = std::max(forward, cv::norm(cv::Point2d(found[k]) - expected[k]));
      backward =
          std::max(backward, cv::norm(cv::Point2d(found[k]) - expected[expected.size() - 1 - k]));
    }
    worst = std::max(worst, std::min(forward, backward));
  }
  EXPECT_LT(worst, 0.25);
}

TEST(Calibrate, TheToolWritesTheFileTheVisionServiceReads) {
  const char* build = std::getenv("TP_BUILD_DIR");
  const fs::path tool = fs::path(build ? build : ".") / "bin" / "tp-calibrate";
  if (!fs::exists(tool)) GTEST_SKIP() << tool << " is not built (services are off)";
  const tv::CameraCalibration truth = cs::CameraSimParams{}.calibration();
  const fs::path dir = fs::path(::testing::TempDir()) / ("tp_calib_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto images = render_views(truth, 10);
  for (std::size_t i = 0; i < images.size(); ++i) {
    cv::imwrite((dir / ("view_" + std::to_string(10 + i) + ".png")).string(), images[i]);
  }
  const fs::path out = dir / "camera.yaml";
  const std::string cmd = tool.string() + " --board 9x6 --square-m 0.05 --out " + out.string() +
                          " " + dir.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const tv::CameraCalibration c = tv::load_calibration(out.string());
  expect_close(c, truth);
  // Too few boards: exit status 1 and the reason.
  fs::create_directories(dir / "few");
  for (int i = 0; i < 3; ++i) {
    fs::copy_file(dir / ("view_" + std::to_string(10 + i) + ".png"),
                  dir / "few" / ("v" + std::to_string(i) + ".png"));
  }
  const std::string few = tool.string() + " --board 9x6 --square-m 0.05 --out " +
                          (dir / "few.yaml").string() + " " + (dir / "few").string() + " > " +
                          (dir / "few.txt").string() + " 2>&1";
  const int status = std::system(few.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  std::ifstream log(dir / "few.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("found in 3 of 3 images; at least 6 needed"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "few.yaml"));
  // A bad command line: exit status 2.
  const int usage = std::system((tool.string() + " --board 9 > /dev/null 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(usage) && WEXITSTATUS(usage) == 2);
  fs::remove_all(dir);
}
