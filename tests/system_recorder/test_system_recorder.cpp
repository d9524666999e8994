// System test of the recorder tools over Fast DDS: the simulated stack flies the lane change
// (rtf 5) while tp-record records every topic; then tp-export, tp-replay onto another domain
// at 4x and tp-plot-run work on that one file. Waits are on bus data and matched endpoints,
// with wall-clock limits only as a safety net.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "recorder/bag.hpp"
#include "recorder/codec.hpp"
#include "recorder/topic_table.hpp"
#include "stack.hpp"

using namespace std::chrono_literals;
using tp::recorder::BagReader;
using tp::systest::Process;
using tp::systest::Stack;
namespace fs = std::filesystem;

namespace {

const char* kServices[] = {"plant", "motor_io", "fusion", "guidance", "control"};

std::string logs(Stack& s) {
  std::string out;
  for (const char* n : {"station", "recorder", "replay", "export", "plot", "plant", "motor_io",
                        "fusion", "guidance", "control"}) {
    out += std::string(n) + ":\n" + Stack::tail(s.dir() + "/" + n + ".log", 8);
  }
  return out;
}

tp::bus::BusOptions test_bus(int domain) {
  tp::bus::BusOptions o;
  o.domain_id = domain;
  o.profile_file = tp::systest::source_dir() + "/deploy/dds/trackpilot.xml";
  o.vehicle_id = "tp1";
  o.name = "systest";
  return o;
}

template <class T, class Pred>
bool wait_for(tp::bus::Bus& bus, tp::bus::Reader<T>& r, Pred pred, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  auto seen = bus.notifier().generation();
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& m : r.take()) {
      if (pred(m)) return true;
    }
    seen = bus.notifier().wait(seen, 50ms);
  }
  return false;
}

/// Runs a tool to its end; its exit code, or -1 when it had to be stopped.
int run_tool(Stack& s, const std::string& name, const std::vector<std::string>& argv,
             std::chrono::seconds limit) {
  Process p(name, argv, s.dir() + "/" + name + ".log");
  const auto rc = p.wait(limit);
  return rc ? *rc : -1;
}

std::int64_t csv_rows(const std::string& path) {
  std::ifstream f(path);
  std::int64_t n = -1;  // the header
  std::string line;
  while (std::getline(f, line)) ++n;
  return n;
}

}  // namespace

