// System tests across two hosts: the vehicle host (plant standing in for the hardware, motor_io,
// fusion, guidance, control) and the surface host (station) in two network namespaces joined by
// a veth pair, each started with its deploy files (deploy/hosts/run.sh, deploy/hosts/tp-station.sh,
// deploy/dds/vehicle.xml and surface.xml: unicast discovery over the tether, shared memory inside
// a host). Needs root, iproute2 and (for the link cut) nftables; skipped otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "netns.hpp"

using namespace std::chrono_literals;
using tp::netns_test::Child;
using tp::netns_test::Host;
using tp::netns_test::HostPair;

namespace {

constexpr double kRtf = 3.0;  // bus seconds per wall second

std::string source_dir() {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return s ? s : ".";
}
std::string mission() {
  return source_dir() + "/deploy/missions/lane_change_0p1.yaml";
}

struct TruthRow {
  long long wall_ns, stamp_ns;
  double x_m, y_m, yaw_rad, vx_m_s;
};

std::vector<TruthRow> read_truth(const std::string& path) {
  std::vector<TruthRow> rows;
  std::ifstream f(path);
  TruthRow r{};
  while (f >> r.wall_ns >> r.stamp_ns >> r.x_m >> r.y_m >> r.yaw_rad >> r.vx_m_s) rows.push_back(r);
  return rows;
}

long long steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string tail(const std::string& path, int lines = 12) {
  std::vector<std::string> all;
  std::ifstream f(path);
  for (std::string l; std::getline(f, l);) all.push_back(l);
  std::string out = "--- " + path + "\n";
  for (size_t i = all.size() > static_cast<size_t>(lines) ? all.size() - lines : 0; i < all.size();
       ++i)
    out += "  " + all[i] + "\n";
  return out;
}

class AcrossHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0)
      GTEST_SKIP() << "needs root: it creates network namespaces, a veth pair and nftables rules";
    std::string out;
    if (tp::netns_test::run_command({"ip", "netns", "list"}, &out) != 0)
      GTEST_SKIP() << "'ip netns' is not available here (iproute2 missing?): " << out;
    ASSERT_TRUE(std::filesystem::exists(source_dir() + "/deploy/hosts/run.sh"))
        << "no deploy/hosts/run.sh under TP_SOURCE_DIR='" << source_dir()
        << "' (run it with ctest)";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path().string() + "/tp-netns-" + info->name() + "-" +
           std::to_string(getpid());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    // The host profiles require DDS Security; these tests fly the deployment's network paths
    // without it, on purpose (tests/security flies them secured).
    setenv("TP_INSECURE", "1", 1);
    try {
      net_ = std::make_unique<HostPair>(dir_);
    } catch (const tp::netns_test::SetupError& e) {
      GTEST_SKIP() << "cannot build the two-host network here: " << e.what();
    }
  }

  void TearDown() override {
    // Processes first (they live in the namespaces), then the namespaces and the veth pair.
    station_.reset();
    for (auto* c : {&monitor_, &truth_, &vehicle_}) c->reset();
    net_.reset();
    if (!HasFailure() && !dir_.empty()) std::filesystem::remove_all(dir_);  // logs kept on failure
  }

  /// The vehicle host's set with the plant, via the deploy scripts, plus the truth recorder.
  void start_vehicle() {
    vehicle_ = std::make_unique<Child>(
        "vehicle",
        net_->on(Host::Vehicle,
                 {source_dir() + "/deploy/hosts/run.sh", "vehicle", "--with-plant", "--rtf",
                  std::to_string(kRtf), "--start-from", mission(), "--logs", dir_ + "/vehicle"}),
        dir_ + "/vehicle-launch.log");
    vehicle_->set_stop_grace(std::chrono::seconds(8));  // run.sh stops its services first
    truth_ = std::make_unique<Child>(
        "truth",
        net_->on(Host::Vehicle, {TP_NETNS_TRUTH, "--domain", "0", "--profile",
                                 source_dir() + "/deploy/dds/vehicle.xml", "--vehicle-id", "tp1",
                                 "--out", dir_ + "/truth.txt", "--health", dir_ + "/health.txt"}),
        dir_ + "/truth.log");
  }

  /// Waits until every vehicle service reports ok, then 2 s more of bus time, as an operator
  /// waits for a green station before starting: a mission started in the very step fusion gets
  /// its first fix can fly its first metres on an unsettled estimate.
  bool wait_vehicle_ready(std::chrono::seconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    long long ready_stamp = -1;
    while (std::chrono::steady_clock::now() < until) {
      if (ready_stamp < 0) {
        std::map<std::string, std::string> last;
        std::ifstream f(dir_ + "/health.txt");
        long long wall = 0, stamp = 0;
        std::string svc, state;
        while (f >> wall >> stamp >> svc >> state) last[svc] = state;
        bool all = true;
        for (const char* n : {"plant", "motor_io", "fusion", "guidance", "control"})
          all = all && last.count(n) && last[n] == "ok";
        if (all) {
          const auto rows = read_truth(dir_ + "/truth.txt");
          if (!rows.empty()) ready_stamp = rows.back().stamp_ns;
        }
      } else {
        const auto rows = read_truth(dir_ + "/truth.txt");
        if (!rows.empty() && rows.back().stamp_ns - ready_stamp > 2'000'000'000) return true;
      }
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }

  /// tp-station on the surface host (bus clock: the vehicle host runs the plant).
  std::unique_ptr<Child> station(const std::vector<std::string>& args, const std::string& log,
                                 const std::string& clock = "bus") {
    std::vector<std::string> cmd{source_dir() + "/deploy/hosts/tp-station.sh"};
    cmd.insert(cmd.end(), args.begin(), args.end());
    auto c = std::make_unique<Child>(log, net_->on(Host::Surface, cmd), dir_ + "/" + log,
                                     std::map<std::string, std::string>{{"TP_CLOCK", clock}});
    c->set_stop_grace(std::chrono::seconds(8));
    return c;
  }

  std::string logs() const {
    std::string out = tail(dir_ + "/station.log", 25) + tail(dir_ + "/vehicle-launch.log", 8);
    for (const char* n : {"plant", "motor_io", "fusion", "guidance", "control"})
      out += tail(dir_ + "/vehicle/" + n + ".log", 6);
    return out;
  }

  /// Waits until a truth row satisfies `pred` (wall limit); returns it.
  template <class Pred>
  std::optional<TruthRow> wait_truth(Pred pred, std::chrono::seconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    size_t from = 0;
    while (std::chrono::steady_clock::now() < until) {
      const auto rows = read_truth(dir_ + "/truth.txt");
      for (size_t i = from; i < rows.size(); ++i)
        if (pred(rows, i)) return rows[i];
      from = rows.size();
      std::this_thread::sleep_for(50ms);
    }
    return std::nullopt;
  }

  nlohmann::json summary() const {
    std::ifstream f(dir_ + "/run/summary.json");
    if (!f.good()) return {};
    return nlohmann::json::parse(f);
  }

  std::string dir_;
  std::unique_ptr<HostPair> net_;
  std::unique_ptr<Child> vehicle_, truth_, station_, monitor_;
};

}  // namespace

