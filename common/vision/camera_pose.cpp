#include "vision/camera_pose.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/calib3d.hpp>

namespace tp::vision {

void CameraPoseParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "min_fixed_tags", &min_fixed_tags, "-", 1, 100,
        "fewer visible fixed tags give no fresh camera pose")
      .add(p + "max_rms_reprojection_px", &max_rms_reprojection_px, "px", 0.01, 100.0,
           "RMS fixed-tag reprojection error above which the camera pose is rejected")
      .add(p + "max_point_reprojection_px", &max_point_reprojection_px, "px", 0.01, 1000.0,
           "worst single fixed-tag corner error allowed")
      .add(p + "drop_worst_tag", &drop_worst_tag,
           "retry without each fixed tag in turn when the fit fails the limits")
      .add(p + "min_corner_sigma_px", &min_corner_sigma_px, "px", 0.0, 10.0,
           "floor on the corner noise in the camera pose covariance");
}

void CameraPoseParams::validate() const {
  using tp::params::require;
  require(min_fixed_tags >= 1, "vision.camera_pose: min_fixed_tags must be at least 1");
  require(std::isfinite(max_rms_reprojection_px) && max_rms_reprojection_px > 0,
          "vision.camera_pose: max_rms_reprojection_px must be positive");
  require(std::isfinite(max_point_reprojection_px) &&
              max_point_reprojection_px >= max_rms_reprojection_px,
          "vision.camera_pose: max_point_reprojection_px must be at least "
          "max_rms_reprojection_px (the worst corner is never below the RMS)");
  require(std::isfinite(min_corner_sigma_px) && min_corner_sigma_px >= 0,
          "vision.camera_pose: min_corner_sigma_px must be >= 0");
}

cv::Matx33d CameraPose::rotation() const {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  return R;
}

cv::Vec3d CameraPose::position_world() const {
  return -(rotation().t() * tvec);
}

double CameraPose::tilt_rad() const {
  // The optical axis in the world frame is the third row of R; straight down is -z.
  const cv::Matx33d R = rotation();
  const double c = std::clamp(-R(2, 2), -1.0, 1.0);
  return std::acos(c);
}

namespace {

struct Fit {
  bool solved = false;
  CameraPose pose;
};

struct TagPoints {
  int id;
  std::array<cv::Point3d, 4> world;
  std::array<cv::Point2d, 4> image;
};

Fit fit(const std::vector<const TagPoints*>& tags, const CameraCalibration& cal,
        const CameraPoseParams& params) {
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (const TagPoints* t : tags) {
    obj.insert(obj.end(), t->world.begin(), t->world.end());
    img.insert(img.end(), t->image.begin(), t->image.end());
  }
  Fit f;
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(obj, img, cal.camera_matrix, cal.distortion, rvec, tvec, false,
                      cv::SOLVEPNP_IPPE)) {
      return f;
    }
    cv::solvePnPRefineLM(obj, img, cal.camera_matrix, cal.distortion, rvec, tvec);
  } catch (const cv::Exception&) {
    return f;  // degenerate geometry (e.g. collinear points)
  }
  f.pose.rvec = cv::Vec3d(rvec.ptr<double>());
  f.pose.tvec = cv::Vec3d(tvec.ptr<double>());
  std::vector<cv::Point2d> proj;
  cv::Mat jac;
  cv::projectPoints(obj, f.pose.rvec, f.pose.tvec, cal.camera_matrix, cal.distortion, proj, jac);
  double ssr = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < img.size(); ++i) {
    const double e2 = (proj[i].x - img[i].x) * (proj[i].x - img[i].x) +
                      (proj[i].y - img[i].y) * (proj[i].y - img[i].y);
    ssr += e2;
    worst = std::max(worst, std::sqrt(e2));
  }
  const int n = static_cast<int>(img.size());
  f.pose.rms_reprojection_px = std::sqrt(ssr / n);
  f.pose.max_reprojection_px = worst;
  for (const TagPoints* t : tags) {
    f.pose.tag_ids.push_back(t->id);
  }
  // Covariance of (rvec, tvec): sigma^2 (J^T J)^-1, J the projection Jacobian of the extrinsics
  // (first six columns of projectPoints' Jacobian), sigma from the residual with a floor.
  const int dof = 2 * n - 6;
  const double s2_fit = dof > 0 ? ssr / dof : 0.0;
  f.pose.corner_sigma_px = std::sqrt(s2_fit);
  const double s2 = std::max(s2_fit, params.min_corner_sigma_px * params.min_corner_sigma_px);
  const cv::Mat J = jac.colRange(0, 6);
  cv::Mat info = J.t() * J;
  cv::Mat cov;
  if (cv::invert(info, cov, cv::DECOMP_CHOLESKY) == 0) {
    return f;  // singular: not solved
  }
  cov *= s2;
  f.pose.cov = cv::Matx66d(cov);
  bool finite = std::isfinite(f.pose.rms_reprojection_px);
  for (int i = 0; i < 36; ++i) {
    finite = finite && std::isfinite(f.pose.cov.val[i]);
  }
  for (int i = 0; i < 3; ++i) {
    finite = finite && std::isfinite(f.pose.rvec[i]) && std::isfinite(f.pose.tvec[i]);
  }
  // The tags face up: a camera below the bed plane is a mirror solution, never the truth.
  f.solved = finite && f.pose.position_world()[2] > 0.0;
  return f;
}

