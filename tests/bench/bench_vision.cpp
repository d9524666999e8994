// bench_vision: per-frame time of the whole vision step (frame message -> grey image ->
// AprilTag detection -> camera pose -> vehicle pose -> PoseFix published on the bus) beside the
// bare AprilTag detector on the same frames, at 640x480, 1280x960 and 1920x1080. A program that
// prints figures, not a test. Frames come from the simulated camera (real tag bitmaps).
//
//   bench_vision [--frames N] [--threads T] [--decimate D]
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <vector>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "sim/camera/bed_renderer.hpp"
#include "vision/detector.hpp"
#include "vision/pipeline.hpp"
#include "vision/tag_map.hpp"

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Stats {
  double p50, p95, max, mean;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  return {at(0.5), at(0.95), v.back(), std::accumulate(v.begin(), v.end(), 0.0) / v.size()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vision step vs bare AprilTag detector"};
  int frames = 40, threads = 1;
  double decimate = 2.0;
  std::string source = TP_SOURCE_DIR;
  app.add_option("--frames", frames, "frames per resolution")->check(CLI::Range(5, 10000));
  app.add_option("--threads", threads, "detector threads")->check(CLI::Range(1, 16));
  app.add_option("--decimate", decimate, "detector quad_decimate")->check(CLI::Range(1.0, 8.0));
  app.add_option("--source-dir", source, "repository (for deploy/)");
  TP_CLI_PARSE(app, argc, argv);

  const auto map = tp::vision::load_tag_map(source + "/deploy/config/vision/tag_map.yaml");
  tp::bus::BusOptions bo;
  bo.domain_id = 230;
  bo.profile_file = source + "/deploy/dds/trackpilot.xml";
  bo.name = "bench_vision";
  tp::bus::Bus bus(bo);
  auto fix_w = bus.writer<tp::msg::PoseFix>(tp::bus::topic::kPoseFix, tp::bus::qos::kSensors);

  std::printf(
      "vision step vs bare detector; detector: %s, decimate %.1f, %d thread(s), %d frames\n",
      map.family.c_str(), decimate, threads, frames);
  std::printf("%-10s %9s %9s %9s %9s %9s %9s %10s %8s\n", "size", "det p50", "det p95", "step p50",
              "step p95", "step max", "overhead", "fixes", "fps p50");
  for (const auto& [w, h] :
       std::vector<std::pair<int, int>>{{640, 480}, {1280, 960}, {1920, 1080}}) {
    tp::camera_sim::CameraSimParams cp;
    cp.width_px = w;
    cp.height_px = h;
    const tp::camera_sim::BedRenderer renderer(cp, map);
    tp::vision::PipelineParams pp;
    pp.detector.family = map.family;
    pp.detector.decimate = decimate;
    pp.detector.threads = threads;
    tp::vision::VisionPipeline pipeline(pp, map, renderer.calibration());
    tp::vision::TagDetector bare(pp.detector);
    // Frames along a diagonal across the bed, rendered first (rendering is not timed).
    std::vector<tp::msg::CameraFrame> msgs(frames);
    std::vector<cv::Mat> greys;
    for (int i = 0; i < frames; ++i) {
      const double a = static_cast<double>(i) / frames;
      const cv::Mat img = renderer.render({0.8 + 4.4 * a, 0.8 + 2.1 * a, 0.3 * a}, i + 1);
      greys.push_back(img);
      msgs[i].width_px(w);
      msgs[i].height_px(h);
      msgs[i].data().assign(img.data, img.data + img.total());
    }
    std::vector<double> det_ms, step_ms;
    int fixes = 0;
    for (int i = 0; i < frames; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      const auto d = bare.detect(greys[i]);
      det_ms.push_back(ms_since(t0));
      (void)d;
      // The whole step as tp-vision does it: frame message -> image -> pipeline -> publish.
      t0 = std::chrono::steady_clock::now();
      const auto& m = msgs[i];
      cv::Mat frame = cv::Mat(static_cast<int>(m.height_px()), static_cast<int>(m.width_px()),
                              CV_8UC1, const_cast<std::uint8_t*>(m.data().data()))
                          .clone();
      const auto r = pipeline.process(frame);
      if (r.ok()) {
        ++fixes;
        tp::msg::PoseFix f;
        f.pose().x_m(r.fix.pose.x_m);
        f.pose().y_m(r.fix.pose.y_m);
        f.pose().yaw_rad(r.fix.pose.yaw_rad);
        f.source(tp::msg::FIX_VISION);
        fix_w->publish(f, i);
      }
      step_ms.push_back(ms_since(t0));
    }
    const Stats d = stats(det_ms), s = stats(step_ms);
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", w, h);
    std::printf("%-10s %8.2fms %8.2fms %8.2fms %8.2fms %8.2fms %8.1f%% %6d/%-3d %8.1f\n", size,
                d.p50, d.p95, s.p50, s.p95, s.max, 100.0 * (s.p50 - d.p50) / d.p50, fixes, frames,
                1000.0 / s.p50);
  }
  return 0;
}
