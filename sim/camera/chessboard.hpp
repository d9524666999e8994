// tp::camera_sim — renders a calibration chessboard seen by a distorting pinhole camera, for
// testing the calibration (tp::vision::calibrate_from_images) against known intrinsics.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "sim/camera/ray_map.hpp"
#include "vision/calibrate.hpp"
#include "vision/calibration.hpp"

namespace tp::camera_sim {

struct ChessboardScene {
  double paper_margin_squares = 1.0;  ///< white paper round the squares [squares]
  double background_grey = 90.0;
  double black_grey = 30.0;
  double white_grey = 215.0;
  double noise_std = 1.5;  ///< [grey levels]
};

class ChessboardRenderer {
 public:
  /// Throws tp::vision::VisionError for an invalid calibration or board.
  ChessboardRenderer(const tp::vision::CameraCalibration& calibration,
                     const tp::vision::ChessboardSpec& board, const ChessboardScene& scene = {});

  /// The board with board-to-camera pose (rvec, tvec) in OpenCV's convention: board point
  /// (c * square, r * square, 0) is inner corner (c, r), as calibrateCamera's object points.
  cv::Mat render(const cv::Vec3d& rvec, const cv::Vec3d& tvec, std::uint64_t seed) const;

  /// Inner corners in the image through the true camera [px], row by row.
  std::vector<cv::Point2d> corners(const cv::Vec3d& rvec, const cv::Vec3d& tvec) const;

 private:
  tp::vision::CameraCalibration calibration_;
  tp::vision::ChessboardSpec board_;
  ChessboardScene scene_;
  RayMap rays_;
};

}  // namespace tp::camera_sim