TEST(SystemRecorder, RecordsExportsReplaysAndPlotsALaneChange) {
  const std::string mission = tp::systest::source_dir() + "/deploy/missions/lane_change_0p1.yaml";
  Stack s("recorder", mission, 5.0);
  const std::string bin = tp::systest::bin_dir();
  const std::string bag_path = s.dir() + "/run.db";
  fs::remove(bag_path);
  tp::bus::Bus bus(test_bus(s.domain()));
  auto health_r = bus.reader<tp::msg::Health>(tp::bus::topic::kHealth, tp::bus::qos::kDiagnostics);
  auto nav_r = bus.reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState);

  // --- record a mission ------------------------------------------------------------------
  std::vector<std::string> rec_argv{bin + "/tp-record", "--out", bag_path};
  for (const auto& a : s.common_args()) rec_argv.push_back(a);
  auto recorder = std::make_unique<Process>("recorder", rec_argv, s.dir() + "/recorder.log");
  ASSERT_TRUE(wait_for(
      bus, *health_r,
      [](const tp::msg::Health& h) { return h.service().to_string() == "recorder"; }, 20s))
      << "the recorder never reported health\n"
      << logs(s);
  ASSERT_TRUE(wait_for(
      bus, *nav_r, [](const tp::msg::NavState& n) { return n.valid(); }, 20s))
      << "no valid navigation state\n"
      << logs(s);
  const auto wall0 = std::chrono::steady_clock::now();
  ASSERT_EQ(s.station({"run", mission, "--out", s.dir() + "/station"}, 120s), 0) << logs(s);
  recorder->terminate();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  ASSERT_EQ(recorder->wait(0ms), 0) << "the recorder did not stop cleanly\n" << logs(s);
  EXPECT_TRUE(s.dead().empty()) << logs(s);
  // The stack's work is done: stop it so the replay below has the machine to itself.
  for (const char* n : kServices) s.proc(n).terminate();
  nav_r.reset();
  health_r.reset();

  // --- the file holds every topic at the rates the stack publishes them ------------------
  ASSERT_FALSE(fs::exists(bag_path + "-wal")) << "the bag was not closed into one file";
  BagReader bag(bag_path);
  EXPECT_TRUE(bag.verify().empty());
  EXPECT_EQ(bag.metadata().at("recorder.closed_cleanly"), "1");
  const auto counts = bag.counts();
  std::map<std::string, tp::recorder::TopicCount> by_name;
  for (const auto& t : tp::recorder::trackpilot_topics()) {
    const auto info = bag.topic(t.name);
    ASSERT_TRUE(info) << t.name << " is not in the bag";
    EXPECT_EQ(info->type, t.type);
    by_name[t.name] = counts.at(info->id);
  }
  namespace topic = tp::bus::topic;
  for (const auto& [name, c] : by_name) {
    if (name == topic::kCameraFrame) continue;  // no camera in this stack
    EXPECT_GT(c.messages, 0) << name;
  }
  // Periodic topics: about rate x their bus-time span, rates of deploy/config/sim.yaml. On a
  // loaded 2-core machine at rtf 5 a service may skip a step (run_periodic restarts its
  // schedule when late), so the count may fall short of the rate, never exceed it.
  const std::pair<const char*, double> rates[] = {
      {topic::kNavState, 50.0},      {topic::kClock, 200.0},
      {topic::kPathStatus, 20.0},    {topic::kGuidanceReference, 20.0},
      {topic::kPlantTruth, 20.0},    {topic::kTrackSpeedCommand, 20.0},
      {topic::kTrackOdometry, 100.0}};
  for (const auto& [name, hz] : rates) {
    const auto& c = by_name.at(name);
    const double span_s = (c.last_stamp_ns - c.first_stamp_ns) * 1e-9;
    EXPECT_GT(span_s, 40.0) << name;  // the 4.9 m at 0.1 m/s took ~50 s of bus time
    const double ratio = c.messages / (hz * span_s + 1);
    EXPECT_GT(ratio, 0.8) << name << ": " << c.messages << " msgs over " << span_s << " s";
    EXPECT_LT(ratio, 1.02) << name << ": " << c.messages << " msgs over " << span_s << " s";
  }
  EXPECT_EQ(by_name.at(topic::kMission).messages, 1);
  EXPECT_GE(by_name.at(topic::kMissionCommand).messages, 3);  // arm, start, disarm (+ heartbeats)
  // Lossless: per DDS writer, the recorded samples against the writer's sequence numbers from
  // the first recorded to the last. Reliable topics: none missing. Best-effort ones: what the
  // transport may drop under load, at most 1 %. (Durable topics start with a late-joiner's
  // history, so they are left out.)
  for (const auto& t : tp::recorder::trackpilot_topics()) {
    if (t.qos_class == tp::bus::qos::kMission || t.qos_class == tp::bus::qos::kDiagnostics ||
        by_name.at(t.name).messages == 0)
      continue;
    std::map<std::string, std::vector<std::int64_t>> seqs;
    bag.for_each(
        [&](const tp::recorder::Message& msg) {
          seqs[msg.writer_guid].push_back(msg.writer_seq);
          return true;
        },
        {bag.topic(t.name)->id});
    std::int64_t got = 0, sent = 0;
    for (auto& [guid, v] : seqs) {
      std::sort(v.begin(), v.end());
      EXPECT_EQ(std::adjacent_find(v.begin(), v.end()), v.end()) << t.name << ": duplicates";
      got += static_cast<std::int64_t>(v.size());
      sent += v.back() - v.front() + 1;
    }
    if (t.qos_class == tp::bus::qos::kCommands) {
      EXPECT_EQ(got, sent) << t.name << " (reliable): samples missing";
    } else {
      EXPECT_GE(got, 0.99 * sent) << t.name << ": " << got << " of " << sent << " recorded";
    }
  }
  const auto file_bytes = fs::file_size(bag_path);
  const auto& clock = by_name.at(topic::kClock);
  const double bus_s = (clock.last_stamp_ns - clock.first_stamp_ns) * 1e-9;
  std::cout << "[ figures  ] recorded " << bag.message_count() << " msgs in " << wall_s
            << " s wall (" << bag.message_count() / wall_s << " msg/s), " << bus_s
            << " s bus time; file " << file_bytes / 1e6
            << " MB = " << file_bytes / 1e6 / (bus_s / 60) << " MB per bus minute, "
            << file_bytes / 1e6 / (wall_s / 60) << " MB per wall minute (rtf 5)\n";

  // --- CSV export: a row per recorded message ----------------------------------------------
  const std::string csv = s.dir() + "/csv";
  ASSERT_EQ(run_tool(s, "export", {bin + "/tp-export", bag_path, "--out", csv}, 60s), 0) << logs(s);
  for (const auto& [name, c] : by_name) {
    const std::string f = csv + "/" + tp::recorder::topic_file_stem(name) + ".csv";
    EXPECT_EQ(csv_rows(f), c.messages) << f;
  }
  EXPECT_EQ(csv_rows(csv + "/tp_mission_mission_waypoints.csv"), 4);

  // --- replay onto another domain at 4x: the same PathStatus samples, unchanged ------------
  const int domain2 = 20 + (s.domain() - 20 + 100) % 200;
  ASSERT_NE(domain2, s.domain());
  std::vector<tp::msg::PathStatus> recorded;
  {
    tp::recorder::Codec<tp::msg::PathStatus> codec;
    bag.for_each(
        [&](const tp::recorder::Message& m) {
          recorded.push_back(codec.decode(m.data));
          return true;
        },
        {bag.topic(topic::kPathStatus)->id});
  }
  std::mutex m;
  std::vector<tp::msg::PathStatus> received;
  {
    tp::bus::Bus bus2(test_bus(domain2));
    auto status_r = bus2.reader<tp::msg::PathStatus>(
        topic::kPathStatus, tp::bus::qos::kState, false, [&](tp::bus::dds::DataReader* r) {
          tp::msg::PathStatus st;
          tp::bus::dds::SampleInfo info;
          std::lock_guard<std::mutex> lk(m);
          while (r->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) received.push_back(st);
          }
        });
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(
        run_tool(s, "replay",
                 {bin + "/tp-replay", bag_path, "--rate", "4", "--domain", std::to_string(domain2),
                  "--profile", tp::systest::source_dir() + "/deploy/dds/trackpilot.xml",
                  "--wait-for", topic::kPathStatus, "--wait-timeout", "20"},
                 90s),
        0)
        << logs(s);
    const double replay_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // At 4x the recorded wall time takes a quarter (plus discovery and shutdown).
    EXPECT_LT(replay_s, wall_s / 4 + 10) << "replay took " << replay_s << " s";
    // Best effort over shared memory: give the last samples a moment to land.
    for (int i = 0; i < 20; ++i) {
      {
        std::lock_guard<std::mutex> lk(m);
        if (received.size() >= recorded.size()) break;
      }
      std::this_thread::sleep_for(50ms);
    }
    status_r.reset();
  }
  ASSERT_EQ(received.size(), recorded.size()) << logs(s);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < recorded.size(); ++i) differ += !(received[i] == recorded[i]);
  EXPECT_EQ(differ, 0u) << "replayed PathStatus samples differ from the recorded ones";
  EXPECT_EQ(received.back().hdr().seq(), recorded.back().hdr().seq());

  // --- plots of the run, agreeing with what the station measured live ----------------------
  const std::string plots = s.dir() + "/plots";
  ASSERT_EQ(run_tool(s, "plot", {bin + "/tp-plot-run", bag_path, "--out", plots}, 60s), 0)
      << logs(s);
  for (const char* f :
       {"trajectory.png", "history.png", "slip.png", "cross_track.png", "tracks.png"}) {
    EXPECT_TRUE(fs::exists(plots + "/" + f) && fs::file_size(plots + "/" + f) > 10000) << f;
  }
  std::ifstream live_f(s.dir() + "/station/summary.json"), replay_f(plots + "/summary.json");
  ASSERT_TRUE(live_f.good() && replay_f.good());
  const auto live = nlohmann::json::parse(live_f), from_bag = nlohmann::json::parse(replay_f);
  EXPECT_EQ(from_bag["outcome"], "completed");
  EXPECT_EQ(from_bag["mission_id"], live["mission_id"]);
  EXPECT_NEAR(from_bag["max_cross_track_m"].get<double>(), live["max_cross_track_m"].get<double>(),
              0.002);
  EXPECT_NEAR(from_bag["duration_s"].get<double>(), live["duration_s"].get<double>(), 0.5);
  // The logs stay for a look; the run file and its products only when something failed.
  if (!::testing::Test::HasFailure()) {
    for (const auto& p : {bag_path, csv, plots}) fs::remove_all(p);
  }
}

