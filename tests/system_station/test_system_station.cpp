// tp-station against the simulated stack over Fast DDS (own domain): the pre-upload check
// refuses an infeasible mission (and --force sends it), and `tp-station monitor` shows the
// health line and an ETA while a mission runs, then a stale-NavState warning once tp-fusion is
// killed; a station that has not reached the vehicle joins the bus again as a new participant
// (station.rejoin_after_s) once, and then succeeds or gives up. Waits poll the monitor's log with
// wall-clock limits as a safety net.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>

#include "stack.hpp"

using namespace std::chrono_literals;
using tp::systest::Process;
using tp::systest::Stack;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

template <class Pred>
bool eventually(Pred pred, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(200ms);
  }
  return pred();
}

std::string mission_file(const std::string& name) {
  return tp::systest::source_dir() + "/deploy/missions/" + name + ".yaml";
}

std::vector<std::string> station_argv(const Stack& s, std::vector<std::string> args) {
  std::vector<std::string> argv{tp::systest::bin_dir() + "/tp-station"};
  argv.insert(argv.end(), args.begin(), args.end());
  for (const auto& a : s.common_args()) argv.push_back(a);
  return argv;
}

}  // namespace

TEST(SystemStation, ValidateNeedsNoBusAndExitsNonZeroOnErrors) {
  const std::string dir = ::testing::TempDir();
  const std::string bad = dir + "/station_nan.csv";
  std::ofstream(bad) << "x_m,y_m,speed_m_s\n1,1,0.1\n2,nan,0.1\n3,1,0.1\n";
  Process p("validate", {tp::systest::bin_dir() + "/tp-station", "validate", bad},
            dir + "/validate.log");
  const auto rc = p.wait(30s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1) << slurp(dir + "/validate.log");
  EXPECT_NE(slurp(dir + "/validate.log").find("error waypoint 1 [geometry]: not a finite number"),
            std::string::npos)
      << slurp(dir + "/validate.log");
  Process ok("validate_ok",
             {tp::systest::bin_dir() + "/tp-station", "validate", mission_file("lane_change_0p1")},
             dir + "/validate_ok.log");
  EXPECT_EQ(ok.wait(30s).value_or(-1), 0) << slurp(dir + "/validate_ok.log");
}

TEST(SystemStation, UploadRefusesInfeasibleAndMonitorWarnsOfStaleNavState) {
  const std::string m = mission_file("lane_change_0p1");
  Stack s("station_monitor", m, 5.0);
  // A 170 deg hairpin at 0.3 m/s, as CSV: refused before upload, sent with --force.
  const std::string hairpin = s.dir() + "/hairpin.csv";
  std::ofstream(hairpin) << "# crafted\nx_m,y_m,speed_m_s\n1,1,0.3\n3,1,0.3\n1.5228,1.2605,0.3\n";
  EXPECT_EQ(s.station({"upload", hairpin}, 60s), 2) << slurp(s.dir() + "/station.log");
  const std::string refused = slurp(s.dir() + "/station.log");
  EXPECT_NE(refused.find("error waypoint 1 [turn]"), std::string::npos) << refused;
  EXPECT_NE(refused.find("not sent"), std::string::npos) << refused;
  EXPECT_EQ(s.station({"upload", hairpin, "--force"}, 60s), 0) << slurp(s.dir() + "/station.log");
  EXPECT_NE(slurp(s.dir() + "/station.log").find("loaded (3 way points)"), std::string::npos)
      << slurp(s.dir() + "/station.log");

  const std::string mon_log = s.dir() + "/monitor.log";
  Process monitor(
      "monitor", station_argv(s, {"monitor", "--set", "station.monitor.stale_after_s=2"}), mon_log);
  Process run("run", station_argv(s, {"run", m, "--set", "station.progress_period_s=2"}),
              s.dir() + "/run.log");
  const std::regex eta("path: lane_change_0p1 running, [0-9]+ %.*ETA [0-9]+ s");
  const std::regex health("health: control=OK fusion=OK guidance=OK motor_io=OK plant=OK");
  ASSERT_TRUE(eventually(
      [&] {
        const std::string log = slurp(mon_log);
        return std::regex_search(log, eta) && std::regex_search(log, health);
      },
      90s))
      << "monitor:\n"
      << Stack::tail(mon_log, 20) << "run:\n"
      << Stack::tail(s.dir() + "/run.log", 10);
  EXPECT_EQ(slurp(mon_log).find("NavState stale"), std::string::npos) << Stack::tail(mon_log, 20);
  // run's own progress lines carry the ETA and the health line too.
  EXPECT_TRUE(eventually(
      [&] { return slurp(s.dir() + "/run.log").find("  ETA ") != std::string::npos; }, 30s))
      << Stack::tail(s.dir() + "/run.log", 20);
  EXPECT_NE(slurp(s.dir() + "/run.log").find("station:   health: "), std::string::npos)
      << Stack::tail(s.dir() + "/run.log", 20);

  const auto killed = std::chrono::steady_clock::now();
  s.proc("fusion").kill_now();
  ASSERT_TRUE(eventually(
      [&] {
        return slurp(mon_log).find("WARNING: NavState stale: not seen for") != std::string::npos;
      },
      30s))
      << Stack::tail(mon_log, 30);
  const double after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::cerr << "stale-NavState warning " << after_s << " s (wall) after tp-fusion was killed\n";
  EXPECT_GE(after_s, 2.0);  // not before the 2 s timeout
  EXPECT_NE(slurp(mon_log).find("fusion=STALE"), std::string::npos) << Stack::tail(mon_log, 30);
  run.terminate();
  monitor.terminate();
}

