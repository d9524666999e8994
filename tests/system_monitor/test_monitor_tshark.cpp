// A tool nobody here wrote sees the bus: Wireshark's RTPS dissector (tshark) lists the topics
// and type names a running trackpilot stack announces in discovery (SEDP), and that every
// endpoint carries its TypeObject (PID 0x0072, complete: member names) but no XTypes
// TypeInformation (PID 0x0075; why: common/bus/bus.hpp, Bus::topic).
//
// The processes use participant profile "trackpilot_udp" (deploy/dds/trackpilot.xml): UDP on
// loopback only, so discovery is on `lo` and not in shared memory. Capturing needs root (or
// the capture capability); without it the test is skipped with the reason.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <set>

#include "bus/topics.hpp"
#include "monitor_util.hpp"

using namespace std::chrono_literals;
using tp::systest::Process;
namespace tb = tp::bus;

namespace {

constexpr int kDomain = 225;

struct Endpoint {
  std::string topic, type;
  bool type_object = false, type_information = false;
  std::string kind;  // "publication" or "subscription"
};

/// The SEDP endpoints of a capture, one per DATA(w)/DATA(r) with a topic name.
std::vector<Endpoint> sedp_endpoints(const std::string& pcap, std::string* member_hex) {
  // Writers of the builtin publications (0x3c2) and subscriptions (0x4c2) topics.
  const std::string cmd =
      "tshark -r '" + pcap +
      "' -Y 'rtps.sm.wrEntityId == 0x000003c2 || rtps.sm.wrEntityId == 0x000004c2' -T fields "
      "-E separator=/t -e rtps.sm.wrEntityId -e rtps.param.topicName -e rtps.param.typeName "
      "-e rtps.param.id -e rtps.parameter_data 2>/dev/null";
  std::vector<Endpoint> out;
  for (const auto& line : tp::montest::split(tp::montest::run_capture(cmd), '\n')) {
    const auto cols = tp::montest::split(line, '\t');
    if (cols.size() < 4 || cols[1].empty()) continue;
    const auto writers = tp::montest::split(cols[0], ',');
    const auto topics = tp::montest::split(cols[1], ',');
    const auto types = tp::montest::split(cols[2], ',');
    // Parameter ids of every parameter list of the packet, each list ended by PID_SENTINEL;
    // the lists that hold a topic name are the endpoints, in the order of `topics`.
    std::vector<std::vector<std::string>> lists(1);
    for (const auto& id : tp::montest::split(cols[3], ',')) {
      if (id == "0x0001") {
        lists.emplace_back();
      } else {
        lists.back().push_back(id);
      }
    }
    std::size_t k = 0;
    for (const auto& l : lists) {
      if (std::find(l.begin(), l.end(), "0x0005") == l.end()) continue;
      if (k >= topics.size() || k >= types.size()) break;
      Endpoint e;
      e.topic = topics[k];
      e.type = types[k];
      e.type_object = std::find(l.begin(), l.end(), "0x0072") != l.end();
      e.type_information = std::find(l.begin(), l.end(), "0x0075") != l.end();
      // Each packet here comes from one of the two writers: take the kind when it is unique.
      const std::set<std::string> w(writers.begin(), writers.end());
      e.kind = w.size() == 1 ? (*w.begin() == "0x000003c2" ? "publication" : "subscription") : "";
      out.push_back(e);
      ++k;
    }
    if (cols.size() >= 5 && member_hex) *member_hex += cols[4] + ",";
  }
  return out;
}

}  // namespace

