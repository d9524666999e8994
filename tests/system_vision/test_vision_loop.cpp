// Vision in the loop over Fast DDS: plant -> simulated camera (real AprilTag bitmaps) -> tp-vision
// (real AprilTag detection) -> fusion -> guidance -> control -> motor I/O -> plant, faster than
// real time. The plant publishes no synthetic fixes: every absolute fix comes from vision.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../system/stack.hpp"
#include "bus/bus.hpp"
#include "bus/topics.hpp"

using namespace std::chrono_literals;
using tp::systest::Stack;

namespace {
std::string logs(Stack& s) {
  std::string out;
  for (const char* n : {"station", "plant", "camera", "vision", "fusion", "guidance", "control"}) {
    out += std::string(n) + ":\n" + Stack::tail(s.dir() + "/" + n + ".log", 6);
  }
  return out;
}
}  // namespace

// Bound: the closed-loop lane-change bound over the bus (0.045 m) plus 0.02 m for what vision
// changes (fixes every ~0.1-0.3 s of bus time, 40-200 ms late, mm-level noise).
TEST(VisionLoop, LaneChangeWithVisionFixes) {
  const std::string m = tp::systest::source_dir() + "/deploy/missions/lane_change_0p1.yaml";
  Stack s("vision_loop", m, 2.0, {}, true);
  tp::bus::BusOptions o;
  o.domain_id = s.domain();
  o.profile_file = tp::systest::source_dir() + "/deploy/dds/trackpilot.xml";
  o.name = "systest";
  tp::bus::Bus bus(o);
  auto fix_r = bus.reader<tp::msg::PoseFix>(tp::bus::topic::kPoseFix, tp::bus::qos::kSensors);
  ASSERT_TRUE(fix_r->wait_matched(1, 30s)) << logs(s);
  const int rc = s.station({"run", m, "--out", s.dir() + "/run"}, 300s);
  ASSERT_EQ(rc, 0) << logs(s);
  const auto j = nlohmann::json::parse(std::ifstream(s.dir() + "/run/summary.json"));
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_LT(j["max_cross_track_m"].get<double>(), 0.065) << logs(s);
  EXPECT_LT(j["max_nav_error_m"].get<double>(), 0.05) << logs(s);
  int vision = 0, other = 0;
  std::string others;
  for (const auto& f : fix_r->take()) {
    if (f.source() == tp::msg::FIX_VISION) {
      ++vision;
    } else {
      ++other;
      if (others.size() < 200)
        others += std::to_string(f.source()) + "@" + std::to_string(f.hdr().stamp_ns()) + " ";
    }
  }
  EXPECT_GT(vision, 0) << "no vision fixes reached the bus";
  EXPECT_EQ(other, 0) << "fixes from another source: the plant's synthetic fixes are on: "
                      << others;
  EXPECT_TRUE(s.dead().empty()) << logs(s);
}
