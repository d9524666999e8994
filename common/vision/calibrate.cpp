#include "vision/calibrate.hpp"

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/types.hpp"

namespace tp::vision {

void ChessboardSpec::validate() const {
  if (inner_cols < 2 || inner_rows < 2) {
    throw VisionError("chessboard needs at least 2x2 inner corners, got " +
                      std::to_string(inner_cols) + "x" + std::to_string(inner_rows));
  }
  if (inner_cols == inner_rows) {
    // A square board's corner order is ambiguous by 90 degrees between views.
    throw VisionError("chessboard inner corners must differ along rows and columns (" +
                      std::to_string(inner_cols) + "x" + std::to_string(inner_rows) + ")");
  }
  if (!(std::isfinite(square_m) && square_m > 0)) {
    throw VisionError("chessboard square_m must be positive");
  }
}

bool find_chessboard(const cv::Mat& image, const ChessboardSpec& board,
                     std::vector<cv::Point2f>* corners) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    gray = image;
  }
  if (gray.depth() != CV_8U) {
    throw VisionError("calibration images must be 8-bit");
  }
  const cv::Size pattern(board.inner_cols, board.inner_rows);
  corners->clear();
  if (!cv::findChessboardCorners(
          gray, pattern, *corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
    return false;
  }
  cv::cornerSubPix(gray, *corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return true;
}

CalibrationRun calibrate_from_images(const std::vector<cv::Mat>& images,
                                     const ChessboardSpec& board, const CalibrateOptions& options) {
  board.validate();
  if (images.empty()) {
    throw VisionError("no calibration images");
  }
  const cv::Size size = images.front().size();
  std::vector<cv::Point3f> object;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_cols; ++c) {
      object.emplace_back(float(c * board.square_m), float(r * board.square_m), 0.0f);
    }
  }
  CalibrationRun run;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::vector<cv::Point3f>> object_points;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty()) {
      throw VisionError("calibration image " + std::to_string(i) + " is empty");
    }
    if (images[i].size() != size) {
      throw VisionError("calibration images differ in size (" + std::to_string(size.width) + "x" +
                        std::to_string(size.height) + " and " + std::to_string(images[i].cols) +
                        "x" + std::to_string(images[i].rows) + ")");
    }
    std::vector<cv::Point2f> corners;
    const bool found = find_chessboard(images[i], board, &corners);
    run.board_found.push_back(found);
    if (found) {
      image_points.push_back(corners);
      object_points.push_back(object);
    }
  }
  const int found = static_cast<int>(image_points.size());
  if (found < options.min_views) {
    throw VisionError("board " + std::to_string(board.inner_cols) + "x" +
                      std::to_string(board.inner_rows) + " found in " + std::to_string(found) +
                      " of " + std::to_string(images.size()) + " images; at least " +
                      std::to_string(options.min_views) + " needed");
  }
  int flags = 0;
  if (options.fix_k3) {
    flags |= cv::CALIB_FIX_K3;
  }
  if (options.fix_tangential) {
    flags |= cv::CALIB_ZERO_TANGENT_DIST;
  }
  cv::Mat K, D, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_in, std_ex;
  run.rms_px = cv::calibrateCamera(object_points, image_points, size, K, D, rvecs, tvecs, std_in,
                                   std_ex, per_view, flags);
  run.views_used = found;
  run.per_view_rms_px.assign(per_view.begin<double>(), per_view.end<double>());
  if (!(std::isfinite(run.rms_px) && run.rms_px <= options.max_rms_px)) {
    std::ostringstream s;
    s << "calibration RMS reprojection error " << run.rms_px << " px exceeds " << options.max_rms_px
      << " px: wrong board size, blurred or moving board?";
    throw VisionError(s.str());
  }
  run.calibration.width_px = size.width;
  run.calibration.height_px = size.height;
  run.calibration.camera_matrix = cv::Matx33d(K);
  D = D.reshape(1, 1);
  run.calibration.distortion.assign(D.begin<double>(), D.end<double>());
  run.calibration.validate();
  return run;
}

}  // namespace tp::vision
