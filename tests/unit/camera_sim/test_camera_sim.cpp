// The simulated overhead camera: parameters, the camera model against OpenCV's, real tag
// bitmaps where the geometry puts them, determinism, and the image effects.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "params/params.hpp"
#include "sim/camera/bed_renderer.hpp"
#include "sim/camera/camera_sim_params.hpp"
#include "sim/camera/image_effects.hpp"
#include "sim/camera/ray_map.hpp"
#include "vision/tag_family.hpp"
#include "vision/tag_map.hpp"

namespace tv = tp::vision;
namespace cs = tp::camera_sim;

namespace {

tv::TagMap deployed_map() {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return tv::load_tag_map(std::string(d ? d : ".") + "/deploy/config/vision/tag_map.yaml");
}

float at(const cv::Mat& img, const cv::Point2d& p) {
  cv::Mat patch;
  cv::getRectSubPix(img, cv::Size(1, 1), cv::Point2f(float(p.x), float(p.y)), patch, CV_32F);
  return patch.at<float>(0, 0);
}

}  // namespace

TEST(CameraSimParams, DefaultsValidateAndEveryMemberIsDeclared) {
  cs::CameraSimParams p;
  EXPECT_NO_THROW(p.validate());
  tp::params::Registry r;
  p.declare(r, "camera_sim.");
  EXPECT_EQ(r.names().size(), 37u);
  r.set("camera_sim.noise_std", "4.5");
  EXPECT_DOUBLE_EQ(p.noise_std, 4.5);
  EXPECT_THROW(r.set("camera_sim.width_px", "10"), tp::params::ParamError);
}

TEST(CameraSimParams, ContradictionsAreRejected) {
  cs::CameraSimParams p;
  p.camera_z_m = 0.5;  // below the vehicle top + 0.2 m
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.tag_white_grey = p.tag_black_grey + 5;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.cx_offset_px = 700;  // outside the 1280 px wide image
  EXPECT_THROW(p.validate(), tp::params::ParamError);
  p = {};
  p.k1 = 1.5;  // folds the image corners over
  p.k2 = -2.0;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
}

TEST(CameraSimParams, IntrinsicsAndPoseFollowTheParameters) {
  cs::CameraSimParams p;
  const tv::CameraCalibration c = p.calibration();
  EXPECT_NEAR(c.fx(), 640.0 / std::tan(0.62), 1e-9);
  EXPECT_NEAR(c.fy(), c.fx(), 1e-12);
  EXPECT_NEAR(c.cx(), 639.5 + 3.5, 1e-12);
  EXPECT_NEAR(c.cy(), 479.5 - 2.5, 1e-12);
  const tv::CameraPose pose = p.camera_pose();
  const cv::Vec3d C = pose.position_world();
  EXPECT_NEAR(C[0], 3.0, 1e-12);
  EXPECT_NEAR(C[1], 1.85, 1e-12);
  EXPECT_NEAR(C[2], 4.5, 1e-12);
  // Tilted by pitch about x then roll about y: the optical axis is cos(p) cos(r) from vertical.
  EXPECT_NEAR(std::cos(pose.tilt_rad()), std::cos(0.02) * std::cos(0.015), 1e-12);
  p.camera_pitch_rad = p.camera_roll_rad = 0.0;
  EXPECT_NEAR(p.camera_pose().tilt_rad(), 0.0, 1e-7);
  // Straight down, the world point below the camera lands on the principal point, and world +x
  // is image right, world +y image up.
  const tv::CameraPose down = p.camera_pose();
  std::vector<cv::Point3d> w{{3.0, 1.85, 0.0}, {3.5, 1.85, 0.0}, {3.0, 2.35, 0.0}};
  std::vector<cv::Point2d> px;
  cv::projectPoints(w, down.rvec, down.tvec, c.camera_matrix, std::vector<double>{}, px);
  EXPECT_NEAR(px[0].x, c.cx(), 1e-9);
  EXPECT_NEAR(px[0].y, c.cy(), 1e-9);
  EXPECT_NEAR(px[1].x - px[0].x, c.fx() * 0.5 / 4.5, 1e-9);
  EXPECT_NEAR(px[2].y - px[0].y, -c.fy() * 0.5 / 4.5, 1e-9);
  // Another resolution keeps the field of view.
  const cs::CameraSimParams hd = cs::CameraSimParams{}.at_resolution(1920, 1080);
  EXPECT_NEAR(hd.calibration().fx(), 1.5 * c.fx(), 1e-9);
  EXPECT_EQ(hd.calibration().height_px, 1080);
}

