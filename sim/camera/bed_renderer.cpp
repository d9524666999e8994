#include "sim/camera/bed_renderer.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/camera/image_effects.hpp"
#include "vision/tag_family.hpp"

namespace tp::camera_sim {

namespace tv = tp::vision;

namespace {

constexpr double kTexelM = 0.004;
constexpr double kTextureMarginM = 1.0;

float clamp01(double x) {
  return float(std::min(1.0, std::max(0.0, x)));
}

float bilinear(const cv::Mat1f& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const int xa = std::clamp(x0, 0, m.cols - 1), xb = std::clamp(x0 + 1, 0, m.cols - 1);
  const int ya = std::clamp(y0, 0, m.rows - 1), yb = std::clamp(y0 + 1, 0, m.rows - 1);
  return float((1 - fy) * ((1 - fx) * m(ya, xa) + fx * m(ya, xb)) +
               fy * ((1 - fx) * m(yb, xa) + fx * m(yb, xb)));
}

/// Unit-variance band-limited noise: white noise at 1/scale resolution, smoothly upsampled.
cv::Mat1f noise_layer(cv::RNG& rng, cv::Size size, int scale) {
  const cv::Size small((size.width + scale - 1) / scale + 2, (size.height + scale - 1) / scale + 2);
  cv::Mat1f n(small);
  rng.fill(n, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat1f up;
  if (scale == 1) {
    cv::GaussianBlur(n, up, cv::Size(0, 0), 0.7);
  } else {
    cv::resize(n, up, cv::Size(small.width * scale, small.height * scale), 0, 0, cv::INTER_CUBIC);
  }
  cv::Mat1f out = up(cv::Rect(0, 0, size.width, size.height)).clone();
  cv::Scalar mean, stdev;
  cv::meanStdDev(out, mean, stdev);
  out = (out - mean[0]) / std::max(stdev[0], 1e-6);
  return out;
}

}  // namespace

TagSampler::TagSampler(const std::string& family, int id, double size_m) {
  const tv::TagLayout t = tv::tag_layout(family, id);
  n_ = t.total_width;
  cell_m_ = size_m / t.width_at_border;
  half_extent_m_ = (0.5 * n_ + 1.0) * cell_m_;
  cv::Mat1f v;
  t.cells.convertTo(v, CV_32F, 1.0 / 255.0);
  // One padding cell round the bitmap: the value repeats the edge (so the printed edge keeps its
  // brightness up to the boundary), the mask falls to 0 (so the boundary is anti-aliased too).
  cv::copyMakeBorder(v, value_, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  mask_ = cv::Mat1f(n_ + 2, n_ + 2, 0.0f);
  mask_(cv::Rect(1, 1, n_, n_)).setTo(1.0f);
}

bool TagSampler::sample(double u, double v, double footprint_m, float* alpha, float* white) const {
  // Bitmap coordinates: cell i spans [i, i+1); rows run down the printed tag (v up).
  const double bx = u / cell_m_ + 0.5 * n_;
  const double by = 0.5 * n_ - v / cell_m_;
  // Padded, and shifted so that integers are cell centres (bilinear lookup).
  const double px = bx + 0.5, py = by + 0.5;
  if (px < 0 || py < 0 || px > n_ + 1 || py > n_ + 1) {
    *alpha = 0.0f;
    return false;
  }
  const double k = std::max(1.0, cell_m_ / std::max(footprint_m, 1e-9));
  // A bilinear lookup of a binary bitmap crosses 0.5 exactly on a cell edge and ramps over one
  // cell; stretching it by cells-per-pixel leaves a one-pixel ramp: an area-sampled edge.
  *alpha = clamp01(0.5 + (bilinear(mask_, px, py) - 0.5) * k);
  *white = clamp01(0.5 + (bilinear(value_, px, py) - 0.5) * k);
  return true;
}

BedRenderer::BedRenderer(const CameraSimParams& params, const tv::TagMap& map)
    : params_((params.validate(), params)),
      map_((map.validate(), map)),
      calibration_(params_.calibration()),
      pose_(params_.camera_pose()),
      rays_(calibration_),
      vehicle_tag_(map_.family, map_.vehicle_tag.id, map_.vehicle_tag.size_m) {
  R_wc_ = pose_.rotation().t();
  C_ = pose_.position_world();
  for (const auto& t : map_.fixed_tags) {
    fixed_.emplace_back(t, TagSampler(map_.family, t.id, t.size_m));
  }

  // Soil: fine grain, clods and large patches (4 mm, 2.4 cm, 20 cm), deterministic in the seed.
  const cv::Size tsize(
      static_cast<int>(std::ceil((map_.bed_length_m + 2 * kTextureMarginM) / kTexelM)),
      static_cast<int>(std::ceil((map_.bed_width_m + 2 * kTextureMarginM) / kTexelM)));
  cv::RNG rng(static_cast<std::uint64_t>(params_.seed) * 7919u + 17u);
  texture_ = 0.55f * noise_layer(rng, tsize, 1) + 0.6f * noise_layer(rng, tsize, 6) +
             0.55f * noise_layer(rng, tsize, 50);
  texture_ *= float(params_.soil_texture_std / std::sqrt(0.55 * 0.55 + 0.6 * 0.6 + 0.55 * 0.55));

  // The static scene, once.
  background_ = cv::Mat(calibration_.height_px, calibration_.width_px, CV_32F);
  const float black = float(params_.tag_black_grey), white = float(params_.tag_white_grey);
  cv::parallel_for_(cv::Range(0, background_.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* row = background_.ptr<float>(y);
      for (int x = 0; x < background_.cols; ++x) {
        const cv::Vec2f& n = rays_.at(x, y);
        const cv::Vec3d d = R_wc_ * cv::Vec3d(n[0], n[1], 1.0);
        if (d[2] > -1e-9) {
          row[x] = float(params_.floor_grey);
          continue;
        }
        const double t = -C_[2] / d[2];
        const double gx = C_[0] + t * d[0], gy = C_[1] + t * d[1];
        float val = ground(gx, gy);
        if (params_.draw_fixed_tags) {
          const double len = cv::norm(d);
          const double footprint = t * len / rays_.focal_px() / std::sqrt(-d[2] / len);
          for (const auto& [tag, sampler] : fixed_) {
            const double dx = gx - tag.x_m, dy = gy - tag.y_m;
            const double e = sampler.half_extent_m();
            if (std::abs(dx) > e * 1.5 || std::abs(dy) > e * 1.5) {
              continue;
            }
            const double c = std::cos(tag.yaw_rad), s = std::sin(tag.yaw_rad);
            float a = 0.0f, w = 0.0f;
            if (sampler.sample(c * dx + s * dy, -s * dx + c * dy, footprint, &a, &w)) {
              val = a * (black + (white - black) * w) + (1.0f - a) * val;
            }
          }
        }
        row[x] = val;
      }
    }
  });
}

float BedRenderer::ground(double x, double y) const {
  const float tex = bilinear(texture_, (x + kTextureMarginM) / kTexelM - 0.5,
                             (y + kTextureMarginM) / kTexelM - 0.5);
  const bool in_bed = x >= 0 && y >= 0 && x <= map_.bed_length_m && y <= map_.bed_width_m;
  return in_bed ? float(params_.soil_grey) + tex : float(params_.floor_grey) + 0.3f * tex;
}

cv::Point2d BedRenderer::project(const cv::Point3d& w) const {
  std::vector<cv::Point3d> in{w};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, pose_.rvec, pose_.tvec, calibration_.camera_matrix, calibration_.distortion,
                    out);
  return out[0];
}

void BedRenderer::draw_vehicle(cv::Mat& img, const tv::Pose2& v) const {
  const double L = params_.vehicle_length_m, W = params_.vehicle_width_m;
  const double H = params_.vehicle_height_m;
  const double cy = std::cos(v.yaw_rad), sy = std::sin(v.yaw_rad);
  // Window: the projected box corners, grown for the distortion's bending of its edges.
  std::vector<cv::Point3d> corners;
  for (double bx : {-0.5 * L, 0.5 * L}) {
    for (double by : {-0.5 * W, 0.5 * W}) {
      for (double bz : {0.0, H}) {
        corners.emplace_back(v.x_m + cy * bx - sy * by, v.y_m + sy * bx + cy * by, bz);
      }
    }
  }
  std::vector<cv::Point2d> px;
  cv::projectPoints(corners, pose_.rvec, pose_.tvec, calibration_.camera_matrix,
                    calibration_.distortion, px);
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& p : px) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const double grow = 4.0 + 0.05 * std::max(x1 - x0, y1 - y0);
  const cv::Rect image(0, 0, img.cols, img.rows);
  cv::Rect win(cv::Point(int(std::floor(x0 - grow)), int(std::floor(y0 - grow))),
               cv::Point(int(std::ceil(x1 + grow)) + 1, int(std::ceil(y1 + grow)) + 1));
  // A box whose projection is unreliable (corners far outside) is drawn over the whole image.
  if (!(x1 - x0 < 4.0 * img.cols && y1 - y0 < 4.0 * img.rows)) {
    win = image;
  }
  win &= image;
  if (win.empty()) {
    return;
  }

