#include "sim/camera/camera_sim_params.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>

namespace tp::camera_sim {

void CameraSimParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "width_px", &width_px, "px", 64, 8192, "image width")
      .add(p + "height_px", &height_px, "px", 64, 8192, "image height")
      .add(p + "hfov_rad", &hfov_rad, "rad", 0.1, 2.8, "horizontal field of view of the pinhole")
      .add(p + "fy_over_fx", &fy_over_fx, "-", 0.5, 2.0, "pixel aspect ratio fy/fx")
      .add(p + "cx_offset_px", &cx_offset_px, "px", -1000.0, 1000.0,
           "principal point right of the image centre")
      .add(p + "cy_offset_px", &cy_offset_px, "px", -1000.0, 1000.0,
           "principal point below the image centre")
      .add(p + "k1", &k1, "-", -2.0, 2.0, "radial distortion k1")
      .add(p + "k2", &k2, "-", -2.0, 2.0, "radial distortion k2")
      .add(p + "p1", &p1, "-", -0.1, 0.1, "tangential distortion p1")
      .add(p + "p2", &p2, "-", -0.1, 0.1, "tangential distortion p2")
      .add(p + "k3", &k3, "-", -2.0, 2.0, "radial distortion k3")
      .add(p + "camera_x_m", &camera_x_m, "m", -100.0, 100.0, "camera centre, world x")
      .add(p + "camera_y_m", &camera_y_m, "m", -100.0, 100.0, "camera centre, world y")
      .add(p + "camera_z_m", &camera_z_m, "m", 0.5, 100.0, "camera centre height above the bed")
      .add(p + "camera_yaw_rad", &camera_yaw_rad, "rad", -M_PI, M_PI,
           "image rotation about the vertical (0: image right along world +x)")
      .add(p + "camera_pitch_rad", &camera_pitch_rad, "rad", -0.8, 0.8,
           "tilt about the image x axis")
      .add(p + "camera_roll_rad", &camera_roll_rad, "rad", -0.8, 0.8, "tilt about the image y axis")
      .add(p + "vehicle_length_m", &vehicle_length_m, "m", 0.05, 10.0, "vehicle box length")
      .add(p + "vehicle_width_m", &vehicle_width_m, "m", 0.05, 10.0, "vehicle box width")
      .add(p + "vehicle_height_m", &vehicle_height_m, "m", 0.0, 5.0,
           "vehicle box top, where its tag lies")
      .add(p + "soil_grey", &soil_grey, "grey levels", 0.0, 255.0, "mean soil brightness")
      .add(p + "soil_texture_std", &soil_texture_std, "grey levels", 0.0, 100.0,
           "soil texture contrast")
      .add(p + "floor_grey", &floor_grey, "grey levels", 0.0, 255.0, "outside the bed")
      .add(p + "vehicle_grey", &vehicle_grey, "grey levels", 0.0, 255.0, "vehicle top")
      .add(p + "tag_black_grey", &tag_black_grey, "grey levels", 0.0, 255.0, "printed black")
      .add(p + "tag_white_grey", &tag_white_grey, "grey levels", 0.0, 255.0, "printed white")
      .add(p + "draw_fixed_tags", &draw_fixed_tags, "draw the fixed tags")
      .add(p + "draw_vehicle", &draw_vehicle, "draw the vehicle and its tag")
      .add(p + "noise_std", &noise_std, "grey levels", 0.0, 100.0, "Gaussian sensor noise")
      .add(p + "blur_length_px", &blur_length_px, "px", 0.0, 200.0, "motion blur length")
      .add(p + "blur_angle_rad", &blur_angle_rad, "rad", -M_PI, M_PI,
           "motion blur direction in the image")
      .add(p + "gain", &gain, "-", 0.05, 10.0, "contrast: output = gain * radiance + offset")
      .add(p + "offset_grey", &offset_grey, "grey levels", -255.0, 255.0, "brightness offset")
      .add(p + "gain_jitter", &gain_jitter, "-", 0.0, 1.0, "per-frame relative std of the gain")
      .add(p + "offset_jitter_grey", &offset_jitter_grey, "grey levels", 0.0, 100.0,
           "per-frame std of the brightness offset")
      .add(p + "vignetting", &vignetting, "-", 0.0, 0.9, "relative darkening at the corners")
      .add(p + "seed", &seed, "-", 0, 2147483647, "seed of the texture and the noise");
}

