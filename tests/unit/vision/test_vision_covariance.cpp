// The fix covariance against the truth over noisy renders: with the default settings it is
// conservative (the 95 % ellipsoid holds the truth in at least 95 % of frames) without being
// useless; with the floors off it follows the real error (NEES near its expectation) because the
// corner noise comes from the fixed-tag residual of the same frame; and it grows with distance
// and shrinks with the tag's size in pixels.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/camera/bed_renderer.hpp"
#include "vision/pipeline.hpp"
#include "vision_test_util.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;
using tv::testing::kDeg;

namespace {

constexpr double kChi2_3dof_95 = 7.815;    // P(chi2_3 <= 7.815) = 0.95
constexpr double kChi2_2dof_2sigma = 4.0;  // the 2-sigma ellipse: P(chi2_2 <= 4) = 0.865

struct Stats {
  int fixes = 0;
  int in95 = 0;         // 3-dof NEES within the 95 % ellipsoid
  int in2sigma_xy = 0;  // position inside its 2-sigma ellipse
  double nees_sum = 0;
  double max_sd_m = 0;
};

Stats run(const tv::PipelineParams& pp, int frames) {
  const tv::TagMap map = tv::testing::deployed_tag_map();
  cs::CameraSimParams p;
  p.noise_std = 6.0;
  p.blur_length_px = 3.0;
  p.blur_angle_rad = 1.1;
  p.gain_jitter = 0.08;
  p.offset_jitter_grey = 8.0;
  p.seed = 5;
  const cs::BedRenderer renderer(p, map);
  tv::VisionPipeline pipeline(pp, map, renderer.calibration());
  Stats s;
  for (int k = 0; k < frames; ++k) {
    const tv::Pose2 truth{0.8 + std::fmod(0.83 * k, 4.4), 0.7 + std::fmod(0.61 * k, 2.3),
                          tv::wrap_angle_rad(0.77 * k)};
    const tv::FrameResult r = pipeline.process(renderer.render(truth, k));
    EXPECT_TRUE(r.ok()) << r.reason;
    if (!r.ok()) continue;
    ++s.fixes;
    const double e = tv::testing::nees(r.fix.pose, r.fix.cov, truth);
    s.nees_sum += e;
    if (e <= kChi2_3dof_95) ++s.in95;
    const cv::Matx22d P(r.fix.cov(0, 0), r.fix.cov(0, 1), r.fix.cov(1, 0), r.fix.cov(1, 1));
    const cv::Vec2d d(r.fix.pose.x_m - truth.x_m, r.fix.pose.y_m - truth.y_m);
    if ((d.t() * P.inv() * d)(0) <= kChi2_2dof_2sigma) ++s.in2sigma_xy;
    s.max_sd_m = std::max(s.max_sd_m, std::sqrt(std::max(r.fix.cov(0, 0), r.fix.cov(1, 1))));
  }
  std::printf(
      "%d fixes: mean NEES %.2f, in 95%% ellipsoid %d, in 2-sigma xy ellipse %d, "
      "largest position sd %.2f mm\n",
      s.fixes, s.nees_sum / s.fixes, s.in95, s.in2sigma_xy, s.max_sd_m * 1e3);
  return s;
}

}  // namespace

TEST(FixCovariance, DefaultsAreConservativeButUseful) {
  const Stats s = run(tv::PipelineParams{}, 30);
  ASSERT_EQ(s.fixes, 30);
  EXPECT_GE(s.in95, 29);         // >= 95 % inside the 95 % ellipsoid
  EXPECT_GE(s.in2sigma_xy, 27);  // and the 2-sigma position ellipse
  EXPECT_LT(s.max_sd_m, 0.005);  // yet a few millimetres, not a shrug
}

TEST(FixCovariance, WithoutTheFloorsItFollowsTheRealError) {
  tv::PipelineParams pp;
  pp.vehicle_pose.corner_sigma_px = 0.01;  // let the residuals set the corner noise
  pp.vehicle_pose.position_floor_std_m = 0.0;
  pp.vehicle_pose.yaw_floor_std_rad = 0.0;
  pp.camera_pose.min_corner_sigma_px = 0.0;
  const Stats s = run(pp, 30);
  ASSERT_EQ(s.fixes, 30);
  const double mean_nees = s.nees_sum / s.fixes;  // expectation 3 for a consistent estimate
  EXPECT_GT(mean_nees, 0.5);                      // not inflated
  EXPECT_LT(mean_nees, 6.0);                      // not overconfident
  EXPECT_GE(s.in2sigma_xy, 24);                   // 80 % (86.5 % expected)
}

TEST(FixCovariance, GrowsWithDistanceAndShrinksWithPixels) {
  const tv::TagMap map = tv::testing::deployed_tag_map();
  tv::PipelineParams pp;
  pp.vehicle_pose.include_camera_pose_covariance = false;  // the corner noise alone
  const auto sd_at = [&](int w, int h, const tv::Pose2& v) {
    cs::CameraSimParams p = cs::CameraSimParams{}.at_resolution(w, h);
    p.noise_std = 1.0;
    const cs::BedRenderer renderer(p, map);
    tv::VisionPipeline pipeline(pp, map, renderer.calibration());
    const tv::FrameResult r = pipeline.process(renderer.render(v, 0));
    EXPECT_TRUE(r.ok()) << r.reason;
    EXPECT_DOUBLE_EQ(r.fix.corner_sigma_px, 0.25);  // the floor dominates on clean frames
    return std::sqrt(r.fix.cov(0, 0) - std::pow(pp.vehicle_pose.position_floor_std_m, 2));
  };
  const tv::Pose2 centre{3.0, 1.85, 0.4};
  const double hi = sd_at(1280, 960, centre), lo = sd_at(640, 480, centre);
  // Half the pixels per metre: twice the metres per pixel of corner noise.
  EXPECT_NEAR(lo / hi, 2.0, 0.2);
  // Out at the bed's corner the tag is farther and seen obliquely: a larger sigma.
  const double corner = sd_at(1280, 960, {5.2, 3.0, 0.4});
  EXPECT_GT(corner, 1.05 * hi);
}