TEST(RayMap, InvertsOpenCvsDistortionModel) {
  const tv::CameraCalibration c = cs::CameraSimParams{}.calibration();
  const cs::RayMap rays(c);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> u(0, c.width_px - 1), v(0, c.height_px - 1);
  std::vector<cv::Point3d> pts;
  std::vector<cv::Point2d> pixels;
  for (int k = 0; k < 200; ++k) {
    const int x = k < 4 ? (k % 2) * (c.width_px - 1) : u(rng);  // the four corners too
    const int y = k < 4 ? (k / 2) * (c.height_px - 1) : v(rng);
    pixels.emplace_back(x, y);
    pts.emplace_back(rays.at(x, y)[0], rays.at(x, y)[1], 1.0);
  }
  std::vector<cv::Point2d> back;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.camera_matrix, c.distortion,
                    back);
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_NEAR(back[k].x, pixels[k].x, 1e-3);
    EXPECT_NEAR(back[k].y, pixels[k].y, 1e-3);
  }
  cv::Point2d und;
  ASSERT_TRUE(cs::undistort_normalized({0.6, -0.4}, c.distortion, &und));
  const cv::Point2d again = cs::distort_normalized(und, c.distortion);
  EXPECT_NEAR(again.x, 0.6, 1e-12);
  EXPECT_NEAR(again.y, -0.4, 1e-12);
  tv::CameraCalibration eight = c;
  eight.distortion.assign(8, 0.0);
  EXPECT_THROW(cs::RayMap{eight}, tv::VisionError);  // the rational model is not rendered
}

class Renderer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new tv::TagMap(deployed_map());
    cs::CameraSimParams p;
    p.noise_std = 0.0;
    p.vignetting = 0.0;
    clean_ = new cs::BedRenderer(p, *map_);
  }
  static void TearDownTestSuite() {
    delete clean_;
    delete map_;
  }
  static tv::TagMap* map_;
  static cs::BedRenderer* clean_;
};
tv::TagMap* Renderer::map_ = nullptr;
cs::BedRenderer* Renderer::clean_ = nullptr;

TEST_F(Renderer, TagsAreTheFamilysBitmapsWhereTheGeometryPutsThem) {
  // Every cell centre of the vehicle tag and of fixed tag 4 is as black or white as the
  // family's code says, seen through the full camera model.
  const tv::Pose2 vehicle{2.2, 2.5, 2.2};
  const cv::Mat img = clean_->render_radiance(vehicle);
  struct Tag {
    int id;
    double x, y, z, yaw, size;
  };
  const tv::Pose2 vt = tv::tag_pose_from_vehicle(map_->vehicle_tag, vehicle);
  const tv::FixedTag& f4 = *map_->find_fixed(4);
  for (const Tag& t : {Tag{0, vt.x_m, vt.y_m, 0.4, vt.yaw_rad, 0.3},
                       Tag{4, f4.x_m, f4.y_m, 0.0, f4.yaw_rad, f4.size_m}}) {
    const tv::TagLayout layout = tv::tag_layout(map_->family, t.id);
    const double cell = t.size / layout.width_at_border;
    int checked = 0;
    for (int r = 0; r < layout.total_width; ++r) {
      for (int c = 0; c < layout.total_width; ++c) {
        const double u = (c + 0.5 - 0.5 * layout.total_width) * cell;
        const double v = (0.5 * layout.total_width - r - 0.5) * cell;  // rows run down the print
        const cv::Point3d w(t.x + std::cos(t.yaw) * u - std::sin(t.yaw) * v,
                            t.y + std::sin(t.yaw) * u + std::cos(t.yaw) * v, t.z);
        const float g = at(img, clean_->project(w));
        if (layout.cells(r, c) == 255) {
          EXPECT_GT(g, 200.0f) << "tag " << t.id << " cell " << r << "," << c;
        } else {
          EXPECT_LT(g, 50.0f) << "tag " << t.id << " cell " << r << "," << c;
        }
        ++checked;
      }
    }
    EXPECT_EQ(checked, 100);
  }
}

TEST_F(Renderer, TheVehicleIsADarkBoxOnTheSoil) {
  const tv::Pose2 vehicle{3.0, 1.5, 0.0};
  const cv::Mat img = clean_->render_radiance(vehicle);
  // On the top, beside the tag: vehicle grey. On the soil, beyond the box: soil grey (textured).
  EXPECT_NEAR(at(img, clean_->project({3.4, 1.5, 0.4})), 60.0f, 1.0f);
  EXPECT_NEAR(at(img, clean_->project({3.0, 0.6, 0.0})), 140.0f, 80.0f);
  cv::Scalar mean, sd;
  const cv::Point2d soil = clean_->project({4.5, 2.5, 0.0});
  cv::meanStdDev(img(cv::Rect(int(soil.x), int(soil.y), 60, 60)), mean, sd);
  EXPECT_NEAR(mean[0], 140.0, 25.0);
  EXPECT_GT(sd[0], 4.0);  // texture, not a flat fill
  // Without the vehicle the same pixel is soil.
  cs::CameraSimParams p = clean_->params();
  p.draw_vehicle = false;
  const cs::BedRenderer empty(p, *map_);
  EXPECT_GT(at(empty.render_radiance(vehicle), clean_->project({3.4, 1.5, 0.0})), 70.0f);
}

