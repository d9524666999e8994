// tp::camera_sim — parameters of the simulated overhead camera: intrinsics and lens distortion
// (OpenCV's model), where it hangs over the bed, what the scene looks like, and the image
// effects (noise, motion blur, brightness, contrast, vignetting).
#pragma once

#include <string>

#include "params/params.hpp"
#include "vision/calibration.hpp"
#include "vision/camera_pose.hpp"

namespace tp::camera_sim {

struct CameraSimParams {
  // --- intrinsics (the truth the renderer uses; a calibration should recover it) ----------
  int width_px = 1280;
  int height_px = 960;
  double hfov_rad = 1.24;  ///< horizontal field of view of the pinhole (before distortion) [rad]
  double fy_over_fx = 1.0;
  double cx_offset_px = 3.5;   ///< principal point right of the image centre [px]
  double cy_offset_px = -2.5;  ///< principal point below the image centre [px]
  double k1 = -0.12;           ///< OpenCV radial and tangential distortion coefficients
  double k2 = 0.03;
  double p1 = 0.0005;
  double p2 = -0.0003;
  double k3 = 0.0;
  // --- pose over the bed (world frame) -----------------------------------------------------
  double camera_x_m = 3.0;
  double camera_y_m = 1.85;
  double camera_z_m = 4.5;
  /// Looking straight down with image right along world +x at 0; turns the image CCW [rad].
  double camera_yaw_rad = 0.0;
  double camera_pitch_rad = 0.02;   ///< tilt about the image x axis [rad]
  double camera_roll_rad = -0.015;  ///< tilt about the image y axis [rad]
  // --- scene ---------------------------------------------------------------------------------
  double vehicle_length_m = 0.9;   ///< box along body x [m]
  double vehicle_width_m = 0.75;   ///< box along body y [m]
  double vehicle_height_m = 0.4;   ///< box top, where the vehicle tag lies [m]
  double soil_grey = 140.0;        ///< mean soil brightness [grey levels]
  double soil_texture_std = 22.0;  ///< soil texture contrast [grey levels]
  double floor_grey = 70.0;        ///< outside the bed [grey levels]
  double vehicle_grey = 60.0;      ///< the vehicle's top; its sides are darker [grey levels]
  double tag_black_grey = 25.0;    ///< printed black [grey levels]
  double tag_white_grey = 225.0;   ///< printed white [grey levels]
  bool draw_fixed_tags = true;
  bool draw_vehicle = true;
  // --- image effects ---------------------------------------------------------------------------
  double noise_std = 2.0;           ///< Gaussian sensor noise [grey levels]
  double blur_length_px = 0.0;      ///< motion blur length, 0 = none [px]
  double blur_angle_rad = 0.0;      ///< motion blur direction in the image, from +x toward +y [rad]
  double gain = 1.0;                ///< contrast: output = gain * radiance + offset
  double offset_grey = 0.0;         ///< brightness [grey levels]
  double gain_jitter = 0.0;         ///< per-frame relative std of the gain
  double offset_jitter_grey = 0.0;  ///< per-frame std of the offset [grey levels]
  double vignetting = 0.15;         ///< relative darkening at the image corners
  int seed = 1;                     ///< texture and noise; a frame is a function of (seed, index)

  void declare(tp::params::Registry& r, const std::string& prefix = "camera_sim.");
  /// Throws tp::params::ParamError naming the contradiction.
  void validate() const;

  /// The exact intrinsics and distortion of this camera (what a perfect calibration gives).
  tp::vision::CameraCalibration calibration() const;
  /// The exact camera pose (world to camera), zero covariance.
  tp::vision::CameraPose camera_pose() const;
  /// These parameters at another resolution with the same field of view and distortion.
  CameraSimParams at_resolution(int width_px, int height_px) const;
};

}  // namespace tp::camera_sim
