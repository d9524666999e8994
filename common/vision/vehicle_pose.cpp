#include "vision/vehicle_pose.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

namespace tp::vision {

void VehiclePoseParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "corner_sigma_px", &corner_sigma_px, "px", 0.01, 10.0,
        "floor on the corner noise of a detection")
      .add(p + "border_margin_px", &border_margin_px, "px", 0.0, 100.0,
           "vehicle tag corners closer than this to the image edge give no fix")
      .add(p + "max_scale_error", &max_scale_error, "-", 0.001, 0.5,
           "largest relative error of the tag's size measured on its plane")
      .add(p + "max_fit_residual_px", &max_fit_residual_px, "px", 0.01, 50.0,
           "largest RMS corner misfit of the rigid fit")
      .add(p + "bed_margin_m", &bed_margin_m, "m", 0.0, 100.0,
           "fixes farther than this outside the bed are refused")
      .add(p + "position_floor_std_m", &position_floor_std_m, "m", 0.0, 1.0,
           "unmodelled position error added to the covariance")
      .add(p + "yaw_floor_std_rad", &yaw_floor_std_rad, "rad", 0.0, 1.0,
           "unmodelled yaw error added to the covariance")
      .add(p + "include_camera_pose_covariance", &include_camera_pose_covariance,
           "propagate the camera pose uncertainty into the fix covariance");
}

void VehiclePoseParams::validate() const {
  using tp::params::require;
  require(std::isfinite(corner_sigma_px) && corner_sigma_px > 0,
          "vision.vehicle_pose: corner_sigma_px must be positive (a zero covariance claims "
          "certainty)");
  require(std::isfinite(border_margin_px) && border_margin_px >= 0,
          "vision.vehicle_pose: border_margin_px must be >= 0");
  require(std::isfinite(max_scale_error) && max_scale_error > 0 && max_scale_error < 1,
          "vision.vehicle_pose: max_scale_error must be in (0, 1)");
  require(std::isfinite(max_fit_residual_px) && max_fit_residual_px > 0,
          "vision.vehicle_pose: max_fit_residual_px must be positive");
  require(std::isfinite(bed_margin_m) && bed_margin_m >= 0,
          "vision.vehicle_pose: bed_margin_m must be >= 0");
  require(std::isfinite(position_floor_std_m) && position_floor_std_m >= 0 &&
              std::isfinite(yaw_floor_std_rad) && yaw_floor_std_rad >= 0,
          "vision.vehicle_pose: the covariance floors must be >= 0");
}

namespace {

struct PlaneFit {
  Pose2 tag;
  double residual_m = 0.0;  // RMS corner misfit
  double scale = 1.0;
};

// The ray through normalised point n from camera centre C (world), direction Rt * (n, 1),
// meets z = z_m at C + s d; the rigid fit of the known layout to the four points is closed-form.
bool fit_on_plane(const std::array<cv::Point2d, 4>& n, const cv::Matx33d& Rt, const cv::Vec3d& C,
                  double z_m, double size_m, PlaneFit* out) {
  std::array<cv::Point2d, 4> p;
  cv::Point2d c(0, 0);
  for (int i = 0; i < 4; ++i) {
    const cv::Vec3d d = Rt * cv::Vec3d(n[i].x, n[i].y, 1.0);
    if (std::abs(d[2]) < 1e-9) {
      return false;
    }
    const double s = (z_m - C[2]) / d[2];
    if (!(std::isfinite(s) && s > 0.0)) {
      return false;
    }
    p[i] = {C[0] + s * d[0], C[1] + s * d[1]};
    c += p[i] * 0.25;
  }
  const auto q = tag_corners_local(size_m);
  double sxx = 0.0, sxy = 0.0, qq = 0.0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d r = p[i] - c;
    sxx += q[i].x * r.x + q[i].y * r.y;
    sxy += q[i].x * r.y - q[i].y * r.x;
    qq += q[i].dot(q[i]);
  }
  const double th = std::atan2(sxy, sxx);
  const double ct = std::cos(th), st = std::sin(th);
  double ssr = 0.0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d r = p[i] - c;
    const cv::Point2d m(ct * q[i].x - st * q[i].y, st * q[i].x + ct * q[i].y);
    ssr += (r - m).dot(r - m);
  }
  out->tag = {c.x, c.y, wrap_angle_rad(th)};
  out->residual_m = std::sqrt(ssr / 4.0);
  out->scale = std::hypot(sxx, sxy) / qq;
  return std::isfinite(out->residual_m) && std::isfinite(out->scale);
}

struct CameraGeometry {
  cv::Matx33d Rt;
  cv::Vec3d C;
};

