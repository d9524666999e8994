// tp::vision — camera intrinsics and lens distortion in OpenCV's own calibration file format
// (cv::FileStorage YAML/XML with image_width, image_height, camera_matrix,
// distortion_coefficients, as OpenCV's calibration sample writes them), checked before use.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace tp::vision {

/// Pinhole intrinsics + OpenCV distortion (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]).
struct CameraCalibration {
  int width_px = 0;
  int height_px = 0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  ///< [fx 0 cx; 0 fy cy; 0 0 1] [px]
  std::vector<double> distortion;                  ///< 0, 4, 5, 8, 12 or 14 coefficients

  double fx() const { return camera_matrix(0, 0); }
  double fy() const { return camera_matrix(1, 1); }
  double cx() const { return camera_matrix(0, 2); }
  double cy() const { return camera_matrix(1, 2); }

  /// Throws VisionError naming the fault: non-finite values, non-positive focal lengths, a
  /// principal point outside the image, a malformed matrix, a distortion count OpenCV does not
  /// know, or a distortion that does not invert over the image (corrupted coefficients).
  void validate() const;
  /// Throws VisionError "calibration is for 1280x960 but the frame is 640x480" on a mismatch.
  void check_frame_size(int width_px, int height_px) const;

  /// Undistorted normalised image coordinates (x/z, y/z in the camera frame) of pixels.
  std::vector<cv::Point2d> undistort(const std::vector<cv::Point2d>& pixels) const;
};

/// Extra facts a calibration run records next to the intrinsics (all optional).
struct CalibrationInfo {
  int views = 0;                    ///< "nframes"
  int board_cols = 0;               ///< inner corners per row ("board_width")
  int board_rows = 0;               ///< inner corners per column ("board_height")
  double square_m = 0.0;            ///< "square_size"
  double rms_reprojection_px = -1;  ///< "avg_reprojection_error"; < 0: not written
};

/// Reads an OpenCV calibration file (.yaml/.yml/.xml/.json) and validates it.
/// Throws VisionError naming the file and the fault (missing key, bad value, unreadable file).
CameraCalibration load_calibration(const std::string& path);

/// Writes `c` (validated first) in the format load_calibration and OpenCV's sample read.
void save_calibration(const std::string& path, const CameraCalibration& c,
                      const CalibrationInfo& info = {});

}  // namespace tp::vision
