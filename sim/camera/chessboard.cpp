#include "sim/camera/chessboard.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "sim/camera/image_effects.hpp"

namespace tp::camera_sim {

namespace {

double clamp(double x, double lo, double hi) {
  return std::min(hi, std::max(lo, x));
}

/// +1 / -1 by the parity of the square index, ramping to 0 across each grid line over `w`.
double parity_ramp(double u, double w) {
  const double f = std::floor(u);
  const double frac = u - f;
  const double dist = std::min(frac, 1.0 - frac);
  const double sign = (static_cast<long long>(f) % 2 == 0) ? 1.0 : -1.0;
  return sign * std::min(1.0, 2.0 * dist / w);
}

/// Coverage of the interval [a, b] at u, anti-aliased over `w`.
double inside(double u, double a, double b, double w) {
  return clamp(0.5 + std::min(u - a, b - u) / w, 0.0, 1.0);
}

}  // namespace

ChessboardRenderer::ChessboardRenderer(const tp::vision::CameraCalibration& calibration,
                                       const tp::vision::ChessboardSpec& board,
                                       const ChessboardScene& scene)
    : calibration_(calibration), board_(board), scene_(scene), rays_(calibration) {
  board_.validate();
}

std::vector<cv::Point2d> ChessboardRenderer::corners(const cv::Vec3d& rvec,
                                                     const cv::Vec3d& tvec) const {
  std::vector<cv::Point3d> obj;
  for (int r = 0; r < board_.inner_rows; ++r) {
    for (int c = 0; c < board_.inner_cols; ++c) {
      obj.emplace_back(c * board_.square_m, r * board_.square_m, 0.0);
    }
  }
  std::vector<cv::Point2d> px;
  cv::projectPoints(obj, rvec, tvec, calibration_.camera_matrix, calibration_.distortion, px);
  return px;
}

cv::Mat ChessboardRenderer::render(const cv::Vec3d& rvec, const cv::Vec3d& tvec,
                                   std::uint64_t seed) const {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  const cv::Vec3d normal(R(0, 2), R(1, 2), R(2, 2));  // board z in the camera frame
  const double plane_d = normal.dot(tvec);
  const double sq = board_.square_m;
  const double m = scene_.paper_margin_squares;
  const double cols = board_.inner_cols, rows = board_.inner_rows;
  cv::Mat img(calibration_.height_px, calibration_.width_px, CV_32F);
  for (int y = 0; y < img.rows; ++y) {
    float* row = img.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec2f& n = rays_.at(x, y);
      const cv::Vec3d d(n[0], n[1], 1.0);
      const double dn = normal.dot(d);
      double val = scene_.background_grey;
      if (std::abs(dn) > 1e-12) {
        const double t = plane_d / dn;
        if (t > 0) {
          const cv::Vec3d p = R.t() * (t * d - tvec);  // board frame [m]
          const double u = p[0] / sq, v = p[1] / sq;   // [squares]
          const double len = cv::norm(d);
          const double w =
              std::max(1e-6, t * len / rays_.focal_px() / std::sqrt(std::abs(dn) / len) / sq);
          // Squares span [-1, cols] x [-1, rows]; paper a margin beyond.
          const double checker = 0.5 + 0.5 * parity_ramp(u, w) * parity_ramp(v, w);
          const double squares = inside(u, -1.0, cols, w) * inside(v, -1.0, rows, w);
          const double paper = inside(u, -1.0 - m, cols + m, w) * inside(v, -1.0 - m, rows + m, w);
          const double b = scene_.black_grey, wh = scene_.white_grey;
          const double board_val = squares * (b + (wh - b) * checker) + (1.0 - squares) * wh;
          val = paper * board_val + (1.0 - paper) * scene_.background_grey;
        }
      }
      row[x] = float(val);
    }
  }
  ImageEffects e;
  e.noise_std = scene_.noise_std;
  return apply_effects(img, e, seed, 0);
}

}  // namespace tp::camera_sim
