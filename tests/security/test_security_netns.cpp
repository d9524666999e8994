// DDS Security across the tether (label security): the vehicle host and the surface host in two
// network namespaces (tests/system_netns), both started with their deploy files and a keystore
// made by tp-keys, and an eavesdropper capturing the tether with tshark for a whole mission.
// Needs root and iproute2; skipped otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "../system_netns/netns.hpp"

using namespace std::chrono_literals;
using tp::netns_test::Child;
using tp::netns_test::Host;
using tp::netns_test::HostPair;
namespace fs = std::filesystem;

namespace {

std::string source_dir() {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return s ? s : ".";
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string bytes_of(double v) {
  std::string b(sizeof v, '\0');
  std::memcpy(b.data(), &v, sizeof v);  // CDR little endian, as x86 memory
  return b;
}

std::size_t count_of(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++n;
  return n;
}

class SecuredHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces and a veth pair";
    std::string out;
    if (tp::netns_test::run_command({"ip", "netns", "list"}, &out) != 0)
      GTEST_SKIP() << "'ip netns' is not available here: " << out;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path().string() + "/tp-secnetns-" + info->name() + "-" +
           std::to_string(getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The deployment's keystore, with domain 0 (the deploy files' domain, alone in these
    // namespaces) a simulation domain so the plant may stand in for the hardware.
    std::string dep = slurp(source_dir() + "/deploy/security/deployment.yaml");
    for (auto [from, to] : {std::pair<std::string, std::string>{"production_domains: \"0\"",
                                                                "production_domains: \"232\""},
                            {"simulation_domains: \"1-232\"", "simulation_domains: \"0-231\""}}) {
      const auto at = dep.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      dep.replace(at, from.size(), to);
    }
    std::ofstream(dir_ + "/deployment.yaml") << dep;
    keystore_ = dir_ + "/ks";
    ASSERT_EQ(tp::netns_test::run_command({tp::systest::bin_dir() + "/tp-keys", "init", keystore_,
                                           "--deployment", dir_ + "/deployment.yaml"},
                                          &out),
              0)
        << out;
    setenv("TP_KEYSTORE", keystore_.c_str(), 1);
    try {
      net_ = std::make_unique<HostPair>(dir_);
    } catch (const tp::netns_test::SetupError& e) {
      GTEST_SKIP() << "cannot build the two-host network here: " << e.what();
    }
  }
  void TearDown() override {
    station_.reset();
    capture_.reset();
    vehicle_.reset();
    net_.reset();
    unsetenv("TP_KEYSTORE");
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }
  std::string logs() {
    using tp::systest::Stack;
    return Stack::tail(dir_ + "/station.log", 20) + Stack::tail(dir_ + "/vehicle-launch.log", 10) +
           Stack::tail(dir_ + "/tshark.log", 5);
  }

  std::string dir_, keystore_;
  std::unique_ptr<HostPair> net_;
  std::unique_ptr<Child> vehicle_, capture_, station_;
};

}  // namespace

// An eavesdropper on the tether during a whole secured lane change sees discovery (participant
// announcements stay readable) but no mission id, way-point coordinate or pose in any payload.
// DISABLED_ (--gtest_also_run_disabled_tests) for the reason of the secured lane change in
// test_security_stack.cpp: the secured mission does not yet fly reliably with Fast DDS 2.9.1
// (here 12 of 13 flew, 1.5 s apart; the thirteenth oscillated, 0.275 m).
TEST_F(SecuredHosts, DISABLED_EavesdropperOnTheTetherSeesNoMissionWayPointOrPose) {
  const std::string pcap = dir_ + "/tether.pcap";
  capture_ = std::make_unique<Child>(
      "tshark",
      net_->on(Host::Vehicle, {"tshark", "-i", net_->interface(Host::Vehicle), "-w", pcap}),
      dir_ + "/tshark.log");
  for (int i = 0; i < 100 && slurp(dir_ + "/tshark.log").find("Capturing on") == std::string::npos;
       ++i)
    std::this_thread::sleep_for(100ms);
  ASSERT_NE(slurp(dir_ + "/tshark.log").find("Capturing on"), std::string::npos) << logs();
  const std::string mission = source_dir() + "/deploy/missions/lane_change_0p1.yaml";
  vehicle_ = std::make_unique<Child>(
      "vehicle",
      net_->on(Host::Vehicle, {source_dir() + "/deploy/hosts/run.sh", "vehicle", "--with-plant",
                               "--rtf", "3", "--start-from", mission, "--logs", dir_ + "/vehicle"}),
      dir_ + "/vehicle-launch.log");
  vehicle_->set_stop_grace(8s);
  station_ = std::make_unique<Child>(
      "station",
      net_->on(Host::Surface, {source_dir() + "/deploy/hosts/tp-station.sh", "run", mission,
                               "--out", dir_ + "/run"}),
      dir_ + "/station.log", std::map<std::string, std::string>{{"TP_CLOCK", "bus"}});
  const auto rc = station_->wait(300s);
  ASSERT_TRUE(rc.has_value()) << "the secured mission did not end in 300 s\n" << logs();
  ASSERT_EQ(*rc, 0) << logs();
  const auto j = nlohmann::json::parse(std::ifstream(dir_ + "/run/summary.json"));
  std::cout << "secured across the tether: max cross-track " << j["max_cross_track_m"] << " m\n";
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_LT(j["max_cross_track_m"].get<double>(), 0.03) << logs();
  capture_->terminate();  // tshark writes out the capture on SIGTERM
  const std::string bytes = slurp(pcap);
  // The capture is real: thousands of RTPS messages, and the participant announcements (which
  // DDS Security leaves readable) name the services.
  const auto rtps = count_of(bytes, "RTPS");
  std::cout << "captured " << bytes.size() << " bytes, " << rtps << " RTPS messages\n";
  EXPECT_GT(rtps, 1000u) << logs();
  EXPECT_GT(count_of(bytes, "motor_io"), 0u) << "no participant announcement captured";
  // What must not be readable: the mission id (Mission, PathStatus), the way points' coordinates
  // (Mission) and the start pose (PlantTruth, NavState, PoseFix while the vehicle waits on it).
  // Alone, only doubles with dense mantissas are searched: a short one is also a run of clear
  // RTPS header bytes (4.5 is 00 00 00 00 00 00 12 40, a signed HEARTBEAT whose sequence numbers
  // have passed 0x4012 = 16402; found once in 8 captures). Each way point is searched as its
  // Mission serializes it: x, y and speed, 24 contiguous bytes.
  EXPECT_EQ(count_of(bytes, "lane_change_0p1"), 0u) << "the mission id is readable on the tether";
  for (double v : {0.7, 1.35, 2.35})
    EXPECT_EQ(count_of(bytes, bytes_of(v)), 0u) << v << " is readable on the tether";
  for (const auto& w : std::vector<std::array<double, 3>>{
           {0.7, 1.35, 0.1}, {2.0, 1.35, 0.1}, {4.5, 2.35, 0.1}, {5.5, 2.35, 0.1}})
    EXPECT_EQ(count_of(bytes, bytes_of(w[0]) + bytes_of(w[1]) + bytes_of(w[2])), 0u)
        << "way point (" << w[0] << ", " << w[1] << ") is readable on the tether";
  EXPECT_TRUE(net_) << logs();
}
