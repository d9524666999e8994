// bench_vision_latency: end-to-end latency from frame capture to fused state, with vision in the
// loop. Starts the real vision stack (tp-plant at 1x real time, tp-camera-sim, tp-vision,
// tp-fusion, guidance, control, motor I/O; deploy/config/sim_vision.yaml) on its own domain, flies
// a mission with tp-station, and follows every vision fix to the first NavState that incorporates
// it. A program that prints figures, not a test.
//
// For each PoseFix (source vision, capture stamp c) it reports, in bus time:
//   capture -> frame received   the camera frame at this process (the simulated camera stamps a
//                               frame with the truth sample it renders, 20 Hz, so this holds that
//                               sample's age, the rendering and the 1 MiB transfer)
//   capture -> fix published    the vision service's own latency_s (grab, detect, pose, publish)
//   capture -> fix received     at this process (a subscriber like fusion)
//   capture -> fused stamp      stamp of the first NavState whose last accepted fix is c
//                               (includes the wait for fusion's next step at fusion.rate_hz)
//   capture -> fused received   that NavState received here (what guidance and control see)
// Receive times are taken in the DDS listener on the steady clock and mapped to bus time with
// the smallest (steady - bus) offset seen on the plant's clock topic: at 1x real time the plant
// paces bus time on the steady clock, so the two differ only by the clock sample's own delay.
//
//   bench_vision_latency [--mission FILE] [--out FILE.md]
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "../system/stack.hpp"
#include "bus/bus.hpp"
#include "bus/topics.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using Nanos = std::int64_t;

Nanos steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Stats {
  std::size_t n = 0;
  double p50 = NAN, p99 = NAN, max = NAN, mean = NAN;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  double sum = 0;
  for (double x : v) sum += x;
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  s.mean = sum / v.size();
  return s;
}

