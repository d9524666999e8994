// tp::camera_sim — what optics and sensor do to the scene radiance: motion blur, vignetting,
// gain and offset (with per-frame jitter), Gaussian noise and 8-bit quantisation.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace tp::camera_sim {

struct ImageEffects {
  double blur_length_px = 0.0;  ///< motion blur length [px], 0 = none
  double blur_angle_rad = 0.0;  ///< direction from image +x toward +y [rad]
  double gain = 1.0;
  double offset_grey = 0.0;
  double gain_jitter = 0.0;         ///< per-frame relative std of the gain
  double offset_jitter_grey = 0.0;  ///< per-frame std of the offset
  double vignetting = 0.0;          ///< relative darkening at the corners
  double noise_std = 0.0;           ///< [grey levels]
};

/// Normalised line kernel of the given length and angle, anti-aliased (odd size, CV_32F).
cv::Mat motion_blur_kernel(double length_px, double angle_rad);

/// Applies the effects to a CV_32F radiance image [grey levels] and returns CV_8UC1.
/// Deterministic in (seed, frame_index).
cv::Mat apply_effects(const cv::Mat& radiance, const ImageEffects& fx, std::uint64_t seed,
                      std::uint64_t frame_index);

}  // namespace tp::camera_sim