CameraGeometry geometry(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  return {R.t(), -(R.t() * tvec)};
}

bool vehicle_from(const std::array<cv::Point2d, 4>& n, const CameraGeometry& g,
                  const VehicleTag& tag, Pose2* v) {
  PlaneFit f;
  if (!fit_on_plane(n, g.Rt, g.C, tag.z_m, tag.size_m, &f)) {
    return false;
  }
  *v = vehicle_pose_from_tag(tag, f.tag);
  return true;
}

cv::Vec3d difference(const Pose2& a, const Pose2& b) {
  return {a.x_m - b.x_m, a.y_m - b.y_m, wrap_angle_rad(a.yaw_rad - b.yaw_rad)};
}

VehiclePoseResult fail(VisionStatus s, const std::string& why) {
  VehiclePoseResult r;
  r.status = s;
  r.reason = why;
  return r;
}

}  // namespace

bool tag_pose_on_plane(const std::array<cv::Point2d, 4>& n, const CameraPose& camera, double z_m,
                       double size_m, Pose2* tag_pose, double* residual_m, double* scale_ratio) {
  const CameraGeometry g = geometry(camera.rvec, camera.tvec);
  PlaneFit f;
  if (!fit_on_plane(n, g.Rt, g.C, z_m, size_m, &f)) {
    return false;
  }
  if (tag_pose) {
    *tag_pose = f.tag;
  }
  if (residual_m) {
    *residual_m = f.residual_m;
  }
  if (scale_ratio) {
    *scale_ratio = f.scale;
  }
  return true;
}