// The lane change of Fig. 12 flown from the surface host over the tether; then a station that
// starts late (after the run) still gets the vehicle's mission state and every service's health.
TEST_F(AcrossHosts, LaneChangeCompletesFromTheSurfaceHost) {
  const auto t0 = std::chrono::steady_clock::now();
  start_vehicle();
  ASSERT_TRUE(wait_vehicle_ready(40s)) << "the vehicle host did not come up\n"
                                       << tail(dir_ + "/health.txt") << logs();
  station_ = station({"run", mission(), "--out", dir_ + "/run"}, "station.log");
  const auto rc = station_->wait(75s);
  ASSERT_TRUE(rc.has_value()) << "the station did not finish within 75 s\n" << logs();
  ASSERT_EQ(*rc, 0) << logs();
  const auto j = summary();
  ASSERT_FALSE(j.is_null()) << logs();
  EXPECT_EQ(j["outcome"], "completed");
  // The system test's bound over loopback (SIL 0.035 m + 0.01 m for the bus).
  EXPECT_LT(j["max_cross_track_m"].get<double>(), 0.045) << logs();
  EXPECT_GT(j["duration_s"].get<double>(), 30.0);  // it really drove the 4.9 m path
  const auto flown = std::chrono::steady_clock::now();

  // A station started now gets the mission state (PathStatus, periodic) and the health of all
  // five services (transient local) as soon as discovery over the tether is done.
  monitor_ = station({"monitor"}, "monitor.log", "system");
  // Each service's Health is the standing WARN of TP_INSECURE=1 (a fault would replace it).
  const std::vector<std::string> wanted{"lane_change_0p1 loaded", "control=WARN",  "fusion=WARN",
                                        "guidance=WARN",          "motor_io=WARN", "plant=WARN"};
  // The monitor prints a block per tick: a "t=" line, then indented vehicle/path/health lines.
  std::string line, last;
  const auto until = std::chrono::steady_clock::now() + 15s;
  while (line.empty() && std::chrono::steady_clock::now() < until) {
    std::istringstream in(slurp(dir_ + "/monitor.log"));
    std::vector<std::string> blocks;
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("t=", 0) == 0) {
        blocks.push_back(l);
      } else if (!blocks.empty() && l.rfind("  ", 0) == 0) {
        blocks.back() += "\n" + l;
      }
    }
    for (const auto& b : blocks) {
      last = b;
      bool all = true;
      for (const auto& w : wanted) all = all && b.find(w) != std::string::npos;
      if (all) {
        line = b;
        break;
      }
    }
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_FALSE(line.empty()) << "a late station did not see the mission state and every "
                             << "service's health within 15 s; last line: " << last;
  EXPECT_FALSE(vehicle_->wait(0ms).has_value()) << "the vehicle set stopped\n" << logs();
  std::cerr << "timing: mission flown in " << std::chrono::duration<double>(flown - t0).count()
            << " s wall, late station "
            << "answered after "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - flown).count()
            << " s\n";
}

