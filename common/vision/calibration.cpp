#include "vision/calibration.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "vision/types.hpp"

namespace tp::vision {

namespace {

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50,
                                          1e-12);

}  // namespace

void CameraCalibration::validate() const {
  if (width_px <= 0 || height_px <= 0) {
    throw VisionError("calibration image size " + size_text(width_px, height_px) +
                      " is not positive");
  }
  const cv::Matx33d& K = camera_matrix;
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(K.val[i])) {
      throw VisionError("calibration camera_matrix is not finite");
    }
  }
  if (!(fx() > 0.0) || !(fy() > 0.0)) {
    std::ostringstream s;
    s << "calibration focal lengths must be positive (fx " << fx() << ", fy " << fy() << ")";
    throw VisionError(s.str());
  }
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0 ||
      std::abs(K(0, 1)) > 1e-6 * fx()) {
    throw VisionError("calibration camera_matrix must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  }
  const double aspect = fx() / fy();
  if (aspect < 0.5 || aspect > 2.0) {
    std::ostringstream s;
    s << "calibration fx/fy = " << aspect << " is implausible (pixels 2:1 or worse)";
    throw VisionError(s.str());
  }
  if (!(cx() >= 0.0 && cx() < width_px && cy() >= 0.0 && cy() < height_px)) {
    std::ostringstream s;
    s << "calibration principal point (" << cx() << ", " << cy() << ") lies outside the "
      << size_text(width_px, height_px) << " image";
    throw VisionError(s.str());
  }
  const std::size_t n = distortion.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14)) {
    throw VisionError("calibration has " + std::to_string(n) +
                      " distortion coefficients (OpenCV takes 4, 5, 8, 12 or 14)");
  }
  for (double d : distortion) {
    if (!std::isfinite(d)) {
      throw VisionError("calibration distortion_coefficients not finite");
    }
  }
  // Corrupted coefficients show as a distortion that does not invert: undistort the border and
  // distort it back; a usable model returns to the same pixel.
  std::vector<cv::Point2d> border;
  const int steps = 16;
  for (int i = 0; i <= steps; ++i) {
    const double u = (width_px - 1) * double(i) / steps;
    const double v = (height_px - 1) * double(i) / steps;
    border.push_back({u, 0.0});
    border.push_back({u, height_px - 1.0});
    border.push_back({0.0, v});
    border.push_back({width_px - 1.0, v});
  }
  const std::vector<cv::Point2d> norm = undistort(border);
  std::vector<cv::Point3d> rays;
  for (const auto& p : norm) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw VisionError("calibration distortion does not invert at the image border");
    }
    rays.push_back({p.x, p.y, 1.0});
  }
  std::vector<cv::Point2d> back;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix, distortion, back);
  double worst = 0.0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    const double e = std::hypot(back[i].x - border[i].x, back[i].y - border[i].y);
    worst = std::isfinite(e) ? std::max(worst, e) : 1e9;
  }
  if (worst > 0.05) {
    std::ostringstream s;
    s << "calibration distortion does not invert over the image (round trip off by " << worst
      << " px at the border): corrupted coefficients?";
    throw VisionError(s.str());
  }
}

void CameraCalibration::check_frame_size(int w, int h) const {
  if (w != width_px || h != height_px) {
    throw VisionError("calibration is for " + size_text(width_px, height_px) +
                      " but the frame is " + size_text(w, h));
  }
}

std::vector<cv::Point2d> CameraCalibration::undistort(const std::vector<cv::Point2d>& px) const {
  std::vector<cv::Point2d> out;
  if (px.empty()) {
    return out;
  }
  cv::undistortPoints(px, out, camera_matrix, distortion, cv::noArray(), cv::noArray(),
                      kUndistortCriteria);
  return out;
}

CameraCalibration load_calibration(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw VisionError(path + ": cannot open calibration file (no such file)");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) {
      throw VisionError(path + ": cannot open calibration file");
    }
  } catch (const cv::Exception& e) {
    throw VisionError(path + ": not an OpenCV calibration file (" + e.msg + ")");
  }
  CameraCalibration c;
  try {
    const auto need = [&](const char* key) {
      cv::FileNode n = fs[key];
      if (n.empty()) {
        throw VisionError(path + ": missing key '" + std::string(key) + "'");
      }
      return n;
    };
    c.width_px = static_cast<int>(need("image_width"));
    c.height_px = static_cast<int>(need("image_height"));
    cv::Mat K, D;
    need("camera_matrix") >> K;
    need("distortion_coefficients") >> D;
    if (K.rows != 3 || K.cols != 3) {
      throw VisionError(path + ": camera_matrix must be 3x3");
    }
    K.convertTo(K, CV_64F);
    c.camera_matrix = cv::Matx33d(K);
    if (!D.empty()) {
      if (D.rows != 1 && D.cols != 1) {
        throw VisionError(path + ": distortion_coefficients must be a vector");
      }
      D.convertTo(D, CV_64F);
      D = D.reshape(1, 1);
      c.distortion.assign(D.begin<double>(), D.end<double>());
    }
  } catch (const cv::Exception& e) {
    throw VisionError(path + ": malformed calibration file (" + e.msg + ")");
  }
  try {
    c.validate();
  } catch (const VisionError& e) {
    throw VisionError(path + ": " + e.what());
  }
  return c;
}

void save_calibration(const std::string& path, const CameraCalibration& c,
                      const CalibrationInfo& info) {
  c.validate();
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) {
      throw VisionError(path + ": cannot write calibration file");
    }
  } catch (const cv::Exception& e) {
    throw VisionError(path + ": cannot write calibration file (" + e.msg + ")");
  }
  if (info.views > 0) {
    fs << "nframes" << info.views;
  }
  fs << "image_width" << c.width_px << "image_height" << c.height_px;
  if (info.board_cols > 0 && info.board_rows > 0) {
    fs << "board_width" << info.board_cols << "board_height" << info.board_rows;
  }
  if (info.square_m > 0) {
    fs << "square_size" << info.square_m;
  }
  fs << "camera_matrix" << cv::Mat(c.camera_matrix);
  std::vector<double> d = c.distortion;
  if (d.empty()) {
    d.assign(5, 0.0);  // an empty matrix does not read back
  }
  fs << "distortion_coefficients" << cv::Mat(d, true);
  if (info.rms_reprojection_px >= 0) {
    fs << "avg_reprojection_error" << info.rms_reprojection_px;
  }
  fs.release();
}

}  // namespace tp::vision
