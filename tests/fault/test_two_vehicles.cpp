// Two simulated vehicles, va and vb, on one DDS domain (one host, the system clock at 1x), each
// flown by its own station: each completes within its single-vehicle bound, and every service of
// each vehicle ignores (and counts) the other vehicle's samples, which it sees in thousands.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "rig.hpp"

using namespace std::chrono_literals;
using tp::fault::Rig;
using tp::fault::RigOptions;

namespace {

nlohmann::json summary(const Rig& r) {
  std::ifstream f(r.dir() + "/run/summary.json");
  if (!f.good()) return {};
  return nlohmann::json::parse(f, nullptr, false);
}

TEST(TwoVehicles, EachFliesItsOwnMissionAndIgnoresTheOther) {
  RigOptions a;
  a.vehicle_id = "va";
  a.mission = "lane_change_0p1";
  auto pa = std::make_unique<Rig>("TwoVehicles_va", a);
  Rig& va = *pa;
  RigOptions b;
  b.vehicle_id = "vb";
  b.mission = "double_lane_change_0p1";
  b.domain = va.domain();
  auto pb = std::make_unique<Rig>("TwoVehicles_vb", b);
  Rig& vb = *pb;
  va.start();
  vb.start();
  ASSERT_TRUE(va.wait_ready(60s)) << va.logs();
  ASSERT_TRUE(vb.wait_ready(60s)) << vb.logs();
  auto ra = va.station({"run", va.mission_file(), "--out", va.dir() + "/run"}, "station.log");
  auto rb = vb.station({"run", vb.mission_file(), "--out", vb.dir() + "/run"}, "station.log");
  const auto ca = ra->wait(180s);
  const auto cb = rb->wait(180s);
  ASSERT_TRUE(ca && cb) << "a run did not finish\n" << va.logs() << vb.logs();
  EXPECT_EQ(*ca, 0) << va.logs();
  EXPECT_EQ(*cb, 0) << vb.logs();
  // Single-vehicle bounds: the lane change's system test (0.03 m); the double lane change's SIL
  // bound (0.033 m) + 0.012 m for the bus.
  for (const auto& [rig, bound] : {std::pair{&va, 0.03}, std::pair{&vb, 0.045}}) {
    const auto j = summary(*rig);
    ASSERT_TRUE(j.is_object()) << rig->logs();
    EXPECT_EQ(j["outcome"], "completed") << rig->logs();
    const double xt = j["max_cross_track_m"].get<double>();
    const double nav = j["max_nav_error_m"].get<double>();
    std::cout << "figure: " << j["mission_id"].get<std::string>() << "_max_cross_track_m " << xt
              << "\nfigure: " << j["mission_id"].get<std::string>() << "_max_nav_error_m " << nav
              << std::endl;
    EXPECT_LT(xt, bound) << rig->logs();
    EXPECT_LT(nav, 0.05) << rig->logs();
  }
  // The services' logs hold the counts.
  for (Rig* rig : {&va, &vb}) {
    for (const char* svc : {"motor_io", "fusion", "guidance", "control"}) {
      const std::string log = Rig::slurp(rig->dir() + "/" + svc + ".log");
      EXPECT_NE(log.find("ignored 1000 samples of other vehicles"), std::string::npos)
          << svc << " of " << rig->dir() << " did not count a thousand of the other vehicle's "
          << "samples:\n"
          << Rig::tail(rig->dir() + "/" + svc + ".log", 10);
      EXPECT_EQ(log.find("rejected"), std::string::npos)
          << svc << " rejected something of its own vehicle:\n"
          << Rig::tail(rig->dir() + "/" + svc + ".log", 10);
    }
  }
}

}  // namespace