VehiclePoseResult estimate_vehicle_pose(const Detection& det, const CameraPose& camera,
                                        const CameraCalibration& cal, const TagMap& map,
                                        const VehiclePoseParams& params) {
  const VehicleTag& tag = map.vehicle_tag;
  const double m = params.border_margin_px;
  for (const auto& c : det.corners_px) {
    if (c.x < m || c.y < m || c.x > cal.width_px - 1 - m || c.y > cal.height_px - 1 - m) {
      std::ostringstream s;
      s.precision(4);
      s << "vehicle tag corner (" << c.x << ", " << c.y << ") px is within " << m
        << " px of the image border: the tag may be cut off";
      return fail(VisionStatus::kVehicleTagAtBorder, s.str());
    }
  }
  // Undistort the corners and, for the Jacobian, each corner moved by +-h px along u and v.
  const double h = 0.25;
  std::vector<cv::Point2d> px;
  for (const auto& c : det.corners_px) {
    px.insert(px.end(), {c, c + cv::Point2d(h, 0), c - cv::Point2d(h, 0), c + cv::Point2d(0, h),
                         c - cv::Point2d(0, h)});
  }
  const std::vector<cv::Point2d> un = cal.undistort(px);
  std::array<cv::Point2d, 4> n;
  std::array<cv::Matx22d, 4> dn_du;  // d(normalised)/d(pixel) per corner
  for (std::size_t i = 0; i < 4; ++i) {
    const std::size_t b = 5 * i;
    n[i] = un[b];
    const cv::Point2d du = (un[b + 1] - un[b + 2]) / (2 * h);
    const cv::Point2d dv = (un[b + 3] - un[b + 4]) / (2 * h);
    dn_du[i] = cv::Matx22d(du.x, dv.x, du.y, dv.y);
  }
  const CameraGeometry g = geometry(camera.rvec, camera.tvec);
  PlaneFit f;
  if (!fit_on_plane(n, g.Rt, g.C, tag.z_m, tag.size_m, &f)) {
    return fail(VisionStatus::kVehicleTagInconsistent,
                "a vehicle tag corner ray does not meet the tag plane z = " +
                    std::to_string(tag.z_m) + " m in front of the camera");
  }
  VehicleFix fix;
  fix.tag_pose = f.tag;
  fix.pose = vehicle_pose_from_tag(tag, f.tag);
  fix.scale_ratio = f.scale;
  double edge_px = 0.0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d e = det.corners_px[(i + 1) % 4] - det.corners_px[i];
    edge_px += 0.25 * std::hypot(e.x, e.y);
  }
  fix.tag_size_px = edge_px;
  const cv::Vec3d centre(f.tag.x_m, f.tag.y_m, tag.z_m);
  fix.distance_m = cv::norm(centre - g.C);
  const double m_per_px = tag.size_m * f.scale / std::max(edge_px, 1e-9);
  fix.fit_residual_px = f.residual_m / m_per_px;

  if (std::abs(f.scale - 1.0) > params.max_scale_error) {
    std::ostringstream s;
    s.precision(3);
    s << "vehicle tag measures " << tag.size_m * f.scale << " m on the z = " << tag.z_m
      << " m plane but is " << tag.size_m
      << " m: wrong tag height or size, a bad camera pose, or a false detection";
    return fail(VisionStatus::kVehicleTagInconsistent, s.str());
  }
  if (fix.fit_residual_px > params.max_fit_residual_px) {
    std::ostringstream s;
    s.precision(3);
    s << "vehicle tag corners miss the known square by " << fix.fit_residual_px << " px RMS (limit "
      << params.max_fit_residual_px << " px): the tag is not level, blurred, or partly hidden";
    return fail(VisionStatus::kVehicleTagInconsistent, s.str());
  }
  const double bm = params.bed_margin_m;
  if (fix.pose.x_m < -bm || fix.pose.y_m < -bm || fix.pose.x_m > map.bed_length_m + bm ||
      fix.pose.y_m > map.bed_width_m + bm) {
    std::ostringstream s;
    s.precision(3);
    s << "vehicle fix (" << fix.pose.x_m << ", " << fix.pose.y_m << ") m lies more than " << bm
      << " m outside the " << map.bed_length_m << " x " << map.bed_width_m << " m bed";
    return fail(VisionStatus::kVehicleOutsideBed, s.str());
  }

  // Corner noise: the floor, or what the residuals say: this fit's (8 coordinates, 3 parameters)
  // and the camera pose fit's over the fixed tags in the same image (blur and noise alike).
  const double sigma_fit = fix.fit_residual_px * std::sqrt(4.0 / 5.0);
  fix.corner_sigma_px = std::max({params.corner_sigma_px, sigma_fit, camera.corner_sigma_px});

  // Jacobian of the pose over the normalised corners (numeric, the fit is closed-form and
  // cheap), chained with the undistortion's Jacobian to get d(pose)/d(pixel).
  cv::Matx<double, 3, 8> Jpx = cv::Matx<double, 3, 8>::zeros();
  const double hn = 1e-6;
  for (int i = 0; i < 4; ++i) {
    cv::Vec3d dn[2];
    for (int k = 0; k < 2; ++k) {
      auto np = n, nm = n;
      (k == 0 ? np[i].x : np[i].y) += hn;
      (k == 0 ? nm[i].x : nm[i].y) -= hn;
      Pose2 vp, vm;
      if (!vehicle_from(np, g, tag, &vp) || !vehicle_from(nm, g, tag, &vm)) {
        return fail(VisionStatus::kVehicleTagInconsistent,
                    "vehicle tag rays graze the tag plane: no stable fix");
      }
      dn[k] = difference(vp, vm) / (2 * hn);
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 2; ++c) {
        Jpx(r, 2 * i + c) = dn[0][r] * dn_du[i](0, c) + dn[1][r] * dn_du[i](1, c);
      }
    }
  }
  const double s2 = fix.corner_sigma_px * fix.corner_sigma_px;
  cv::Matx33d cov = s2 * (Jpx * Jpx.t());
  if (params.include_camera_pose_covariance) {
    cv::Matx<double, 3, 6> Jc;
    const double hc = 1e-6;
    for (int k = 0; k < 6; ++k) {
      cv::Vec3d rp = camera.rvec, rm = camera.rvec, tp = camera.tvec, tm = camera.tvec;
      if (k < 3) {
        rp[k] += hc;
        rm[k] -= hc;
      } else {
        tp[k - 3] += hc;
        tm[k - 3] -= hc;
      }
      Pose2 vp, vm;
      if (!vehicle_from(n, geometry(rp, tp), tag, &vp) ||
          !vehicle_from(n, geometry(rm, tm), tag, &vm)) {
        return fail(VisionStatus::kVehicleTagInconsistent,
                    "vehicle tag rays graze the tag plane: no stable fix");
      }
      const cv::Vec3d d = difference(vp, vm) / (2 * hc);
      for (int r = 0; r < 3; ++r) {
        Jc(r, k) = d[r];
      }
    }
    cov += Jc * camera.cov * Jc.t();
  }
  cov(0, 0) += params.position_floor_std_m * params.position_floor_std_m;
  cov(1, 1) += params.position_floor_std_m * params.position_floor_std_m;
  cov(2, 2) += params.yaw_floor_std_rad * params.yaw_floor_std_rad;
  cov = 0.5 * (cov + cov.t());
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(cov.val[i])) {
      return fail(VisionStatus::kVehicleTagInconsistent, "vehicle fix covariance is not finite");
    }
  }
  fix.cov = cov;
  VehiclePoseResult r;
  r.status = VisionStatus::kOk;
  r.fix = fix;
  return r;
}

}  // namespace tp::vision