bool within(const Fit& f, const CameraPoseParams& p) {
  return f.solved && f.pose.rms_reprojection_px <= p.max_rms_reprojection_px &&
         f.pose.max_reprojection_px <= p.max_point_reprojection_px;
}

}  // namespace

CameraPoseResult estimate_camera_pose(const std::vector<Detection>& detections, const TagMap& map,
                                      const CameraCalibration& cal,
                                      const CameraPoseParams& params) {
  CameraPoseResult r;
  std::map<int, int> count;
  for (const auto& d : detections) {
    if (map.find_fixed(d.id)) {
      ++count[d.id];
    }
  }
  std::vector<TagPoints> tags;
  tags.reserve(detections.size());
  for (const auto& d : detections) {
    const FixedTag* t = map.find_fixed(d.id);
    if (!t) {
      continue;
    }
    if (count[d.id] > 1) {
      if (std::find(r.rejected_tag_ids.begin(), r.rejected_tag_ids.end(), d.id) ==
          r.rejected_tag_ids.end()) {
        r.rejected_tag_ids.push_back(d.id);
      }
      continue;
    }
    tags.push_back({d.id, t->corners_world(), d.corners_px});
  }
  const int n = static_cast<int>(tags.size());
  if (n == 0) {
    r.status = VisionStatus::kNoFixedTags;
    r.reason = "no fixed tag in view";
    return r;
  }
  if (n < params.min_fixed_tags) {
    r.status = VisionStatus::kTooFewFixedTags;
    r.reason = std::to_string(n) + " fixed tag(s) in view, " +
               std::to_string(params.min_fixed_tags) + " needed";
    return r;
  }
  std::vector<const TagPoints*> all;
  all.reserve(tags.size());
  for (const auto& t : tags) {
    all.push_back(&t);
  }
  Fit best = fit(all, cal, params);
  if (!within(best, params) && params.drop_worst_tag && n - 1 >= params.min_fixed_tags) {
    Fit trial_best;
    int dropped = -1;
    for (int skip = 0; skip < n; ++skip) {
      std::vector<const TagPoints*> some;
      for (int i = 0; i < n; ++i) {
        if (i != skip) {
          some.push_back(&tags[i]);
        }
      }
      Fit f = fit(some, cal, params);
      if (f.solved && (!trial_best.solved ||
                       f.pose.rms_reprojection_px < trial_best.pose.rms_reprojection_px)) {
        trial_best = f;
        dropped = tags[skip].id;
      }
    }
    if (within(trial_best, params)) {
      best = trial_best;
      r.rejected_tag_ids.push_back(dropped);
    }
  }
  if (!best.solved) {
    r.status = VisionStatus::kBadCameraPose;
    r.reason = "no camera pose fits the " + std::to_string(n) + " fixed tags";
    return r;
  }
  if (!within(best, params)) {
    std::ostringstream s;
    s.precision(3);
    s << "fixed-tag reprojection error " << best.pose.rms_reprojection_px << " px RMS, worst "
      << best.pose.max_reprojection_px << " px (limits " << params.max_rms_reprojection_px << ", "
      << params.max_point_reprojection_px
      << " px): wrong calibration, a moved tag or a wrong tag map";
    r.status = VisionStatus::kBadCameraPose;
    r.reason = s.str();
    r.pose = best.pose;
    return r;
  }
  r.status = VisionStatus::kOk;
  r.pose = best.pose;
  return r;
}

}  // namespace tp::vision