// The tether is cut mid-mission. The mission's policy (stop, 5 s) pauses the vehicle once the
// operator has been silent for 5 s of its time; the station reports the loss, and when the link
// is back it reports the paused state, resumes (--resume-after-link-loss) and finishes.
TEST_F(AcrossHosts, LinkCutPausesTheVehicleAndTheStationResyncs) {
  std::string out;
  if (tp::netns_test::run_command(
          {"ip", "netns", "exec", net_->ns(Host::Surface), "nft", "list", "ruleset"}, &out) != 0)
    GTEST_SKIP() << "nftables is not usable here (apt-get install nftables): " << out;
  start_vehicle();
  ASSERT_TRUE(wait_vehicle_ready(40s)) << "the vehicle host did not come up\n"
                                       << tail(dir_ + "/health.txt") << logs();
  station_ = station({"run", mission(), "--out", dir_ + "/run", "--resume-after-link-loss"},
                     "station.log");
  const auto moving = wait_truth(
      [](const std::vector<TruthRow>& r, size_t i) { return r[i].x_m > 1.0 && r[i].vx_m_s > 0.08; },
      40s);
  ASSERT_TRUE(moving) << "the vehicle never got going\n" << logs();

  net_->cut();
  const long long cut_ns = steady_ns();
  const auto wall_after = [&](double bus_s) {
    return cut_ns + static_cast<long long>(bus_s / kRtf * 1e9);
  };
  // Stopped: 1 s of bus time below 2 mm/s. Then hold the cut so the station (3 s wall without
  // status) notices too.
  const auto stopped = wait_truth(
      [&](const std::vector<TruthRow>& r, size_t i) {
        if (r[i].wall_ns < cut_ns || std::abs(r[i].vx_m_s) > 0.002) return false;
        size_t k = i;
        while (k > 0 && r[i].stamp_ns - r[k - 1].stamp_ns <= 1'000'000'000) {
          --k;
          if (std::abs(r[k].vx_m_s) > 0.002 || r[k].wall_ns < cut_ns) return false;
        }
        return k > 0;  // an older row exists: the whole second was seen
      },
      30s);
  ASSERT_TRUE(stopped) << "the vehicle did not stop while the link was cut\n" << logs();
  const long long hold_until = std::max(wall_after(15.0), steady_ns() + 1'500'000'000LL);
  while (steady_ns() < hold_until) std::this_thread::sleep_for(50ms);
  net_->restore();
  const long long restore_ns = steady_ns();

  const auto rc = station_->wait(60s);
  ASSERT_TRUE(rc.has_value()) << "the station did not finish within 60 s of the restore\n"
                              << logs();
  EXPECT_EQ(*rc, 0) << logs();
  EXPECT_EQ(summary()["outcome"], "completed") << logs();

  const auto rows = read_truth(dir_ + "/truth.txt");
  double early_max = 0, cut_max = 0, after_max = 0;
  int cut_rows = 0;
  long long stop_stamp = -1, cut_stamp = -1;
  for (const auto& r : rows) {
    if (r.wall_ns >= cut_ns && cut_stamp < 0) cut_stamp = r.stamp_ns;
    if (r.wall_ns >= cut_ns && r.wall_ns < wall_after(2.0))
      early_max = std::max(early_max, r.vx_m_s);
    if (r.wall_ns >= wall_after(9.0) && r.wall_ns < restore_ns) {
      cut_max = std::max(cut_max, std::abs(r.vx_m_s));
      ++cut_rows;
    }
    if (r.wall_ns >= cut_ns && r.wall_ns < restore_ns && stop_stamp < 0 &&
        std::abs(r.vx_m_s) < 0.01)
      stop_stamp = r.stamp_ns;
    if (r.wall_ns > restore_ns) after_max = std::max(after_max, r.vx_m_s);
  }
  // Policy stop with a 5 s timeout: still driving just after the cut, at rest well after it.
  EXPECT_GT(early_max, 0.05) << "stopped before the link-loss timeout\n" << logs();
  EXPECT_GT(cut_rows, 20) << "too few truth samples while cut";
  EXPECT_LT(cut_max, 0.005) << "moving while the link was cut\n" << logs();
  EXPECT_GT(after_max, 0.08) << "did not drive on after the link came back\n" << logs();
  ASSERT_FALSE(rows.empty());
  EXPECT_GT(rows.back().x_m, 5.3) << "did not reach the end of the path";
  const std::string st = slurp(dir_ + "/station.log");
  EXPECT_NE(st.find("station: link lost"), std::string::npos) << logs();
  EXPECT_NE(st.find("station: link back"), std::string::npos) << logs();
  EXPECT_NE(st.find("paused itself (link-loss policy stop): link lost"), std::string::npos)
      << logs();
  EXPECT_NE(st.find("resume accepted"), std::string::npos) << logs();
  std::cerr << "timing: cut " << (restore_ns - cut_ns) / 1e9 << " s wall ("
            << (restore_ns - cut_ns) / 1e9 * kRtf << " s bus); speed below 0.01 m/s "
            << (stop_stamp - cut_stamp) / 1e9 << " s bus after the cut; finished "
            << (steady_ns() - restore_ns) / 1e9 << " s wall after the restore\n";
}
