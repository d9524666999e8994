// Fault injection against the real multi-process vehicle at 1x real time on the system clock
// (the plant standing in for drives, gyro and fixes): killed and stopped services, a lost fix
// stream, wall-clock steps, forged and poisoned inputs, a geofence crossing; across a tether of
// two network namespaces: partitions, a flapping link, loss and delay, discovery under loss.
// Each test is one row of the failsafe table in the README; deploy/fault-repeat.sh runs each ten
// times and prints pass counts and timings.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "rig.hpp"

using namespace std::chrono_literals;
using tp::fault::max_drive;
using tp::fault::max_omega;
using tp::fault::Observations;
using tp::fault::Rig;
using tp::fault::RigOptions;
using tp::fault::steady_ns;

namespace {

constexpr double kStill = 1e-3;  // [rad/s] "not moving": |true sprocket speed| below this
constexpr long long kS = 1'000'000'000LL;

std::string test_name() {
  const auto* i = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string n = std::string(i->test_suite_name()) + "." + i->name();
  for (char& c : n)
    if (c == '/' || c == '.') c = '_';
  return n;
}

/// Prints a figure the repeat script collects: "figure: name value".
void figure(const std::string& name, double v) {
  std::cout << "figure: " << name << " " << v << std::endl;
}

void sleep_until_ns(long long t) {
  while (steady_ns() < t) std::this_thread::sleep_for(20ms);
}

/// The vehicle is driving: the true sprocket speeds above 1 rad/s and x beyond `x_min`.
bool moving(const Observations& o, double x_min = 0.9) {
  return !o.truth.empty() && o.truth.back().x > x_min &&
         std::min(std::abs(o.truth.back().wl), std::abs(o.truth.back().wr)) > 1.0;
}

/// Wall time of the first drive sample from `from` on after which every drive sample is 0.
long long zero_from(const Observations& o, long long from) {
  long long z = -1;
  for (const auto& d : o.drive) {
    if (d.wall < from) continue;
    const bool zero = !d.enable || (std::abs(d.l) < kStill && std::abs(d.r) < kStill);
    if (!zero) {
      z = -1;
    } else if (z < 0) {
      z = d.wall;
    }
  }
  return z;
}

class Fault : public ::testing::Test {
 protected:
  void make(RigOptions o = {}) {
    rig_ = std::make_unique<Rig>(test_name(), std::move(o));
    if (!rig_->skip_reason().empty()) GTEST_SKIP() << rig_->skip_reason();
  }
  void TearDown() override {
    // The station first: stopped, it writes its run files into the rig's folder.
    run_.reset();
    if (rig_ && !HasFailure() && !rig_->dir().empty()) {
      const std::string d = rig_->dir();
      rig_.reset();
      std::filesystem::remove_all(d);
    }
    rig_.reset();
  }
  /// Starts the vehicle, waits until it is ready, starts `tp-station run` and waits until the
  /// vehicle drives.
  void fly(const std::vector<std::string>& extra = {}) {
    rig_->start();
    ASSERT_TRUE(rig_->wait_ready(60s)) << "the vehicle did not come up\n" << rig_->logs();
    std::vector<std::string> args{"run", rig_->mission_file(), "--out", rig_->dir() + "/run"};
    args.insert(args.end(), extra.begin(), extra.end());
    run_ = rig_->station(args, "station.log");
    ASSERT_TRUE(rig_->wait_for([](const Observations& o) { return moving(o); }, 40s))
        << "the vehicle never got going\n"
        << rig_->logs();
  }
  /// After a fault stop: no motion for `hold_s`, then the operator's `commands` (e.g. resume)
  /// and the vehicle drives again within 15 s.
  void hold_then_rearm(double hold_s, const std::vector<std::string>& commands) {
    const long long t0 = steady_ns();
    sleep_until_ns(t0 + static_cast<long long>(hold_s * kS));
    const auto& o = rig_->observe();
    const double w = max_omega(o, t0);
    figure("max_omega_during_hold_rad_s", w);
    EXPECT_LT(w, kStill) << "the tracks moved during the " << hold_s
                         << " s the operator did nothing\n"
                         << rig_->logs();
    EXPECT_LT(max_drive(o, t0), kStill) << "a drive command went out while latched";
    EXPECT_GT(o.truth.size(), 100u);
    const long long t_arm = steady_ns();
    // 40 s: the station's discovery timeout (20 s) after one rejoin (station.rejoin_after_s).
    for (const auto& c : commands)
      EXPECT_EQ(rig_->station_command({"command", c}, 40s), 0)
          << "the operator's '" << c << "' failed\n"
          << rig_->logs();
    EXPECT_TRUE(
        rig_->wait_for([&](const Observations& ob) { return max_omega(ob, t_arm) > 0.5; }, 15s))
        << "the vehicle did not drive again after the operator's commands\n"
        << rig_->logs();
  }
  std::unique_ptr<Rig> rig_;
  std::unique_ptr<tp::fault::Process> run_;
};

// --- control or guidance SIGKILL / SIGSTOP ----------------------------------------------------

struct KillCase {
  const char* service;
  int signal;
};

class KillOrStop : public Fault, public ::testing::WithParamInterface<KillCase> {};

// The tracks are commanded to 0 within 0.5 s of the lost service's last set-point; after it comes
// back (restarted as systemd would, or SIGCONT) they stay still for 30 s, until the operator acts.
TEST_P(KillOrStop, TracksStopAndStayStoppedUntilTheOperator) {
  const auto c = GetParam();
  const std::string svc = c.service;
  make();
  fly();
  // Cruise a little first: the fault hits a vehicle in steady motion.
  std::this_thread::sleep_for(2s);
  const long long t_fault = steady_ns();
  if (c.signal == SIGKILL) {
    rig_->service(svc).kill_now();
  } else {
    ::kill(rig_->service(svc).pid(), SIGSTOP);
  }
  std::this_thread::sleep_for(2s);
  const auto& o = rig_->observe();
  // The last set-point of the lost service: its last track command (control) or the last mission
  // status from guidance (it publishes the reference in the same step).
  long long last = -1;
  if (svc == "control") {
    for (const auto& x : o.cmd)
      if (x.wall <= t_fault + kS / 2) last = x.wall;
  } else {
    for (const auto& x : o.status)
      if (x.wall <= t_fault + kS / 2) last = x.wall;
  }
  ASSERT_GT(last, 0);
  const long long zero = zero_from(o, last);
  ASSERT_GT(zero, 0) << "the tracks were never commanded to 0\n" << rig_->logs();
  const double dt = (zero - last) / 1e9;
  figure("stop_after_last_setpoint_s", dt);
  EXPECT_LE(dt, 0.5) << "tracks commanded to 0 " << dt << " s after the last set-point\n"
                     << rig_->logs();
  // Back: restarted (kill) or continued (stop).
  if (c.signal == SIGKILL) {
    rig_->start_service(svc);
  } else {
    ::kill(rig_->service(svc).pid(), SIGCONT);
  }
  const std::vector<std::string> rearm = (svc == "guidance" && c.signal == SIGKILL)
                                             ? std::vector<std::string>{"arm", "start"}
                                             : std::vector<std::string>{"resume"};
  hold_then_rearm(30.0, rearm);
  EXPECT_TRUE(rig_->dead().empty()) << rig_->logs();
}

INSTANTIATE_TEST_SUITE_P(
    Fault, KillOrStop,
    ::testing::Values(KillCase{"control", SIGKILL}, KillCase{"control", SIGSTOP},
                      KillCase{"guidance", SIGKILL}, KillCase{"guidance", SIGSTOP}),
    [](const auto& i) {
      return std::string(i.param.service) + (i.param.signal == SIGKILL ? "Kill" : "Stop");
    });

// --- forged RUNNING status + track command, no guidance ---------------------------------------

// Neither guidance nor control runs: the forger's 2 rad/s commands are the only ones on the bus
// (no stronger owner hides them) and its RUNNING status the only status.
TEST_F(Fault, ForgedRunningStatusAndTrackCommandsMoveNothing) {
  RigOptions o;
  o.without = {"guidance", "control"};
  make(o);
  rig_->start();
  ASSERT_TRUE(rig_->wait_ready(60s)) << rig_->logs();
  const long long t0 = steady_ns();
  auto forger = rig_->on_vehicle("forge", [&] {
    std::vector<std::string> a{TP_FAULT_FORGE, "running", "--duration", "6"};
    for (const auto& x : rig_->vehicle_args()) a.push_back(x);
    return a;
  }());
  ASSERT_TRUE(forger->wait(20s).has_value()) << rig_->logs();
  std::this_thread::sleep_for(500ms);
  const auto& ob = rig_->observe();
  int forged_cmds = 0;
  for (const auto& c : ob.cmd)
    if (c.wall > t0 && c.active && c.l > 1.9) ++forged_cmds;
  EXPECT_GT(forged_cmds, 50) << "the forger's commands did not reach the bus\n" << rig_->logs();
  figure("forged_track_commands", forged_cmds);
  EXPECT_LT(max_drive(ob, t0), kStill) << rig_->logs();
  EXPECT_LT(max_omega(ob, t0), kStill) << rig_->logs();
  EXPECT_TRUE(rig_->dead().empty()) << rig_->logs();
}

// --- drive feedback and gyro silent ------------------------------------------------------------

// motor_io (which carries the encoders and the gyro) is stopped for 3 s: fusion's Health names the
// silent encoders (the first stream it checks; the gyro is named when only it is silent) instead
// of staying OK, and is OK again after SIGCONT.
TEST_F(Fault, SilentEncodersAreNamedInFusionsHealth) {
  make();
  rig_->start();
  ASSERT_TRUE(rig_->wait_ready(60s)) << rig_->logs();
  const long long t_stop = steady_ns();
  ::kill(rig_->service("motor_io").pid(), SIGSTOP);
  std::this_thread::sleep_for(3s);
  const long long t_cont = steady_ns();
  ::kill(rig_->service("motor_io").pid(), SIGCONT);
  long long named_at = -1;
  for (const auto& h : rig_->observe().health)
    if (h.service == "fusion" && h.wall > t_stop && h.wall < t_cont + kS / 2 &&
        h.error.find("no track odometry for") != std::string::npos && named_at < 0)
      named_at = h.wall;
  ASSERT_GT(named_at, 0) << "fusion's Health never named the silent encoders\n" << rig_->logs();
  figure("named_after_stop_s", (named_at - t_stop) / 1e9);
  EXPECT_LE((named_at - t_stop) / 1e9, 0.5 + 1.0) << rig_->logs();  // sensor_warn_s + a step
  ASSERT_TRUE(rig_->wait_for(
      [&](const Observations& o) {
        for (auto it = o.health.rbegin(); it != o.health.rend(); ++it)
          if (it->service == "fusion") return it->wall > t_cont && it->state == "ok";
        return false;
      },
      15s))
      << "fusion not OK again after the streams came back\n"
      << rig_->logs();
  EXPECT_TRUE(rig_->dead().empty()) << rig_->logs();
}

// --- fix stream stopped -----------------------------------------------------------------------

// No fixes: the vehicle holds within fusion's fix timeout (5 s) + 1 s. When fixes come back,
// navigation is valid again only after 10 accepted fixes (1 s at 10 Hz), and the vehicle stays
// still until the operator resumes.
TEST_F(Fault, FixStreamStoppedHoldsUntilTenFixesAndAResume) {
  make();
  fly();
  const long long t_off = steady_ns();
  ::kill(rig_->service("plant").pid(), SIGUSR1);
  const bool still = rig_->wait_for(
      [&](const Observations& o) {
        return !o.truth.empty() && o.truth.back().wall > t_off &&
               std::abs(o.truth.back().wl) < kStill && std::abs(o.truth.back().wr) < kStill;
      },
      15s);
  ASSERT_TRUE(still) << "the vehicle did not stop without fixes\n" << rig_->logs();
  const auto& o = rig_->observe();
  long long stop_at = -1;
  for (const auto& t : o.truth)
    if (t.wall > t_off && std::abs(t.wl) < kStill && std::abs(t.wr) < kStill && stop_at < 0)
      stop_at = t.wall;
  const double held_s = (stop_at - t_off) / 1e9;
  figure("hold_after_fixes_stopped_s", held_s);
  EXPECT_LE(held_s, 5.0 + 1.0) << rig_->logs();
  bool invalid = false;
  for (const auto& n : o.nav)
    if (n.wall > t_off && !n.valid) invalid = true;
  EXPECT_TRUE(invalid) << "navigation never went invalid";
  // Fixes back: count how long until valid.
  std::this_thread::sleep_for(1s);
  const long long t_on = steady_ns();
  ::kill(rig_->service("plant").pid(), SIGUSR2);
  ASSERT_TRUE(rig_->wait_for(
      [&](const Observations& ob) {
        return !ob.nav.empty() && ob.nav.back().valid && ob.nav.back().wall > t_on;
      },
      10s))
      << rig_->logs();
  long long valid_at = -1;
  for (const auto& n : rig_->observe().nav)
    if (n.wall > t_on && n.valid && valid_at < 0) valid_at = n.wall;
  const double revalid_s = (valid_at - t_on) / 1e9;
  figure("valid_after_fixes_back_s", revalid_s);
  EXPECT_GE(revalid_s, 0.85) << "valid again before 10 fixes at 10 Hz";
  hold_then_rearm(5.0, {"resume"});
}

// --- wall clock stepped on the vehicle ---------------------------------------------------------

/// Steps this machine's wall clock (CLOCK_REALTIME) by `s` seconds and undoes every step it made
/// when it goes, whatever happens in between. The monotonic clock is not touched.
class WallClockStep {
 public:
  bool step(double s) {
    timespec t{};
    clock_gettime(CLOCK_REALTIME, &t);
    const long long ns = t.tv_sec * 1'000'000'000LL + t.tv_nsec + static_cast<long long>(s * 1e9);
    t.tv_sec = ns / 1'000'000'000LL;
    t.tv_nsec = ns % 1'000'000'000LL;
    if (clock_settime(CLOCK_REALTIME, &t) != 0) return false;
    net_s_ += s;
    return true;
  }
  ~WallClockStep() {
    if (net_s_ != 0) step(-net_s_);
  }

