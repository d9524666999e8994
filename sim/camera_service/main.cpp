// tp-camera-sim: the simulated overhead camera. At camera.rate_hz of bus time it renders what the
// camera sees with the vehicle at the plant's true pose (real AprilTag bitmaps, lens distortion,
// noise, blur, lighting) and publishes the frame on the bus, stamped with the capture time.
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "sim/camera/bed_renderer.hpp"
#include "vision/calibration.hpp"
#include "vision/tag_map.hpp"

namespace {

struct CameraServiceConfig {
  tp::camera_sim::CameraSimParams camera;
  std::string tag_map_file = "vision/tag_map.yaml";
  std::string camera_id = "overhead";
  double rate_hz = 10.0;
  double truth_timeout_s = 0.5;

  void declare(tp::params::Registry& r) {
    camera.declare(r, "camera_sim.");
    r.add("camera_sim.tag_map_file", &tag_map_file, "tags to draw (YAML), relative to the config")
        .add("camera_sim.camera_id", &camera_id, "camera id in the frame topic")
        .add("camera_sim.rate_hz", &rate_hz, "Hz", 0.1, 120, "frame rate in bus time")
        .add("camera_sim.truth_timeout_s", &truth_timeout_s, "s", 0.01, 10,
             "no frame is rendered from a truth older than this");
  }
};

class CameraNode {
 public:
  CameraNode(tp::bus::ServiceContext& ctx, const CameraServiceConfig& c,
             const tp::vision::TagMap& map)
      : ctx_(ctx), c_(c), renderer_(c.camera, map), health_(ctx.bus, ctx.service) {
    truth_r_ = ctx.bus.reader<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth,
                                                   tp::bus::qos::kState, false);
    frame_w_ =
        ctx.bus.writer<tp::msg::CameraFrame>(tp::bus::topic::kCameraFrame, tp::bus::qos::kFrames);
    frame_.camera_id(c.camera_id);
    frame_.encoding(tp::msg::ENC_MONO8);
  }

  void run() {
    tp::bus::run_periodic(ctx_.clock, tp::time::from_seconds(1.0 / c_.rate_hz), ctx_.stop,
                          [&](tp::time::Nanos now) { step(now); });
  }

 private:
  void step(tp::time::Nanos now) {
    for (auto& t : truth_r_->take()) {
      if (t.vehicle_id().to_string() == ctx_.bus.vehicle_id()) truth_ = t;
    }
    if (!truth_ || tp::bus::age_s(now, truth_->hdr().stamp_ns()) > c_.truth_timeout_s) {
      health_.set(tp::msg::HEALTH_WARN, "no fresh plant truth to render");
      health_.step(now);
      return;
    }
    const tp::vision::Pose2 pose{truth_->pose().x_m(), truth_->pose().y_m(),
                                 truth_->pose().yaw_rad()};
    const cv::Mat img = renderer_.render(pose, ++index_);
    frame_.width_px(static_cast<std::uint32_t>(img.cols));
    frame_.height_px(static_cast<std::uint32_t>(img.rows));
    frame_.data().assign(img.data, img.data + img.total());
    frame_w_->publish(frame_, truth_->hdr().stamp_ns());
    health_.set(tp::msg::HEALTH_OK, "");
    health_.step(now);
  }

  tp::bus::ServiceContext& ctx_;
  CameraServiceConfig c_;
  tp::camera_sim::BedRenderer renderer_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Reader<tp::msg::PlantTruth>> truth_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::CameraFrame>> frame_w_;
  std::optional<tp::msg::PlantTruth> truth_;
  tp::msg::CameraFrame frame_;
  std::uint64_t index_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CameraServiceConfig c;
  tp::params::Registry reg;
  c.declare(reg);
  tp::vision::TagMap map;
  std::string write_calibration;
  tp::bus::ServiceSpec spec{
      "camera_sim", "trackpilot simulated overhead camera",
      [&] {
        c.camera.validate();
        try {
          map = tp::vision::load_tag_map(
              tp::config::resolve_path(c.tag_map_file, tp::bus::config_dir()));
        } catch (const std::exception& e) {
          throw tp::params::ParamError(std::string("camera_sim.tag_map_file: ") + e.what());
        }
      },
      [&](CLI::App& app) {
        app.add_option("--write-calibration", write_calibration,
                       "write the simulated camera's true calibration (OpenCV "
                       "format) to this file and exit");
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    if (!write_calibration.empty()) {
      const tp::camera_sim::BedRenderer r(c.camera, map);
      tp::vision::save_calibration(write_calibration, r.calibration());
      std::cerr << "camera_sim: wrote " << write_calibration << "\n";
      return;
    }
    CameraNode node(ctx, c, map);
    node.run();
  });
}
