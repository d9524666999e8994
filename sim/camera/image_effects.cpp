#include "sim/camera/image_effects.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace tp::camera_sim {

cv::Mat motion_blur_kernel(double length_px, double angle_rad) {
  const int half = static_cast<int>(std::ceil(0.5 * length_px)) + 1;
  const int size = 2 * half + 1;
  cv::Mat k(size, size, CV_32F, cv::Scalar(0));
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  const int steps = std::max(2, static_cast<int>(std::ceil(length_px * 8)));
  for (int i = 0; i <= steps; ++i) {
    const double t = (double(i) / steps - 0.5) * length_px;
    const double x = half + t * c, y = half + t * s;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    k.at<float>(y0, x0) += float((1 - fx) * (1 - fy));
    k.at<float>(y0, x0 + 1) += float(fx * (1 - fy));
    k.at<float>(y0 + 1, x0) += float((1 - fx) * fy);
    k.at<float>(y0 + 1, x0 + 1) += float(fx * fy);
  }
  k /= cv::sum(k)[0];
  return k;
}

cv::Mat apply_effects(const cv::Mat& radiance, const ImageEffects& e, std::uint64_t seed,
                      std::uint64_t frame_index) {
  CV_Assert(radiance.type() == CV_32F);
  cv::Mat img;
  if (e.blur_length_px > 0.5) {
    cv::filter2D(radiance, img, CV_32F, motion_blur_kernel(e.blur_length_px, e.blur_angle_rad),
                 cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  } else {
    img = radiance.clone();
  }
  // One generator per frame: the same (seed, frame) always gives the same image.
  cv::RNG rng(seed * 0x9E3779B97F4A7C15ull + frame_index * 0xBF58476D1CE4E5B9ull + 1);
  const double gain = e.gain * (1.0 + e.gain_jitter * rng.gaussian(1.0));
  const double offset = e.offset_grey + e.offset_jitter_grey * rng.gaussian(1.0);
  if (e.vignetting > 0) {
    const double cx = 0.5 * (img.cols - 1), cy = 0.5 * (img.rows - 1);
    const double r2max = cx * cx + cy * cy;
    for (int y = 0; y < img.rows; ++y) {
      float* row = img.ptr<float>(y);
      const double dy2 = (y - cy) * (y - cy);
      for (int x = 0; x < img.cols; ++x) {
        const double r2 = ((x - cx) * (x - cx) + dy2) / r2max;
        row[x] = float(row[x] * gain * (1.0 - e.vignetting * r2) + offset);
      }
    }
  } else {
    img.convertTo(img, CV_32F, gain, offset);
  }
  if (e.noise_std > 0) {
    cv::Mat noise(img.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, e.noise_std);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

}  // namespace tp::camera_sim