 private:
  double net_s_ = 0;
};

// The vehicle host's wall clock is stepped back 20 s and then forward 20 s mid-mission, as an NTP
// correction or an operator would (the monotonic clock runs on): motor_io keeps its 100 Hz (gap
// between drive commands <= 20 ms, its loop thread at SCHED_FIFO as configured, while a loop timed
// on the wall clock would stall for the 20 s of the step), no service exits, the mission goes on.
// The real clock is stepped (root, CAP_SYS_TIME), not libfaketime's: under libfaketime Fast DDS's
// timed locks (pthread_mutex_timedlock against the kernel's real CLOCK_REALTIME, deadline from the
// faked one) fail at once after a step back and drop samples, which a real step does not do.
TEST_F(Fault, WallClockStepsChangeNoPeriod) {
  {
    WallClockStep probe;
    if (geteuid() != 0 || !probe.step(0.0))
      GTEST_SKIP() << "needs root (CAP_SYS_TIME) to step the wall clock";
  }
  make();
  fly();
  const long long t0 = steady_ns();
  WallClockStep clock;
  std::this_thread::sleep_for(3s);
  const long long t_back = steady_ns();
  ASSERT_TRUE(clock.step(-20.0));
  std::this_thread::sleep_for(5s);
  const long long t_fwd = steady_ns();
  ASSERT_TRUE(clock.step(+20.0));
  std::this_thread::sleep_for(5s);
  const long long t1 = steady_ns();
  const auto& ob = rig_->observe();
  constexpr long long kMaxGap_ns = 20'000'000;
  long long prev = -1, worst = 0, worst_rx = 0, prev_rx = -1;
  int n = 0;
  for (const auto& d : ob.drive) {
    if (d.wall < t0 || d.wall > t1) continue;
    if (prev >= 0 && d.stamp - prev > kMaxGap_ns)
      std::cout << "gap of " << (d.stamp - prev) / 1e6 << " ms at " << (d.wall - t_back) / 1e9
                << " s after the step back (" << (d.wall - t_fwd) / 1e9
                << " s after the step forward)\n";
    if (prev >= 0) worst = std::max(worst, d.stamp - prev);
    if (prev_rx >= 0) worst_rx = std::max(worst_rx, d.wall - prev_rx);
    prev = d.stamp;
    prev_rx = d.wall;
    ++n;
  }
  figure("max_drive_command_gap_ms", worst / 1e6);
  figure("max_drive_reception_gap_ms", worst_rx / 1e6);
  EXPECT_GT(n, 1000) << "drive commands missing\n" << rig_->logs();
  EXPECT_LE(worst, kMaxGap_ns) << "gap of " << worst / 1e6 << " ms between drive commands\n"
                               << rig_->logs();
  EXPECT_TRUE(rig_->dead().empty()) << rig_->logs();
  EXPECT_TRUE(moving(rig_->observe(), 0.0)) << "the mission stopped\n" << rig_->logs();
}

// --- poisoned inputs ----------------------------------------------------------------------------

/// GET /api/state on 127.0.0.1:port; returns the milliseconds it took, or -1. `server_ms`: the
/// part the server spent answering (its Server-Timing "state;dur="), the rest being the round
/// trip and waiting for a core.
double api_state_ms(int port, std::string* body = nullptr, double* server_ms = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  timeval tv{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  const std::string req = "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nConnection: close\r\n\r\n";
  if (send(fd, req.data(), req.size(), 0) < 0) {
    close(fd);
    return -1;
  }
  std::string resp;
  char buf[8192];
  ssize_t n;
  while ((n = recv(fd, buf, sizeof buf, 0)) > 0) resp.append(buf, static_cast<size_t>(n));
  close(fd);
  if (resp.rfind("HTTP/1.1 200", 0) != 0) return -1;
  if (server_ms) {
    std::smatch m;
    const std::string head = resp.substr(0, resp.find("\r\n\r\n"));
    *server_ms =
        std::regex_search(head, m, std::regex("state;dur=([0-9.]+)")) ? std::stod(m[1]) : -1;
  }
  if (body) *body = resp.substr(std::min(resp.size(), resp.find("\r\n\r\n") + 4));
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// One sample stamped a day ahead, then NaN, +inf and -inf in each double field, on every topic a
// vehicle service reads: all rejected, navigation stays valid, nothing exits, and the web
// station's /api/state keeps answering within 100 ms.
TEST_F(Fault, PoisonedSamplesOnEveryTopicAreRejected) {
  make();
  rig_->start();
  ASSERT_TRUE(rig_->wait_ready(60s)) << rig_->logs();
  // Upload a mission so guidance holds one (a forged mission must not replace it).
  ASSERT_EQ(rig_->station_command({"upload", rig_->mission_file()}, 40s), 0) << rig_->logs();
  auto web = rig_->station({"serve", "--port", "0", "--mission", rig_->mission_file()}, "web.log");
  int port = 0;
  ASSERT_TRUE(rig_->wait_for(
      [&](const Observations&) {
        std::smatch m;
        const std::string s = Rig::slurp(rig_->dir() + "/web.log");
        if (std::regex_search(s, m, std::regex("127\\.0\\.0\\.1:([0-9]+)"))) port = std::stoi(m[1]);
        return port > 0 && api_state_ms(port) >= 0;
      },
      30s))
      << rig_->logs();
  const long long t0 = steady_ns();
  std::atomic<bool> done{false};
  std::vector<double> lat;
  double worst_server = 0;
  int failures = 0;
  std::thread poll([&] {
    while (!done.load()) {
      double server = 0;
      const double ms = api_state_ms(port, nullptr, &server);
      if (ms < 0) {
        ++failures;
      } else {
        lat.push_back(ms);
        worst_server = std::max(worst_server, server);
      }
      std::this_thread::sleep_for(50ms);
    }
  });
  auto forger = rig_->on_vehicle("forge", [&] {
    std::vector<std::string> a{TP_FAULT_FORGE, "poison"};
    for (const auto& x : rig_->vehicle_args()) a.push_back(x);
    return a;
  }());
  const auto rc = forger->wait(120s);
  std::this_thread::sleep_for(2s);
  done = true;
  poll.join();
  ASSERT_TRUE(rc.has_value()) << "the forger hung\n" << rig_->logs();
  EXPECT_EQ(*rc, 0) << rig_->logs();
  const std::string forged = Rig::slurp(rig_->dir() + "/forge.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(forged, m, std::regex("forged ([0-9]+) samples"))) << forged;
  figure("forged_samples", std::stod(m[1]));
  const auto& ob = rig_->observe();
  for (const auto& n : ob.nav)
    if (n.wall > t0) {
      EXPECT_TRUE(n.valid) << "navigation went invalid at " << (n.wall - t0) / 1e9 << " s\n"
                           << rig_->logs();
      if (!n.valid) break;
    }
  EXPECT_TRUE(rig_->dead().empty()) << rig_->logs();
  EXPECT_TRUE(web->alive()) << rig_->logs();
  double worst = 0;
  for (double x : lat) worst = std::max(worst, x);
  figure("api_state_max_ms", worst);
  figure("api_state_server_max_ms", worst_server);
  figure("api_state_requests", lat.size());
  EXPECT_EQ(failures, 0) << "/api/state failed " << failures << " times";
  EXPECT_GT(lat.size(), 20u);
  EXPECT_LT(worst, 100.0) << "/api/state took " << worst << " ms";
  // Counted: each vehicle service's Health names rejected input after the poison.
  for (const char* svc : {"motor_io", "fusion", "guidance", "control"}) {
    bool counted = false;
    for (const auto& h : ob.health)
      if (h.service == svc && h.wall > t0 && h.error.find("reject") != std::string::npos)
        counted = true;
    EXPECT_TRUE(counted) << svc << " never reported rejected input in its Health\n" << rig_->logs();
  }
  // The mission guidance holds is still the operator's.
  std::string body;
  ASSERT_GE(api_state_ms(port, &body), 0);
  EXPECT_NE(body.find("lane_change_0p1"), std::string::npos) << body.substr(0, 400);
  EXPECT_EQ(body.find("\"forged\""), std::string::npos) << "a forged mission was loaded";
  // The valid mission stamped a day ahead was judged by its stamp.
  EXPECT_NE(Rig::slurp(rig_->dir() + "/guidance.log").find("mission 'forged' rejected: stamped "),
            std::string::npos)
      << rig_->logs();
}

// --- geofence ------------------------------------------------------------------------------------

// motor_io's operating region ends at x = 3.0 m (margin 0.3 m) while the mission runs on to
// x = 5.5 m: the tracks stop before the vehicle passes x = 3.3 m, latched (geofence) until the
// operator acts, whatever guidance asks.
TEST_F(Fault, MissionPastTheRegionStopsInsideTheMargin) {
  RigOptions o;
  o.extra["motor_io"] = {"--set", "region.x_max_m=3.0"};
  make(o);
  fly();
  ASSERT_TRUE(rig_->wait_for(
      [](const Observations& ob) {
        for (const auto& d : ob.odo)
          if (d.latched && d.cause == 6) return true;
        return false;
      },
      60s))
      << "motor_io never stopped at the fence\n"
      << rig_->logs();
  std::this_thread::sleep_for(5s);
  const auto& ob = rig_->observe();
  double x_max = 0;
  for (const auto& t : ob.truth) x_max = std::max(x_max, t.x);
  figure("max_x_m", x_max);
  EXPECT_LT(x_max, 3.3) << "the vehicle passed region + margin\n" << rig_->logs();
  EXPECT_GT(x_max, 2.5) << "stopped long before the fence";
  EXPECT_LT(max_omega(ob, steady_ns() - 3 * kS), kStill);
  // The operator cannot drive it on past the fence.
  rig_->station_command({"command", "resume"}, 20s);
  std::this_thread::sleep_for(3s);
  double x_after = 0;
  for (const auto& t : rig_->observe().truth) x_after = std::max(x_after, t.x);
  EXPECT_LT(x_after, 3.3) << rig_->logs();
}

// Guidance's own operating region ends at x = 3.0 m while the station's (the bed) holds the whole
// lane change: the station sends the mission, guidance refuses it on arrival, naming the region,
// and the tracks never turn.
TEST_F(Fault, MissionPastGuidancesRegionIsRefusedOnTheVehicle) {
  RigOptions o;
  o.extra["guidance"] = {"--set", "region.x_max_m=3.0"};
  make(o);
  rig_->start();
  ASSERT_TRUE(rig_->wait_ready(60s)) << "the vehicle did not come up\n" << rig_->logs();
  const long long t0 = steady_ns();
  run_ = rig_->station({"run", rig_->mission_file(), "--out", rig_->dir() + "/run", "--force"},
                       "station.log");
  const auto rc = run_->wait(60s);
  ASSERT_TRUE(rc.has_value()) << "the station did not give up\n" << rig_->logs();
  EXPECT_NE(*rc, 0) << rig_->logs();
  const std::string glog = Rig::slurp(rig_->dir() + "/guidance.log");
  EXPECT_NE(glog.find("rejected: mission '"), std::string::npos) << glog;
  EXPECT_NE(glog.find("is outside the operating region"), std::string::npos) << glog;
  const auto& ob = rig_->observe();
  EXPECT_LT(max_omega(ob, t0), kStill) << "the tracks turned\n" << rig_->logs();
  EXPECT_LT(max_drive(ob, t0), kStill) << "a drive command went out";
}

// --- a run far off its path is not "completed" -------------------------------------------------

// The station judges the run against the mission's tolerance: a lane change (about 10 mm max
// cross-track) whose mission accepts 2 mm reaches the end but is reported degraded with the
// figure and exit code 5, never a plain "completed", however loose the station's own limit.
TEST_F(Fault, RunBeyondTheToleranceIsReportedDegraded) {
  make();
  const std::string strict = rig_->dir() + "/strict.yaml";
  {
    std::ofstream f(strict);
    f << "tolerance: {cross_track_m: 0.002}\n" << Rig::slurp(rig_->mission_file());
  }
  rig_->start();
  ASSERT_TRUE(rig_->wait_ready(60s)) << "the vehicle did not come up\n" << rig_->logs();
  run_ = rig_->station(
      {"run", strict, "--out", rig_->dir() + "/run", "--set", "station.degraded_cross_track_m=1.0"},
      "station.log");
  const auto rc = run_->wait(120s);
  ASSERT_TRUE(rc.has_value()) << rig_->logs();
  EXPECT_EQ(*rc, 5) << rig_->logs();
  std::ifstream f(rig_->dir() + "/run/summary.json");
  const auto j = nlohmann::json::parse(f, nullptr, false);
  ASSERT_TRUE(j.is_object()) << rig_->logs();
  EXPECT_EQ(j["outcome"], "degraded");
  const std::string log = Rig::slurp(rig_->dir() + "/station.log");
  EXPECT_NE(log.find("mission DEGRADED: reached the end with max cross-track"), std::string::npos)
      << log;
  EXPECT_NE(log.find("(limit 0.002 m, the mission's)"), std::string::npos) << log;
  figure("max_cross_track_m", j["max_cross_track_m"].get<double>());
}

// --- across the tether (two network namespaces) ------------------------------------------------

constexpr int kStopLinkLost = 3;        // PathStatus.stop_cause STOP_LINK_LOST
constexpr double kLinkTimeout_s = 5.0;  // lane_change_0p1's link_loss timeout_s

class Tether : public Fault {
 protected:
  /// `surface_on_root`: the surface host is this machine's own namespace (needed for delay).
  void make_tether(bool surface_on_root = false) {
    RigOptions o;
    o.two_hosts = true;
    o.surface_on_root = surface_on_root;
    make(o);
  }
  /// Entries into PAUSED for link loss from `from` on.
  static int link_pauses(const Observations& o, long long from) {
    int n = 0;
    bool paused = false;
    for (const auto& st : o.status) {
      if (st.wall < from) continue;
      const bool p = st.state == "paused" && st.cause == kStopLinkLost;
      if (p && !paused) ++n;
      paused = st.state == "paused";
    }
    return n;
  }
  nlohmann::json summary() const {
    std::ifstream f(rig_->dir() + "/run/summary.json");
    if (!f.good()) return {};
    return nlohmann::json::parse(f, nullptr, false);
  }
};

struct PartitionCase {
  Rig::Dir dir;
  const char* name;
};
class Partition : public Tether, public ::testing::WithParamInterface<PartitionCase> {};

// One direction of the tether dropped: the vehicle pauses with the tracks at 0 within the link
// timeout + 0.5 s (the station's heartbeat echoes the newest status it heard, so a vehicle that
// still hears the station but is not heard counts the link as lost too); 30 s after the link
// heals it is still paused, until the operator resumes.
TEST_P(Partition, PausesWithinTheLinkTimeoutAndStaysPausedUntilResume) {
  make_tether();
  if (HasFatalFailure() || IsSkipped()) return;
  fly();
  std::this_thread::sleep_for(2s);
  const long long t_cut = steady_ns();
  rig_->cut(GetParam().dir);
  ASSERT_TRUE(rig_->wait_for(
      [&](const Observations& o) {
        return !o.truth.empty() && o.truth.back().wall > t_cut &&
               std::abs(o.truth.back().wl) < kStill && std::abs(o.truth.back().wr) < kStill;
      },
      20s))
      << "the vehicle kept driving on a cut link\n"
      << rig_->logs();
  const auto& o = rig_->observe();
  long long still = -1;
  for (const auto& t : o.truth)
    if (t.wall > t_cut && std::abs(t.wl) < kStill && std::abs(t.wr) < kStill && still < 0)
      still = t.wall;
  // "Tracks at 0": the drive set-points (the sprockets then coast down with the motor's lag).
  const long long zero = zero_from(o, t_cut);
  ASSERT_GT(zero, 0) << rig_->logs();
  const double dt = (zero - t_cut) / 1e9;
  figure("tracks_commanded_0_after_cut_s", dt);
  figure("sprockets_still_after_cut_s", (still - t_cut) / 1e9);
  EXPECT_LE(dt, kLinkTimeout_s + 0.5) << rig_->logs();
  EXPECT_GE(dt, kLinkTimeout_s - 1.0) << "stopped long before the link-loss timeout";
  EXPECT_GE(link_pauses(o, t_cut), 1) << "no link-loss pause in PathStatus\n" << rig_->logs();
  std::this_thread::sleep_for(2s);
  rig_->heal();
  hold_then_rearm(30.0, {"resume"});
}

INSTANTIATE_TEST_SUITE_P(Fault, Partition,
                         ::testing::Values(PartitionCase{Rig::Dir::ToVehicle, "SurfaceToVehicle"},
                                           PartitionCase{Rig::Dir::ToSurface, "VehicleToSurface"}),
                         [](const auto& i) { return std::string(i.param.name); });

// The tether flaps, 1 s up and 1 s down, for 60 s: at most one failsafe entry, and no motion
// after it if there is one.
TEST_F(Tether, FlappingLinkAtMostOneFailsafeAndNoMotionAfterIt) {
  make_tether();
  if (HasFatalFailure() || IsSkipped()) return;
  fly();
  const long long t0 = steady_ns();
  for (int i = 0; i < 30; ++i) {
    rig_->cut(Rig::Dir::Both);
    std::this_thread::sleep_for(1s);
    rig_->heal();
    std::this_thread::sleep_for(1s);
  }
  std::this_thread::sleep_for(2s);
  const auto& o = rig_->observe();
  const int n = link_pauses(o, t0);
  figure("failsafe_entries", n);
  EXPECT_LE(n, 1) << rig_->logs();
  if (n == 1) {
    long long at = -1;
    for (const auto& st : o.status)
      if (st.wall > t0 && st.state == "paused" && at < 0) at = st.wall;
    EXPECT_LT(max_omega(o, at + kS), kStill) << "moved after the failsafe\n" << rig_->logs();
  }
  bool latched = false;
  for (const auto& d : o.odo)
    if (d.wall > t0 && d.latched) latched = true;
  if (n == 0) {
    EXPECT_FALSE(latched) << "a drive latch without a failsafe entry";
  }
}

// 10 % loss and 200 +- 20 ms delay each way on the tether: the lane change completes with no
// failsafe and the SIL-class tracking (max cross-track <= 0.03 m).
TEST_F(Tether, LossAndDelayLaneChangeCompletes) {
  make_tether(true);
  if (HasFatalFailure() || IsSkipped()) return;
  rig_->impair(10, 200, 20);
  fly();
  const long long t0 = steady_ns();
  const auto rc = run_->wait(120s);
  ASSERT_TRUE(rc.has_value()) << "the run did not finish\n" << rig_->logs();
  EXPECT_EQ(*rc, 0) << rig_->logs();
  const auto j = summary();
  ASSERT_FALSE(j.is_discarded() || j.is_null()) << rig_->logs();
  EXPECT_EQ(j["outcome"], "completed") << rig_->logs();
  const double xt = j["max_cross_track_m"].get<double>();
  figure("max_cross_track_m", xt);
  EXPECT_LE(xt, 0.03);
  const auto& o = rig_->observe();
  EXPECT_EQ(link_pauses(o, t0), 0) << rig_->logs();
  for (const auto& d : o.odo)
    if (d.wall > t0 && d.latched && d.cause != 0) {
      ADD_FAILURE() << "a drive latch (cause " << d.cause << ") during the run";
      break;
    }
}

// 30 % loss: the mission completes or holds, and no track command older than 0.5 s ever
// reaches the driver (every drive set-point follows a command stamped within 0.5 s).
TEST_F(Tether, ThirtyPercentLossNoOldCommandReachesTheDriver) {
  make_tether();
  if (HasFatalFailure() || IsSkipped()) return;
  rig_->impair(30, 0, 0);
  fly();
  const auto rc = run_->wait(120s);
  const auto& o = rig_->observe();
  const auto j = summary();
  const std::string outcome = j.is_object() ? j.value("outcome", "?") : "still running";
  std::cout << "outcome: " << outcome << "\n";
  figure("completed", outcome == "completed" ? 1 : 0);
  if (!rc) {
    // Still running: it must be holding, not driving on without the operator.
    EXPECT_FALSE(o.status.empty());
  } else {
    EXPECT_TRUE(outcome == "completed" || outcome == "paused" || outcome == "link lost")
        << outcome << "\n"
        << rig_->logs();
  }
  size_t ci = 0;
  long long last_cmd_stamp = -1;
  double worst = 0;
  for (const auto& d : o.drive) {
    while (ci < o.cmd.size() && o.cmd[ci].wall <= d.wall) {
      if (o.cmd[ci].active) last_cmd_stamp = std::max(last_cmd_stamp, o.cmd[ci].stamp);
      ++ci;
    }
    if (!d.enable || (std::abs(d.l) < kStill && std::abs(d.r) < kStill)) continue;
    ASSERT_GE(last_cmd_stamp, 0) << "a drive set-point with no track command before it";
    worst = std::max(worst, (d.stamp - last_cmd_stamp) / 1e9);
  }
  figure("oldest_command_behind_a_drive_setpoint_s", worst);
  EXPECT_LE(worst, 0.5);
}

// Discovery under 10 % loss and 200 ms delay: the station refuses to arm while a vehicle
// endpoint is missing (motor_io is started only once the station waits), naming what is missing,
// and arms within 10 s of motor_io's start.
TEST_F(Tether, DiscoveryUnderLossArmsOnlyWhenEverythingMatched) {
  RigOptions o;
  o.two_hosts = true;
  o.surface_on_root = true;
  o.without = {"motor_io"};
  make(o);
  if (HasFatalFailure() || IsSkipped()) return;
  rig_->impair(10, 200, 20);
  rig_->start();
  // Without motor_io fusion has no odometry: wait only for guidance to be up.
  ASSERT_TRUE(rig_->wait_for(
      [](const Observations& ob) {
        for (const auto& h : ob.health)
          if (h.service == "guidance") return true;
        return false;
      },
      60s))
      << rig_->logs();
  run_ = rig_->station({"run", rig_->mission_file(), "--out", rig_->dir() + "/run"}, "station.log");
  const auto log = [&] { return Rig::slurp(rig_->dir() + "/station.log"); };
  ASSERT_TRUE(rig_->wait_for(
      [&](const Observations&) { return log().find("arm refused") != std::string::npos; }, 30s))
      << rig_->logs();
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(log().find("arm accepted"), std::string::npos) << "armed without motor_io";
  const long long t_motor = steady_ns();
  rig_->start_service("motor_io");
  ASSERT_TRUE(rig_->wait_for(
      [&](const Observations&) { return log().find("arm accepted") != std::string::npos; }, 30s))
      << rig_->logs();
  const double armed_s = (steady_ns() - t_motor) / 1e9;
  figure("armed_after_motor_io_start_s", armed_s);
  EXPECT_LE(armed_s, 10.0);
  const std::string l = log();
  const auto refused = l.find("arm refused: not yet matched:");
  ASSERT_NE(refused, std::string::npos) << l;
  const std::string line = l.substr(refused, l.find('\n', refused) - refused);
  std::cout << line << "\n";
  EXPECT_NE(line.find("motor_io"), std::string::npos) << "the refusal does not name motor_io";
  EXPECT_LT(refused, l.find("arm accepted"));
  ASSERT_TRUE(rig_->wait_for([](const Observations& ob) { return moving(ob); }, 40s))
      << "armed but never drove\n"
      << rig_->logs();
}

}  // namespace