struct Received {
  Nanos steady;  // receive time in the listener [steady ns]
  Nanos stamp;   // hdr.stamp_ns
  double a = 0;  // PoseFix: latency_s; NavState: since_fix_s
  bool vision = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"end-to-end latency from frame capture to fused state (vision in the loop)"};
  std::string source = TP_SOURCE_DIR, build = TP_BUILD_DIR;
  std::string mission = "deploy/missions/lane_change_0p1.yaml", out;
  app.add_option("--mission", mission, "mission flown while measuring (relative to the repo)");
  app.add_option("--out", out, "also write the table as a Markdown fragment");
  app.add_option("--source-dir", source, "repository (for deploy/)");
  app.add_option("--build-dir", build, "build tree (for bin/)");
  TP_CLI_PARSE(app, argc, argv);
  setenv("TP_SOURCE_DIR", source.c_str(), 0);
  setenv("TP_BUILD_DIR", build.c_str(), 0);
  const std::string mission_path = mission.front() == '/' ? mission : source + "/" + mission;
  if (!std::ifstream(mission_path)) {
    std::fprintf(stderr, "bench_vision_latency: cannot open mission %s\n", mission_path.c_str());
    return 2;
  }

  std::printf("starting the vision stack at 1x real time (mission %s)...\n", mission.c_str());
  std::fflush(stdout);
  tp::systest::Stack stack("bench_vision_latency", mission_path, 1.0, {}, true);

  tp::bus::BusOptions bo;
  bo.domain_id = stack.domain();
  bo.profile_file = source + "/deploy/dds/trackpilot.xml";
  bo.name = "bench_vision_latency";
  tp::bus::Bus bus(bo);

  std::mutex m;
  std::vector<Received> fixes, navs, frames;
  std::atomic<Nanos> min_offset{INT64_MAX};  // steady - bus, smallest seen
  auto clock_r = bus.reader<tp::msg::Clock>(
      tp::bus::topic::kClock, tp::bus::qos::kClock, false, [&](fdds::DataReader* r) {
        tp::msg::Clock c;
        fdds::SampleInfo info;
        while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          const Nanos off = steady_ns() - c.hdr().stamp_ns();
          if (off < min_offset.load()) min_offset.store(off);
        }
      });
  auto frame_r = bus.reader<tp::msg::CameraFrame>(
      tp::bus::topic::kCameraFrame, tp::bus::qos::kFrames, false, [&](fdds::DataReader* r) {
        // A frame is too big for the listener thread's stack: keep one on the heap.
        static thread_local auto f = std::make_unique<tp::msg::CameraFrame>();
        fdds::SampleInfo info;
        while (r->take_next_sample(f.get(), &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          std::lock_guard<std::mutex> lk(m);
          frames.push_back({steady_ns(), f->hdr().stamp_ns(), 0, true});
        }
      });
  auto fix_r = bus.reader<tp::msg::PoseFix>(
      tp::bus::topic::kPoseFix, tp::bus::qos::kSensors, false, [&](fdds::DataReader* r) {
        tp::msg::PoseFix f;
        fdds::SampleInfo info;
        while (r->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          std::lock_guard<std::mutex> lk(m);
          fixes.push_back(
              {steady_ns(), f.hdr().stamp_ns(), f.latency_s(), f.source() == tp::msg::FIX_VISION});
        }
      });
  auto nav_r = bus.reader<tp::msg::NavState>(
      tp::bus::topic::kNavState, tp::bus::qos::kState, false, [&](fdds::DataReader* r) {
        tp::msg::NavState n;
        fdds::SampleInfo info;
        while (r->take_next_sample(&n, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data || !n.valid()) continue;
          std::lock_guard<std::mutex> lk(m);
          navs.push_back({steady_ns(), n.hdr().stamp_ns(), n.since_fix_s(), false});
        }
      });

  std::printf("flying the mission with tp-station (takes the mission's own time)...\n");
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = stack.station({"run", mission_path, "--out", stack.dir() + "/run"},
                               std::chrono::seconds(600));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nav_r.reset();
  fix_r.reset();
  frame_r.reset();
  clock_r.reset();
  if (rc != 0) {
    std::fprintf(
        stderr,
        "bench_vision_latency: the mission did not complete (station exit %d); logs in %s\n", rc,
        stack.dir().c_str());
    return 1;
  }

  // Match each vision fix to the first NavState whose last accepted fix is that capture.
  const Nanos off = min_offset.load();
  std::vector<double> to_frame_rx, to_pub, to_fix_rx, to_fused, to_fused_rx;
  for (const auto& f : frames)
    to_frame_rx.push_back(1e-6 * static_cast<double>(f.steady - off - f.stamp));
  std::size_t vision_fixes = 0, unmatched = 0;
  std::sort(navs.begin(), navs.end(),
            [](const Received& a, const Received& b) { return a.stamp < b.stamp; });
  for (const auto& f : fixes) {
    if (!f.vision) continue;
    ++vision_fixes;
    to_pub.push_back(1e3 * f.a);
    to_fix_rx.push_back(1e-6 * static_cast<double>(f.steady - off - f.stamp));
    const auto it = std::find_if(navs.begin(), navs.end(), [&](const Received& n) {
      const Nanos fix_stamp = n.stamp - static_cast<Nanos>(std::llround(n.a * 1e9));
      return n.stamp >= f.stamp && std::llabs(fix_stamp - f.stamp) < 100000;  // 0.1 ms
    });
    if (it == navs.end()) {
      ++unmatched;  // rejected by the gate, or superseded by a newer fix within one step
      continue;
    }
    to_fused.push_back(1e-6 * static_cast<double>(it->stamp - f.stamp));
    to_fused_rx.push_back(1e-6 * static_cast<double>(it->steady - off - f.stamp));
  }
  if (to_fused.empty()) {
    std::fprintf(stderr, "bench_vision_latency: no vision fix reached a fused state (%zu fixes)\n",
                 vision_fixes);
    return 1;
  }

  std::ostringstream t;
  t << "| stage (from frame capture) | n | p50 [ms] | p99 [ms] | max [ms] | mean [ms] |\n"
    << "|---|---:|---:|---:|---:|---:|\n";
  const auto row = [&](const char* name, const std::vector<double>& v) {
    const Stats s = stats(v);
    char line[200];
    std::snprintf(line, sizeof line, "| %s | %zu | %.1f | %.1f | %.1f | %.1f |\n", name, s.n, s.p50,
                  s.p99, s.max, s.mean);
    t << line;
  };
  row("frame received by a subscriber (all frames)", to_frame_rx);
  row("fix published (vision latency_s)", to_pub);
  row("fix received by a subscriber", to_fix_rx);
  row("fused state stamped (NavState incorporating it)", to_fused);
  row("fused state received by a subscriber", to_fused_rx);
  std::ostringstream notes;
  notes << "Settings: deploy/config/sim_vision.yaml (camera "
        << "1280x960 at 10 Hz, tag36h11, "
        << "decimate 2, 1 thread), fusion at 50 Hz, plant at 1x real time, mission " << mission
        << " (" << static_cast<int>(wall_s) << " s wall). " << vision_fixes << " vision fixes, "
        << to_fused.size() << " matched to a fused state, " << unmatched
        << " not (gated, or superseded by a newer fix before fusion's next step). "
        << "Receive times mapped to bus time with the smallest steady-bus offset seen on the clock "
           "topic.\n";
  std::printf("\n%s\n%s", t.str().c_str(), notes.str().c_str());
  if (!out.empty()) {
    std::ofstream o(out);
    o << "### Vision: frame capture to fused state\n\n" << t.str() << "\n" << notes.str();
    if (!o) {
      std::fprintf(stderr, "bench_vision_latency: cannot write %s\n", out.c_str());
      return 1;
    }
  }
  return 0;
}