  const tv::VehicleTag& tag = map_.vehicle_tag;
  const double ct = std::cos(tag.yaw_offset_rad), st = std::sin(tag.yaw_offset_rad);
  const float black = float(params_.tag_black_grey), white = float(params_.tag_white_grey);
  const float top = float(params_.vehicle_grey);
  const cv::Vec3d o_w = C_ - cv::Vec3d(v.x_m, v.y_m, 0.0);
  const cv::Vec3d o(cy * o_w[0] + sy * o_w[1], -sy * o_w[0] + cy * o_w[1], o_w[2]);
  const double lo[3] = {-0.5 * L, -0.5 * W, 0.0}, hi[3] = {0.5 * L, 0.5 * W, H};
  for (int y = win.y; y < win.y + win.height; ++y) {
    float* row = img.ptr<float>(y);
    for (int x = win.x; x < win.x + win.width; ++x) {
      const cv::Vec2f& n = rays_.at(x, y);
      const cv::Vec3d dw = R_wc_ * cv::Vec3d(n[0], n[1], 1.0);
      cv::Vec3d d(cy * dw[0] + sy * dw[1], -sy * dw[0] + cy * dw[1], dw[2]);
      double tmin = -1e300, tmax = 1e300;
      int axis = -1;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          d[a] = 1e-12;
        }
        double t1 = (lo[a] - o[a]) / d[a], t2 = (hi[a] - o[a]) / d[a];
        if (t1 > t2) {
          std::swap(t1, t2);
        }
        if (t1 > tmin) {
          tmin = t1;
          axis = a;
        }
        tmax = std::min(tmax, t2);
      }
      if (!(tmax >= tmin && tmin > 0)) {
        continue;
      }
      if (axis != 2) {  // a side: lit less than the top
        row[x] = top * (axis == 0 ? 0.75f : 0.6f);
        continue;
      }
      float val = top;
      const double px_ = o[0] + tmin * d[0] - tag.offset_x_m;
      const double py_ = o[1] + tmin * d[1] - tag.offset_y_m;
      const double len = cv::norm(d);
      const double footprint = tmin * len / rays_.focal_px() / std::sqrt(std::abs(d[2]) / len);
      float a = 0.0f, w = 0.0f;
      if (vehicle_tag_.sample(ct * px_ + st * py_, -st * px_ + ct * py_, footprint, &a, &w)) {
        val = a * (black + (white - black) * w) + (1.0f - a) * val;
      }
      row[x] = val;
    }
  }
}

cv::Mat BedRenderer::render_radiance(const tv::Pose2& vehicle) const {
  cv::Mat img = background_.clone();
  if (params_.draw_vehicle) {
    draw_vehicle(img, vehicle);
  }
  return img;
}

cv::Mat BedRenderer::render(const tv::Pose2& vehicle, std::uint64_t frame_index) const {
  ImageEffects e;
  e.blur_length_px = params_.blur_length_px;
  e.blur_angle_rad = params_.blur_angle_rad;
  e.gain = params_.gain;
  e.offset_grey = params_.offset_grey;
  e.gain_jitter = params_.gain_jitter;
  e.offset_jitter_grey = params_.offset_jitter_grey;
  e.vignetting = params_.vignetting;
  e.noise_std = params_.noise_std;
  return apply_effects(render_radiance(vehicle), e, static_cast<std::uint64_t>(params_.seed),
                       frame_index);
}

}  // namespace tp::camera_sim