TEST_F(Renderer, FramesAreDeterministicInSeedAndIndex) {
  cs::CameraSimParams p;
  p.noise_std = 3.0;
  p.gain_jitter = 0.05;
  const cs::BedRenderer a(p, *map_), b(p, *map_);
  const tv::Pose2 v{2.0, 2.0, 1.0};
  EXPECT_EQ(cv::norm(a.render(v, 7), b.render(v, 7), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.render(v, 7), a.render(v, 8), cv::NORM_L1), 0.0);
  p.seed = 2;
  const cs::BedRenderer c(p, *map_);
  EXPECT_GT(cv::norm(a.render(v, 7), c.render(v, 7), cv::NORM_L1), 0.0);
}

TEST_F(Renderer, NoiseGainAndOffsetAreWhatWasAskedFor) {
  const tv::Pose2 v{2.0, 2.0, 1.0};
  const cv::Mat clean8 = clean_->render(v, 0);
  cv::Mat clean;
  clean8.convertTo(clean, CV_32F);
  cs::CameraSimParams p = clean_->params();
  p.noise_std = 5.0;
  const cs::BedRenderer noisy(p, *map_);
  cv::Mat n;
  noisy.render(v, 0).convertTo(n, CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(n - clean, mean, sd);
  EXPECT_NEAR(sd[0], 5.0, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  p.noise_std = 0.0;
  p.gain = 0.5;
  p.offset_grey = 20.0;
  const cs::BedRenderer dim(p, *map_);
  cv::Mat d;
  dim.render(v, 0).convertTo(d, CV_32F);
  EXPECT_NEAR(cv::mean(d)[0], 0.5 * cv::mean(clean)[0] + 20.0, 0.6);
}

TEST(ImageEffects, MotionBlurIsALineOfTheGivenLength) {
  const cv::Mat k = cs::motion_blur_kernel(10.0, 0.0);
  EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-5);
  // A uniform line of length L has variance L^2 / 12 along it, none across.
  double mx = 0, my = 0, vx = 0, vy = 0;
  const double c = 0.5 * (k.cols - 1);
  for (int y = 0; y < k.rows; ++y) {
    for (int x = 0; x < k.cols; ++x) {
      const double w = k.at<float>(y, x);
      mx += w * (x - c);
      my += w * (y - c);
      vx += w * (x - c) * (x - c);
      vy += w * (y - c) * (y - c);
    }
  }
  EXPECT_NEAR(mx, 0.0, 1e-4);
  EXPECT_NEAR(my, 0.0, 1e-4);
  EXPECT_NEAR(vx, 100.0 / 12.0, 0.5);
  EXPECT_LT(vy, 1e-6);
  // At 90 degrees it runs along y.
  const cv::Mat kv = cs::motion_blur_kernel(10.0, M_PI / 2);
  EXPECT_NEAR(cv::sum(kv.col(kv.cols / 2))[0], 1.0, 1e-4);
}

TEST(Resolutions, AllFixedTagsAreInViewAtEachResolution) {
  const tv::TagMap map = deployed_map();
  for (const auto& [w, h] : {std::pair{640, 480}, {1280, 960}, {1920, 1080}}) {
    const cs::CameraSimParams p = cs::CameraSimParams{}.at_resolution(w, h);
    const cs::BedRenderer r(p, map);
    EXPECT_EQ(r.render({3.0, 1.85, 0.0}, 0).size(), cv::Size(w, h));
    for (const auto& t : map.fixed_tags) {
      for (const auto& c : t.corners_world()) {
        const cv::Point2d px = r.project(c);
        EXPECT_GT(px.x, 5.0) << w << "x" << h << " tag " << t.id;
        EXPECT_GT(px.y, 5.0) << w << "x" << h << " tag " << t.id;
        EXPECT_LT(px.x, w - 6.0) << w << "x" << h << " tag " << t.id;
        EXPECT_LT(px.y, h - 6.0) << w << "x" << h << " tag " << t.id;
      }
    }
  }
}
