// tp-vision: AprilTag localisation. Each frame: take the newest frame, detect the tags, estimate
// the camera pose from the fixed tags and the vehicle pose from the vehicle tag on its known
// level plane, publish a pose fix stamped with the capture time (and its latency), and health
// that says why there is no fix when there is none.
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "frame_source.hpp"
#include "vision/calibration.hpp"
#include "vision/pipeline.hpp"
#include "vision/tag_map.hpp"

namespace {

struct VisionConfig {
  tp::vision::PipelineParams pipeline;
  std::string source = "bus";
  std::string tag_map_file = "vision/tag_map.yaml";
  std::string calibration_file = "vision/sim_camera_1280x960.yaml";
  double folder_rate_hz = 10.0;
  double stale_warn_s = 2.0;

  void declare(tp::params::Registry& r) {
    pipeline.declare(r, "vision.");
    r.add("vision.source", &source,
          "frames: bus (simulated camera topic), a video device number, a video file, an image "
          "folder or a stream URL")
        .add("vision.tag_map_file", &tag_map_file,
             "fixed and vehicle tags (YAML), relative to the config")
        .add("vision.calibration_file", &calibration_file,
             "camera intrinsics and distortion (OpenCV FileStorage), relative to the config")
        .add("vision.folder_rate_hz", &folder_rate_hz, "Hz", 0.1, 1000,
             "frame rate of an image folder")
        .add("vision.stale_warn_s", &stale_warn_s, "s", 0.1, 600,
             "warn when no frame came for this long");
  }
};

class VisionNode {
 public:
  VisionNode(tp::bus::ServiceContext& ctx, const VisionConfig& c, tp::vision::TagMap map,
             tp::vision::CameraCalibration cal)
      : ctx_(ctx),
        c_(c),
        pipeline_(c.pipeline, std::move(map), std::move(cal)),
        health_(ctx.bus, ctx.service) {
    fix_w_ = ctx.bus.writer<tp::msg::PoseFix>(tp::bus::topic::kPoseFix, tp::bus::qos::kSensors);
    source_ = tp::vision_service::open_source(c.source, ctx.bus, ctx.clock, c.folder_rate_hz);
    std::cerr << "vision: frames from " << source_->describe() << "\n";
    health_.set(tp::msg::HEALTH_STARTING, "waiting for the first frame");
  }

  void run() {
    std::uint64_t frames = 0, fixes = 0;
    tp::time::Nanos last_frame = -1;
    while (!ctx_.stop.load()) {
      const auto frame = source_->next(200);
      const tp::time::Nanos now = std::max<tp::time::Nanos>(ctx_.clock.now(), 0);
      if (!frame) {
        if (source_->finished()) break;
        if (tp::bus::age_s(now, last_frame) > c_.stale_warn_s && now > 0) {
          health_.set(tp::msg::HEALTH_WARN, "no camera frames");
        }
        health_.step(now);
        continue;
      }
      ++frames;
      last_frame = now;
      const auto r = pipeline_.process(frame->image);
      if (r.ok()) {
        ++fixes;
        tp::msg::PoseFix f;
        f.pose().x_m(r.fix.pose.x_m);
        f.pose().y_m(r.fix.pose.y_m);
        f.pose().yaw_rad(r.fix.pose.yaw_rad);
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) f.cov()[i * 3 + j] = r.fix.cov(i, j);
        }
        f.source(tp::msg::FIX_VISION);
        const tp::time::Nanos published =
            std::max<tp::time::Nanos>(ctx_.clock.now(), frame->capture_ns);
        f.latency_s(tp::time::to_seconds(published - frame->capture_ns));
        fix_w_->publish(f, frame->capture_ns);
        health_.set(tp::msg::HEALTH_OK, "");
      } else {
        const bool fatal = r.status == tp::vision::VisionStatus::kBadCalibration ||
                           r.status == tp::vision::VisionStatus::kBadCameraPose;
        health_.set(fatal ? tp::msg::HEALTH_ERROR : tp::msg::HEALTH_WARN,
                    std::string("no fix: ") + tp::vision::to_string(r.status) + ": " + r.reason);
      }
      health_.step(now);
      if (frames % 200 == 0) {
        std::cerr << "vision: " << frames << " frames, " << fixes << " fixes, last "
                  << r.times.total_ms << " ms\n";
      }
    }
    std::cerr << "vision: " << frames << " frames, " << fixes << " fixes\n";
  }

 private:
  tp::bus::ServiceContext& ctx_;
  VisionConfig c_;
  tp::vision::VisionPipeline pipeline_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Writer<tp::msg::PoseFix>> fix_w_;
  std::unique_ptr<tp::vision_service::FrameSource> source_;
};

}  // namespace

int main(int argc, char** argv) {
  VisionConfig c;
  tp::params::Registry reg;
  c.declare(reg);
  tp::vision::TagMap map;
  tp::vision::CameraCalibration cal;
  tp::bus::ServiceSpec spec{
      "vision",
      "trackpilot AprilTag vision localisation",
      [&] {
        c.pipeline.validate();
        const auto dir = tp::bus::config_dir();
        try {
          map = tp::vision::load_tag_map(tp::config::resolve_path(c.tag_map_file, dir));
        } catch (const std::exception& e) {
          throw tp::params::ParamError(std::string("vision.tag_map_file: ") + e.what());
        }
        try {
          cal = tp::vision::load_calibration(tp::config::resolve_path(c.calibration_file, dir));
        } catch (const std::exception& e) {
          throw tp::params::ParamError(std::string("vision.calibration_file: ") + e.what());
        }
      },
      {}};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    VisionNode node(ctx, c, map, cal);
    node.run();
  });
}