void CameraSimParams::validate() const {
  using tp::params::require;
  require(width_px >= 64 && height_px >= 64, "camera_sim: the image must be at least 64x64");
  require(std::isfinite(hfov_rad) && hfov_rad > 0.1 && hfov_rad < 2.8,
          "camera_sim: hfov_rad must be in (0.1, 2.8)");
  require(std::abs(cx_offset_px) < 0.5 * width_px && std::abs(cy_offset_px) < 0.5 * height_px,
          "camera_sim: the principal point must lie inside the image");
  require(camera_z_m > vehicle_height_m + 0.2,
          "camera_sim: the camera must hang at least 0.2 m above the vehicle top");
  require(tag_white_grey > tag_black_grey + 20.0,
          "camera_sim: tag_white_grey must exceed tag_black_grey by at least 20 (else no tag "
          "can be decoded)");
  require(vehicle_length_m > 0 && vehicle_width_m > 0, "camera_sim: vehicle size must be > 0");
  require(std::isfinite(k1) && std::isfinite(k2) && std::isfinite(k3) && std::isfinite(p1) &&
              std::isfinite(p2),
          "camera_sim: distortion coefficients must be finite");
  // The distortion must stay invertible over the image (checked by the calibration itself).
  try {
    calibration().validate();
  } catch (const std::exception& e) {
    throw tp::params::ParamError(std::string("camera_sim: ") + e.what());
  }
}

tp::vision::CameraCalibration CameraSimParams::calibration() const {
  tp::vision::CameraCalibration c;
  c.width_px = width_px;
  c.height_px = height_px;
  const double fx = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  const double fy = fx * fy_over_fx;
  // Pixel centres at integer coordinates: the image centre is at (w-1)/2, (h-1)/2.
  c.camera_matrix = cv::Matx33d(fx, 0, 0.5 * (width_px - 1) + cx_offset_px, 0, fy,
                                0.5 * (height_px - 1) + cy_offset_px, 0, 0, 1);
  c.distortion = {k1, k2, p1, p2, k3};
  return c;
}

tp::vision::CameraPose CameraSimParams::camera_pose() const {
  // Camera axes in the world when looking straight down: x = +x, y = -y, z = -z; then the yaw
  // about the world vertical and the tilts about the camera's own axes.
  const cv::Matx33d down(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const double cy = std::cos(camera_yaw_rad), sy = std::sin(camera_yaw_rad);
  const cv::Matx33d yaw(cy, -sy, 0, sy, cy, 0, 0, 0, 1);
  const double cp = std::cos(camera_pitch_rad), sp = std::sin(camera_pitch_rad);
  const cv::Matx33d pitch(1, 0, 0, 0, cp, -sp, 0, sp, cp);
  const double cr = std::cos(camera_roll_rad), sr = std::sin(camera_roll_rad);
  const cv::Matx33d roll(cr, 0, sr, 0, 1, 0, -sr, 0, cr);
  const cv::Matx33d R_wc = yaw * down * pitch * roll;  // camera to world
  const cv::Matx33d R = R_wc.t();
  const cv::Vec3d C(camera_x_m, camera_y_m, camera_z_m);
  tp::vision::CameraPose pose;
  cv::Rodrigues(R, pose.rvec);
  pose.tvec = -(R * C);
  return pose;
}

CameraSimParams CameraSimParams::at_resolution(int w, int h) const {
  CameraSimParams p = *this;
  const double s = double(w) / width_px;
  p.width_px = w;
  p.height_px = h;
  p.cx_offset_px = cx_offset_px * s;
  p.cy_offset_px = cy_offset_px * s;
  return p;
}

}  // namespace tp::camera_sim