TEST(MonitorTshark, RtpsDissectorListsTheTopicsAndTypesOfARunningStack) {
  if (tp::montest::run_capture("command -v tshark").empty())
    GTEST_SKIP() << "tshark is not installed (deploy/install-deps.sh installs it)";
  const std::string dir = tp::montest::test_dir("tshark");
  const std::string pcap = dir + "/bus.pcapng";
  // Every port of the domain (RTPS: 7400 + 250 * domain + offsets): other tests' domains differ.
  const int base = 7400 + 250 * kDomain;
  const std::string filter =
      "udp portrange " + std::to_string(base) + "-" + std::to_string(base + 249);
  // The capture window: discovery of all three processes takes about a second.
  Process tshark(
      "tshark", {"/usr/bin/tshark", "-i", "lo", "-f", filter, "-a", "duration:6", "-q", "-w", pcap},
      dir + "/tshark.log");
  if (!tp::montest::wait_for_text(dir + "/tshark.log", "Capturing on", 10s)) {
    const std::string log = tp::montest::read_file(dir + "/tshark.log");
    if (log.find("ermission") != std::string::npos || log.find("denied") != std::string::npos)
      GTEST_SKIP() << "capturing on lo is not permitted here (run as root):\n" << log;
    FAIL() << "tshark did not start capturing:\n" << log;
  }
  {
    Process plant("plant", tp::montest::plant_argv(kDomain, "trackpilot_udp", "tpmon"),
                  dir + "/plant.log");
    Process motor_io("motor_io",
                     tp::montest::service_argv("tp-motor-io", kDomain, "trackpilot_udp", "tpmon"),
                     dir + "/motor_io.log");
    Process fusion("fusion",
                   tp::montest::service_argv("tp-fusion", kDomain, "trackpilot_udp", "tpmon"),
                   dir + "/fusion.log");
    ASSERT_TRUE(tshark.wait(15s).has_value()) << "tshark did not stop after its 6 s window";
    EXPECT_TRUE(plant.alive()) << tp::systest::Stack::tail(plant.log());
    EXPECT_TRUE(motor_io.alive()) << tp::systest::Stack::tail(motor_io.log());
    EXPECT_TRUE(fusion.alive()) << tp::systest::Stack::tail(fusion.log());
  }

  std::string member_hex;
  const auto endpoints = sedp_endpoints(pcap, &member_hex);
  std::map<std::string, std::set<std::string>> seen;  // topic -> type names announced
  std::set<std::string> published;
  std::cout << "tshark: SEDP endpoints in " << pcap << ":\n";
  std::set<std::string> lines;
  for (const auto& e : endpoints) {
    seen[e.topic].insert(e.type);
    if (e.kind == "publication") published.insert(e.topic);
    lines.insert("  " + e.kind + " " + e.topic + " " + e.type +
                 (e.type_object ? " TypeObject" : " no-TypeObject") +
                 (e.type_information ? " TypeInformation" : ""));
  }
  for (const auto& l : lines) std::cout << l << "\n";
  ASSERT_FALSE(endpoints.empty()) << "no SEDP endpoint in the capture";

  // What the three processes publish and read (common/bus/topics.hpp).
  const std::map<std::string, std::string> expected = {
      {tb::topic::kClock, "tp::msg::Clock"},
      {tb::topic::kPlantTruth, "tp::msg::PlantTruth"},
      {tb::topic::kHealth, "tp::msg::Health"},
      {tb::topic::kDriveFeedback, "tp::msg::DriveFeedback"},
      {tb::topic::kGyroSample, "tp::msg::GyroSample"},
      {tb::topic::kPoseFix, "tp::msg::PoseFix"},
      {tb::topic::kMotorDrive, "tp::msg::MotorDrive"},
      {tb::topic::kTrackOdometry, "tp::msg::TrackOdometry"},
      {tb::topic::kYawRate, "tp::msg::YawRate"},
      {tb::topic::kTrackSpeedCommand, "tp::msg::TrackSpeedCommand"},
      {tb::topic::kNavState, "tp::msg::NavState"}};
  for (const auto& [topic, type] : expected) {
    ASSERT_TRUE(seen.count(topic)) << "tshark did not list " << topic;
    EXPECT_EQ(seen[topic], std::set<std::string>{type}) << topic;
  }
  // Written by plant and fusion: announced as publications.
  for (const char* t : {tb::topic::kNavState, tb::topic::kPlantTruth, tb::topic::kClock})
    EXPECT_TRUE(published.count(t)) << t << " not announced by a publications writer";
  for (const auto& e : endpoints) {
    if (e.topic.rfind("tp/", 0) != 0) continue;
    EXPECT_TRUE(e.type_object) << e.topic << ": no TypeObject (PID 0x0072) announced";
    EXPECT_FALSE(e.type_information) << e.topic << ": TypeInformation (PID 0x0075) announced";
  }
  // The TypeObject is the complete one: it names the members of NavState.
  for (const char* member : {"speed_m_s", "gyro_bias_rad_s", "since_fix_s"})
    EXPECT_NE(member_hex.find(tp::montest::hex_of(member)), std::string::npos)
        << "no TypeObject in the capture names the member " << member;
}
