// tp::vision — camera calibration from chessboard images (Zhang, "A flexible new technique for
// camera calibration", PAMI 2000, as implemented by cv::calibrateCamera): the library behind
// tp-calibrate.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/calibration.hpp"

namespace tp::vision {

struct ChessboardSpec {
  int inner_cols = 9;       ///< inner corners along a row
  int inner_rows = 6;       ///< inner corners along a column
  double square_m = 0.025;  ///< edge of one square [m]
  /// Throws VisionError unless there are at least 2x2 inner corners and square_m > 0.
  void validate() const;
};

struct CalibrateOptions {
  int min_views = 6;   ///< fewer boards found: error, the intrinsics would be guessed
  bool fix_k3 = true;  ///< k3 off: it overfits unless the lens is wide and views many
  bool fix_tangential = false;
  double max_rms_px = 2.0;  ///< a worse RMS reprojection error is an error (wrong board size?)
};

struct CalibrationRun {
  CameraCalibration calibration;
  double rms_px = 0.0;            ///< RMS reprojection error over all corners [px]
  std::vector<bool> board_found;  ///< per input image
  int views_used = 0;
  std::vector<double> per_view_rms_px;  ///< per used view
};

/// Finds the board (cv::findChessboardCorners + cornerSubPix) in each image (8-bit grey or
/// BGR, all the same size) and calibrates. Throws VisionError with the reason: no images, mixed
/// sizes, too few boards found ("board found in 3 of 10 images; at least 6 needed"), an RMS
/// error over the limit, or a result that fails CameraCalibration::validate.
CalibrationRun calibrate_from_images(const std::vector<cv::Mat>& images,
                                     const ChessboardSpec& board,
                                     const CalibrateOptions& options = {});

/// The board's inner corners in one image [px], refined to sub-pixel; false when not found.
bool find_chessboard(const cv::Mat& image, const ChessboardSpec& board,
                     std::vector<cv::Point2f>* corners);

}  // namespace tp::vision