namespace {

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

// A station that has not reached the vehicle after station.rejoin_after_s leaves the bus and
// joins again as a new participant, once (station.rejoins): here on a domain with no vehicle, so
// it gives up after the second participant's discovery timeout with exit 3.
TEST(SystemStation, CommandJoinsAgainOnceThenGivesUpOnAnEmptyDomain) {
  const std::string dir = ::testing::TempDir();
  const std::string log = dir + "/rejoin_empty.log";
  const int domain = 20 + (getpid() * 11) % 200;
  Process p(
      "rejoin_empty",
      {tp::systest::bin_dir() + "/tp-station", "command", "arm", "--domain", std::to_string(domain),
       "--profile", tp::systest::source_dir() + "/deploy/dds/trackpilot.xml", "--vehicle-id", "tp1",
       "--clock", "system", "--set", "station.rejoin_after_s=1", "--set",
       "station.discovery_timeout_s=2"},
      log);
  const auto t0 = std::chrono::steady_clock::now();
  const auto rc = p.wait(60s);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(rc.has_value()) << slurp(log);
  EXPECT_EQ(*rc, 3) << slurp(log);
  EXPECT_EQ(count_of(slurp(log), "joining again as a new participant"), 1) << slurp(log);
  EXPECT_NE(slurp(log).find("(rejoin 1)"), std::string::npos) << slurp(log);
  EXPECT_NE(slurp(log).find("no guidance on domain"), std::string::npos) << slurp(log);
  EXPECT_GE(took, 3.0) << "1 s on the first participant, 2 s on the second";
}

// The second participant reaches the vehicle: the station is started on the domain before the
// vehicle, gives up on its first participant after 1 s, and its second one, joined before the
// vehicle's services start, finds guidance and uploads.
TEST(SystemStation, UploadSucceedsOnTheParticipantJoinedAgain) {
  const std::string m = mission_file("lane_change_0p1");
  const std::string deploy = tp::systest::source_dir() + "/deploy";
  const std::string dir = ::testing::TempDir();
  const std::string log = dir + "/rejoin_upload.log";
  std::remove(log.c_str());  // an earlier run's: the child truncates it only once started
  Process st("station",
             {tp::systest::bin_dir() + "/tp-station", "upload", m, "--domain",
              std::to_string(Stack::next_domain()), "--profile", deploy + "/dds/trackpilot.xml",
              "--config", deploy + "/config/vehicle.yaml", "--config", deploy + "/config/sim.yaml",
              "--vehicle-id", "tp1", "--set", "station.rejoin_after_s=1", "--set",
              "station.discovery_timeout_s=60"},
             log);
  ASSERT_TRUE(eventually([&] { return count_of(slurp(log), "(rejoin 1)") == 1; }, 20s))
      << slurp(log);
  Stack s("station_rejoin", m, 1.0);
  const auto rc = st.wait(90s);
  ASSERT_TRUE(rc.has_value()) << slurp(log);
  EXPECT_EQ(*rc, 0) << slurp(log);
  EXPECT_EQ(count_of(slurp(log), "joining again as a new participant"), 1) << slurp(log);
  EXPECT_NE(slurp(log).find("no guidance (Mission and MissionCommand readers) after 1 s"),
            std::string::npos)
      << slurp(log);
  EXPECT_NE(slurp(log).find("loaded (4 way points)"), std::string::npos) << slurp(log);
}