// The tools on a file that is missing, not a bag, or cut short: exit code 2 and a reason that
// names the problem, before any DDS participant is made.
TEST(SystemRecorder, ToolsRejectMissingAndDamagedFilesClearly) {
  const fs::path dir =
      fs::temp_directory_path() / ("tp-systest-recorder-files-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string bin = tp::systest::bin_dir();
  const std::string junk = (dir / "junk.db").string();
  std::ofstream(junk) << "not a run file\n";
  const std::string cut = (dir / "cut.db").string();
  {
    tp::recorder::BagWriter w(cut);
    const auto t = w.add_topic(tp::bus::topic::kPathStatus, "tp::msg::PathStatus", "state");
    std::vector<tp::recorder::Message> batch(20000);
    for (auto& m : batch) {
      m.topic_id = t;
      m.data.assign(80, 1);
    }
    w.write(batch);
  }
  fs::resize_file(cut, fs::file_size(cut) / 2);
  const std::pair<std::string, std::string> cases[] = {
      {(dir / "missing.db").string(), "does not exist"},
      {junk, "not a trackpilot bag"},
      {cut, "malformed"}};
  for (const auto& [file, why] : cases) {
    const std::vector<std::vector<std::string>> tools = {
        {bin + "/tp-replay", file, "--domain", "231"},
        {bin + "/tp-export", file, "--out", (dir / "csv").string()},
        {bin + "/tp-plot-run", file, "--out", (dir / "plots").string()}};
    for (const auto& argv : tools) {
      const std::string log = (dir / "tool.log").string();
      Process p("tool", argv, log);
      const auto rc = p.wait(30s);
      ASSERT_TRUE(rc) << argv[0] << " did not finish";
      EXPECT_EQ(*rc, 2) << argv[0] << " " << file << "\n" << Stack::tail(log);
      std::ifstream f(log);
      const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      EXPECT_NE(text.find(why), std::string::npos) << argv[0] << " " << file << ":\n" << text;
    }
  }
  fs::remove_all(dir);
}
