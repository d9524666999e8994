// bench_system: whole-system figures of trackpilot, a program that prints them (not a test).
//
//  1. sil: the in-process stack (tp::sil::run_mission, plant + fusion + guidance + control +
//     motor I/O gate, no DDS) on a paper manoeuvre as fast as it runs: simulated s / wall s.
//  2. rtf: the multi-process stack (deploy/launch.sh sim --rtf R) flying the same mission with
//     tp-station run, for each requested R: bus time / wall time while the mission runs (from the
//     guidance's PathStatus stamps, the bus clock), outcome and cross-track error.
//  3. resources: VmRSS / VmHWM (/proc/<pid>/status) and CPU (utime + stime of /proc/<pid>/stat)
//     of each service over a steady window while a mission runs, at --resource-rtf (1: real
//     time, as on the vehicle) and at every rtf of part 2.
//  4. startup: from launching a set (launch.sh vehicle: system clock, no plant; launch.sh sim:
//     with the plant at rtf 1) to the first TrackSpeedCommand and the first MotorDrive seen by a
//     subscriber that was on the bus before the launch.
//
//   bench_system [--mission FILE] [--rtfs 10,20,30,50,100] [--only sil,rtf,resources,startup]
//                [--out FILE.md]
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <dirent.h>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <set>

#include "bench_common.hpp"
#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "guidance/mission.hpp"
#include "sim/sil/sil_runner.hpp"

namespace {

namespace msg = tp::msg;
using tp::bench::fmt;
using tp::bench::mono_ns;

std::string g_source = TP_SOURCE_DIR;
std::string g_bin;

std::atomic<bool> g_interrupted{false};
void on_signal(int) {
  g_interrupted = true;
}

// ---- /proc ----------------------------------------------------------------------------------

struct ProcSample {
  std::string name;
  long rss_kb = -1, hwm_kb = -1;
  double cpu_s = -1;  // utime + stime [s]
};

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

/// The direct children of `parent` (from the ppid field of /proc/<pid>/stat).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string s = read_all("/proc/" + n + "/stat");
    const auto close = s.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(s.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(n)));
  }
  closedir(d);
  return out;
}

std::optional<ProcSample> sample(pid_t pid) {
  ProcSample p;
  p.cpu_s = tp::bench::cpu_s(pid);
  if (p.cpu_s < 0) return std::nullopt;
  p.name = read_all("/proc/" + std::to_string(pid) + "/comm");
  while (!p.name.empty() && p.name.back() == '\n') p.name.pop_back();
  std::istringstream st(read_all("/proc/" + std::to_string(pid) + "/status"));
  std::string line;
  while (std::getline(st, line)) {
    if (line.rfind("VmRSS:", 0) == 0) p.rss_kb = std::stol(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) p.hwm_kb = std::stol(line.substr(6));
  }
  return p;
}

struct ProcUsage {
  std::string name;
  double rss_mib = NAN, hwm_mib = NAN, cpu_pct = NAN;
};

/// Usage of `pids` between two snapshots `dt_s` apart (CPU in % of one core).
std::vector<ProcUsage> usage(const std::map<pid_t, ProcSample>& a,
                             const std::map<pid_t, ProcSample>& b, double dt_s) {
  std::vector<ProcUsage> out;
  for (const auto& [pid, s1] : b) {
    auto it = a.find(pid);
    if (it == a.end()) continue;
    ProcUsage u;
    u.name = s1.name;
    u.rss_mib = s1.rss_kb / 1024.0;
    u.hwm_mib = s1.hwm_kb / 1024.0;
    u.cpu_pct = (s1.cpu_s - it->second.cpu_s) / dt_s * 100.0;
    out.push_back(u);
  }
  std::sort(out.begin(), out.end(),
            [](const ProcUsage& x, const ProcUsage& y) { return x.name < y.name; });
  return out;
}

std::map<pid_t, ProcSample> snapshot(const std::vector<pid_t>& pids) {
  std::map<pid_t, ProcSample> m;
  for (pid_t p : pids)
    if (auto s = sample(p)) m[p] = *s;
  return m;
}

// ---- processes --------------------------------------------------------------------------------

std::vector<std::string> common_args(int domain) {
  const std::string d = g_source + "/deploy";
  return {"--domain",     std::to_string(domain),
          "--profile",    d + "/dds/trackpilot.xml",
          "--config",     d + "/config/vehicle.yaml",
          "--config",     d + "/config/sim.yaml",
          "--vehicle-id", "tp1"};
}

std::unique_ptr<tp::bench::Child> launch(const std::string& set, int domain, double rtf,
                                         const std::string& mission, const std::string& logs) {
  std::vector<std::string> argv{"/bin/bash",
                                g_source + "/deploy/launch.sh",
                                set,
                                "--domain",
                                std::to_string(domain),
                                "--rtf",
                                fmt("%g", rtf),
                                "--logs",
                                logs};
  if (!mission.empty()) {
    argv.push_back("--start-from");
    argv.push_back(mission);
  }
  return std::make_unique<tp::bench::Child>("launch", argv, logs + "/launch.log");
}

/// Waits until every service of a set runs under launch.sh (its children, by executable name;
/// launch.sh's own subshells are skipped) and returns their pids.
std::vector<pid_t> wait_services(tp::bench::Child& l, const std::vector<std::string>& names,
                                 double timeout_s) {
  const auto until = mono_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (mono_ns() < until && l.alive()) {
    std::vector<pid_t> found;
    std::set<std::string> seen;
    for (pid_t p : children_of(l.pid())) {
      std::string comm = read_all("/proc/" + std::to_string(p) + "/comm");
      while (!comm.empty() && comm.back() == '\n') comm.pop_back();
      if (std::find(names.begin(), names.end(), comm) != names.end()) {
        found.push_back(p);
        seen.insert(comm);
      }
    }
    if (seen.size() == names.size()) return found;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw std::runtime_error("launch.sh did not start all " + std::to_string(names.size()) +
                           " services");
}

const std::vector<std::string> kSimSet{"tp-plant", "tp-motor-io", "tp-fusion", "tp-guidance",
                                       "tp-control"};
const std::vector<std::string> kVehicleSet{"tp-motor-io", "tp-fusion", "tp-guidance", "tp-control"};

/// Stops launch.sh (it stops its services) and makes sure none of them is left.
void stop_set(std::unique_ptr<tp::bench::Child>& l, const std::vector<pid_t>& services) {
  if (!l) return;
  l->stop(SIGTERM, std::chrono::milliseconds(8000));
  for (pid_t p : services)
    if (::kill(p, 0) == 0) ::kill(p, SIGKILL);
  l.reset();
}

// ---- what the bench sees on the bus -------------------------------------------------------------

/// PathStatus stream: (wall, bus stamp, state) of each sample, taken in the listener.
struct StatusLog {
  std::mutex m;
  std::vector<std::tuple<std::int64_t, std::int64_t, std::uint8_t>> v;
  void clear() {
    std::lock_guard<std::mutex> lk(m);
    v.clear();
  }
  /// Wall time of the first sample in `state` after `after`, or -1.
  std::int64_t first(std::uint8_t state, std::int64_t after = 0) {
    std::lock_guard<std::mutex> lk(m);
    for (const auto& [w, s, st] : v)
      if (st == state && w > after) return w;
    return -1;
  }
};

/// First arrival [CLOCK_MONOTONIC ns] of a topic, recorded in the listener.
struct FirstSeen {
  std::atomic<std::int64_t> t{-1};
  void reset() { t = -1; }
  void hit() {
    std::int64_t none = -1;
    t.compare_exchange_strong(none, mono_ns());
  }
};

// ---- parts
// ----------------------------------------------------------------------------------------

struct RtfRun {
  double rtf_set = 0, rtf_measured = NAN, mission_s = NAN, wall_s = NAN;
  int station_rc = -1;
  std::string summary;  // the station's one-line summary
  double cross_track_max_m = NAN;
  std::vector<ProcUsage> procs;  // over the running window
  double window_s = NAN;
  std::string load;          // load averages before the flight
  bool gave_up = false;      // paused for 3 s: stopped by the bench
  std::string pause_reason;  // guidance's first warning, if any
};

/// Flies `mission` on the multi-process stack at `rtf`. `window_s` > 0: only that much wall time
/// of the running mission (for resources at low rtf), then stops.
RtfRun fly(tp::bus::Bus& bus, StatusLog& status, const std::string& mission, double rtf,
           double window_s, const std::string& dir) {
  RtfRun r;
  r.rtf_set = rtf;
  const std::string logs = dir + "/rtf" + fmt("%g", rtf) + (window_s > 0 ? "_window" : "");
  std::filesystem::create_directories(logs);
  status.clear();
  auto l = launch("sim", bus.domain_id(), rtf, mission, logs);
  std::vector<pid_t> services;
  try {
    services = wait_services(*l, kSimSet, 10);
    std::vector<std::string> argv{g_bin + "/tp-station", "run", mission};
    for (const auto& a : common_args(bus.domain_id())) argv.push_back(a);
    tp::bench::Child station("station", argv, logs + "/station.log");
    std::vector<pid_t> watched = services;
    watched.push_back(station.pid());
    // Wait for the mission to run, then take the resource window.
    std::int64_t t_run = -1;
    const auto give_up = mono_ns() + 60'000'000'000LL;
    while ((t_run = status.first(msg::MS_RUNNING)) < 0) {
      if (!station.alive() || mono_ns() > give_up || g_interrupted)
        throw std::runtime_error(std::string("mission did not start (") +
                                 (g_interrupted      ? "interrupted"
                                  : !station.alive() ? "station exited"
                                                     : "60 s") +
                                 ") at rtf " + fmt("%g", rtf) + " (logs in " + logs + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Skip the first wall second of running (the start from rest), then sample every 0.25 s.
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(
        t_run + std::min<std::int64_t>(1'000'000'000LL, static_cast<std::int64_t>(50e9 / rtf)))));
    auto s0 = snapshot(watched);
    const std::int64_t w0 = mono_ns();
    auto s1 = s0;
    std::int64_t w1 = w0;
    const auto stop_at =
        window_s > 0 ? w0 + static_cast<std::int64_t>(window_s * 1e9) : std::int64_t{0};
    while (station.alive() && !g_interrupted) {
      if (window_s > 0 && mono_ns() >= stop_at) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      // Only while the mission still runs: the snapshot after completion is not steady state.
      bool done = false;
      {
        std::lock_guard<std::mutex> lk(status.m);
        done = !status.v.empty() && std::get<2>(status.v.back()) != msg::MS_RUNNING;
      }
      if (done) {
        if (std::getenv("TP_BENCH_DEBUG")) {
          std::lock_guard<std::mutex> lk(status.m);
          std::cerr << "bench_system: mission left running, state "
                    << int(std::get<2>(status.v.back())) << "\n";
        }
        break;
      }
      s1 = snapshot(watched);
      w1 = mono_ns();
    }
    r.window_s = static_cast<double>(w1 - w0) * 1e-9;
    if (r.window_s > 0.2) r.procs = usage(s0, s1, r.window_s);
    if (window_s > 0) {
      station.stop(SIGTERM, std::chrono::milliseconds(5000));
    } else {
      // Follow the flight to its end; a mission that the vehicle paused (e.g. navigation lost
      // because fusion fell behind) does not resume by itself: give up after 3 wall seconds.
      std::int64_t paused_since = -1;
      while (station.alive() && !g_interrupted) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        std::uint8_t st = msg::MS_RUNNING;
        {
          std::lock_guard<std::mutex> lk(status.m);
          if (!status.v.empty()) st = std::get<2>(status.v.back());
        }
        if (st != msg::MS_PAUSED) {
          paused_since = -1;
        } else if (paused_since < 0) {
          paused_since = mono_ns();
        } else if (mono_ns() - paused_since > 3'000'000'000LL) {
          r.gave_up = true;
          station.stop(SIGTERM, std::chrono::milliseconds(5000));
          break;
        }
      }
      r.station_rc = station.wait(std::chrono::seconds(600)).value_or(-1);
    }
    // Bus time / wall time from the mission's start to the flight's end, from guidance's
    // PathStatus stamps (the bus clock runs on whatever the mission state).
    {
      std::lock_guard<std::mutex> lk(status.m);
      std::int64_t wa = -1, sa = 0, wb = -1, sb = 0;
      for (const auto& [w, s, st] : status.v) {
        if (wa < 0 && st != msg::MS_RUNNING) continue;
        if (wa < 0) wa = w, sa = s;
        wb = w, sb = s;
      }
      if (wa >= 0 && wb > wa) {
        r.mission_s = static_cast<double>(sb - sa) * 1e-9;
        r.wall_s = static_cast<double>(wb - wa) * 1e-9;
        r.rtf_measured = r.mission_s / r.wall_s;
      }
    }
    const std::string log = read_all(logs + "/station.log");
    std::smatch m;
    static const std::regex line(
        R"(([A-Za-z0-9_]+: [a-z ]+ in [0-9.]+ s; cross-track max ([0-9.]+) m[^\n]*))");
    static const std::regex why(R"(health guidance warn: ([^\n]*))");
    std::smatch wm;
    if (std::regex_search(log, wm, why)) r.pause_reason = wm[1];
    if (std::regex_search(log, m, line)) {
      r.summary = m[1];
      r.cross_track_max_m = std::stod(m[2]);
    }
  } catch (...) {
    stop_set(l, services);
    throw;
  }
  stop_set(l, services);
  return r;
}

struct Startup {
  std::string set;
  std::vector<double> cmd_ms, drive_ms;
};

Startup startup(tp::bus::Bus& bus, FirstSeen& cmd, FirstSeen& drive, const std::string& set,
                const std::string& mission, int reps, const std::string& dir) {
  Startup s;
  s.set = set;
  for (int i = 0; i < reps && !g_interrupted; ++i) {
    const std::string logs = dir + "/startup_" + set + std::to_string(i);
    std::filesystem::create_directories(logs);
    cmd.reset();
    drive.reset();
    auto l = launch(set, bus.domain_id(), 1.0, set == "sim" ? mission : "", logs);
    const std::int64_t t0 = l->start_ns();
    std::vector<pid_t> services;
    try {
      services = wait_services(*l, set == "sim" ? kSimSet : kVehicleSet, 10);
      const auto until = t0 + 30'000'000'000LL;
      while ((cmd.t < 0 || drive.t < 0) && mono_ns() < until && l->alive())
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    } catch (...) {
      stop_set(l, services);
      throw;
    }
    stop_set(l, services);
    if (cmd.t < 0 || drive.t < 0)
      throw std::runtime_error("set '" + set + "': no first command in 30 s (logs in " + logs +
                               ")");
    s.cmd_ms.push_back(static_cast<double>(cmd.t - t0) * 1e-6);
    s.drive_ms.push_back(static_cast<double>(drive.t - t0) * 1e-6);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // old participants leave
  }
  return s;
}

std::set<std::string> split(const std::string& s) {
  std::set<std::string> out;
  std::stringstream in(s);
  std::string x;
  while (std::getline(in, x, ',')) out.insert(x);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trackpilot system figures: SIL and stack speed, memory/CPU, start-up"};
  std::string mission = g_source + "/deploy/missions/lane_change_0p05.yaml";
  std::string only = "sil,rtf,resources,startup", out, rtfs_s = "10,20,30,50,100";
  double resource_rtf = 1.0, resource_window_s = 15.0;
  int startup_reps = 3, domain_stack = 224, domain_startup = 224, sil_repeats = 3;
  app.add_option("--mission", mission, "mission file (a paper manoeuvre)")
      ->check(CLI::ExistingFile);
  app.add_option("--only", only, "parts to run: sil,rtf,resources,startup");
  app.add_option("--rtfs", rtfs_s, "real-time factors to fly the stack at (ascending, max 100)");
  app.add_option("--resource-rtf", resource_rtf, "rtf of the resource window run")
      ->check(CLI::Range(0.1, 100.0));
  app.add_option("--resource-window", resource_window_s, "wall seconds of the resource window")
      ->check(CLI::Range(0.5, 600.0));
  app.add_option("--startup-reps", startup_reps, "launches per set for start-up")
      ->check(CLI::Range(1, 50));
  app.add_option("--sil-repeats", sil_repeats, "in-process runs (best and median kept)")
      ->check(CLI::Range(1, 50));
  app.add_option("--domain-stack", domain_stack, "DDS domain of the stack runs")
      ->check(CLI::Range(1, 232));
  app.add_option("--domain-startup", domain_startup, "DDS domain of the start-up runs")
      ->check(CLI::Range(1, 232));
  app.add_option("--out", out, "write a Markdown fragment with the tables and settings");
  TP_CLI_PARSE(app, argc, argv);
  const auto parts = split(only);
  for (const auto& p : parts)
    if (p != "sil" && p != "rtf" && p != "resources" && p != "startup") {
      std::cerr << "bench_system: unknown part '" << p << "' (sil,rtf,resources,startup)\n";
      return 2;
    }
  std::vector<double> rtfs;
  try {
    for (const auto& x : [&] {
           std::vector<std::string> v;
           std::stringstream in(rtfs_s);
           std::string t;
           while (std::getline(in, t, ',')) v.push_back(t);
           return v;
         }()) {
      const double r = std::stod(x);
      if (!(r >= 0.1 && r <= 100)) throw std::invalid_argument("out of 0.1..100");
      rtfs.push_back(r);
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_system: bad --rtfs '" << rtfs_s << "': " << e.what() << "\n";
    return 2;
  }
  {
    const std::string exe = tp::bench::self_exe();
    g_bin = exe.substr(0, exe.rfind('/'));
    setenv("TP_BIN", g_bin.c_str(), 1);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/tp-bench-system-" +
                          std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::ostringstream text, md, settings;
  bool finite = true;
  tp::guidance::Mission m;
  try {
    m = tp::guidance::load_mission_file(mission);
  } catch (const std::exception& e) {
    std::cerr << "bench_system: " << mission << ": " << e.what() << "\n";
    return 2;
  }
  settings << "- machine: " << tp::bench::machine()
           << "; shared with other work; default scheduling\n"
           << "- mission: " << m.id << " (" << mission.substr(mission.rfind('/') + 1)
           << "); parameters deploy/config/vehicle.yaml + sim.yaml (plant 1 kHz, motor_io 100 Hz, "
              "fusion 50 Hz, guidance and control 20 Hz); DDS profile deploy/dds/trackpilot.xml\n";

  try {
    // 1. in-process.
    if (parts.count("sil")) {
      settings << "- load averages before the sil runs: " << tp::bench::loadavg() << "\n";
      const auto cfg = tp::sil::StackConfig::load(
          {g_source + "/deploy/config/vehicle.yaml", g_source + "/deploy/config/sim.yaml"});
      std::vector<double> walls;
      tp::sil::SilResult res;
      const tp::sil::SilOptions opt;
      for (int i = 0; i < sil_repeats; ++i) {
        const auto t0 = mono_ns();
        res = tp::sil::run_mission(cfg, m, opt);
        walls.push_back(static_cast<double>(mono_ns() - t0) * 1e-9);
      }
      // Simulated time: the mission plus the start delay before Start (at least opt.start_delay_s).
      const double sim_s = res.summary.duration_s + opt.start_delay_s;
      const auto w = tp::bench::percentiles(walls);
      finite = finite && std::isfinite(w.p50) && w.p50 > 0;
      tp::bench::Table t;
      t.head = {"runner",
                "outcome",
                "simulated s",
                "wall s (median)",
                "wall s (best)",
                "real-time factor (median)",
                "real-time factor (best)",
                "cross-track max m"};
      t.rows.push_back({"tp_sil in-process (one thread)", res.final_state, fmt("%.1f", sim_s),
                        fmt("%.3f", w.p50), fmt("%.3f", w.min), fmt("%.0f", sim_s / w.p50),
                        fmt("%.0f", sim_s / w.min), fmt("%.3f", res.summary.max_cross_track_m)});
      text << "in-process simulation speed\n" << t.text() << "\n";
      md << "### Simulation speed: in-process (tp_sil)\n\n" << t.markdown() << "\n";
      settings << "- sil: tp::sil::run_mission as fast as it runs, " << sil_repeats
               << " runs; simulated time = mission duration + the " << opt.start_delay_s
               << " s start delay\n";
    }

    tp::bus::BusOptions bo;
    bo.profile_file = g_source + "/deploy/dds/trackpilot.xml";
    bo.name = "bench_system";
    // 2 + 3. the multi-process stack.
    if (parts.count("rtf") || parts.count("resources")) {
      bo.domain_id = domain_stack;
      tp::bus::Bus bus(bo);
      StatusLog status;
      auto status_r = bus.reader<msg::PathStatus>(
          tp::bus::topic::kPathStatus, tp::bus::qos::kState, false,
          [&](eprosima::fastdds::dds::DataReader* r) {
            msg::PathStatus s;
            eprosima::fastdds::dds::SampleInfo info;
            while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
              if (!info.valid_data) continue;
              std::lock_guard<std::mutex> lk(status.m);
              status.v.emplace_back(mono_ns(), s.hdr().stamp_ns(), s.state());
            }
          });
      std::vector<RtfRun> runs;
      if (parts.count("rtf")) {
        for (double rtf : rtfs) {
          if (g_interrupted) break;
          std::cerr << "bench_system: flying " << m.id << " at rtf " << rtf << "\n";
          const std::string load = tp::bench::loadavg();
          runs.push_back(fly(bus, status, mission, rtf, 0, dir));
          runs.back().load = load;
        }
        tp::bench::Table t;
        t.head = {"--rtf",
                  "outcome (station)",
                  "bus s",
                  "wall s",
                  "measured bus/wall",
                  "cross-track max m",
                  "load avg 1/5/15 min"};
        double best = 0;
        for (const auto& r : runs) {
          const bool ok = r.station_rc == 0;
          if (ok) best = std::max(best, r.rtf_set);
          finite = finite && std::isfinite(r.rtf_measured);
          std::string outcome = ok ? "completed" : "exit " + std::to_string(r.station_rc);
          if (!r.summary.empty()) {
            const auto colon = r.summary.find(": ");
            outcome = r.summary.substr(colon + 2, r.summary.find(" in ") - colon - 2);
          }
          if (r.gave_up)
            outcome = "paused by the vehicle" +
                      (r.pause_reason.empty() ? std::string() : " (" + r.pause_reason + ")") +
                      ", stopped after 3 s";
          t.rows.push_back({fmt("%g", r.rtf_set), outcome, fmt("%.1f", r.mission_s),
                            fmt("%.2f", r.wall_s), fmt("%.1f", r.rtf_measured),
                            fmt("%.3f", r.cross_track_max_m), r.load});
        }
        text << "multi-process stack speed (launch.sh sim)\n"
             << t.text() << "highest --rtf that completed the mission: "
             << (best > 0 ? fmt("%g", best) : std::string("none")) << "\n\n";
        md << "### Simulation speed: multi-process stack (launch.sh sim)\n\n"
           << t.markdown() << "\nHighest --rtf that completed the mission: "
           << (best > 0 ? fmt("%g", best) : std::string("none")) << ".\n\n";
        settings << "- rtf: deploy/launch.sh sim --rtf R (plant paced to R x wall time; the "
                    "parameter's bound is 100), tp-station run; bus/wall from guidance's "
                    "PathStatus stamps (bus clock) vs CLOCK_MONOTONIC at arrival, from the first "
                    "sample in state running to the end of the flight; a flight paused by the "
                    "vehicle for 3 wall seconds is stopped (it would not resume); cross-track "
                    "from the station's summary of what was flown\n";
      }
      if (parts.count("resources")) {
        std::cerr << "bench_system: resource window at rtf " << resource_rtf << "\n";
        const std::string load = tp::bench::loadavg();
        auto r = fly(bus, status, mission, resource_rtf, resource_window_s, dir);
        r.station_rc = 0;
        if (r.procs.empty() || r.window_s < 0.5 * std::min(resource_window_s, 1.0))
          throw std::runtime_error("the mission did not stay running for the resource window (" +
                                   fmt("%.1f", r.window_s) + " s at rtf " +
                                   fmt("%g", resource_rtf) + "; logs in " + dir + ")");
        std::vector<RtfRun> all{r};
        for (const auto& x : runs) all.push_back(x);
        std::vector<std::string> names;
        for (const auto& u : r.procs) names.push_back(u.name);
        tp::bench::Table t;
        t.head = {"process", "VmRSS MiB", "VmHWM MiB"};
        for (const auto& x : all) t.head.push_back("CPU % @rtf " + fmt("%g", x.rtf_set));
        const std::set<std::string> vehicle{"tp-motor-io", "tp-fusion", "tp-guidance",
                                            "tp-control"};
        auto find = [](const RtfRun& x, const std::string& n) -> const ProcUsage* {
          for (const auto& u : x.procs)
            if (u.name == n) return &u;
          return nullptr;
        };
        for (const auto& n : names) {
          const auto* u = find(r, n);
          std::vector<std::string> row{n + (n == "tp-station" ? " (surface)" : ""),
                                       fmt("%.1f", u->rss_mib), fmt("%.1f", u->hwm_mib)};
          for (const auto& x : all) {
            const auto* v = find(x, n);
            row.push_back(v ? fmt("%.1f", v->cpu_pct) : "-");
          }
          finite = finite && std::isfinite(u->cpu_pct);
          t.rows.push_back(row);
        }
        for (const auto& [label, filter] :
             std::vector<std::pair<std::string, std::function<bool(const std::string&)>>>{
                 {"**vehicle set** (motor_io, fusion, guidance, control)",
                  [&](const std::string& n) { return vehicle.count(n) > 0; }},
                 {"vehicle set + tp-plant (the sim set)",
                  [&](const std::string& n) { return vehicle.count(n) > 0 || n == "tp-plant"; }}}) {
          double rss = 0, hwm = 0;
          for (const auto& u : r.procs)
            if (filter(u.name)) rss += u.rss_mib, hwm += u.hwm_mib;
          std::vector<std::string> row{label, fmt("%.1f", rss), fmt("%.1f", hwm)};
          for (const auto& x : all) {
            double cpu = 0;
            for (const auto& u : x.procs)
              if (filter(u.name)) cpu += u.cpu_pct;
            row.push_back(x.procs.empty() ? "-" : fmt("%.1f", cpu));
          }
          t.rows.push_back(row);
        }
        text << "resident memory and CPU (memory at the end of the rtf " << resource_rtf
             << " window)\n"
             << t.text() << "\n";
        md << "### Resident memory and CPU per service\n\n" << t.markdown() << "\n";
        settings << "- resources: VmRSS/VmHWM from /proc/<pid>/status at the end of a "
                 << fmt("%.1f", r.window_s) << " s window at rtf " << resource_rtf
                 << " (mission running, first wall second skipped; load averages before: " << load
                 << "); CPU = delta(utime + stime) / "
                    "window, % of one core; CPU columns at other rtf: the whole running part of "
                    "those flights (windows:";
        for (const auto& x : runs) settings << " " << fmt("%.1f", x.window_s) << " s";
        settings << ")\n";
      }
      status_r.reset();
    }

    // 4. start-up.
    if (parts.count("startup")) {
      bo.domain_id = domain_startup;
      tp::bus::Bus bus(bo);
      FirstSeen cmd, drive;
      auto cmd_r = bus.reader<msg::TrackSpeedCommand>(
          tp::bus::topic::kTrackSpeedCommand, tp::bus::qos::kCommands, false,
          [&](eprosima::fastdds::dds::DataReader*) { cmd.hit(); });
      auto drive_r =
          bus.reader<msg::MotorDrive>(tp::bus::topic::kMotorDrive, tp::bus::qos::kCommands, false,
                                      [&](eprosima::fastdds::dds::DataReader*) { drive.hit(); });
      tp::bench::Table t;
      t.head = {"set",
                "launches",
                "first TrackSpeedCommand ms (median)",
                "(min .. max)",
                "first MotorDrive ms (median)",
                "(min .. max)"};
      settings << "- load averages before the start-up runs: " << tp::bench::loadavg() << "\n";
      for (const char* set_name : {"vehicle", "sim"}) {
        const std::string set = set_name;
        std::cerr << "bench_system: start-up of set " << set << "\n";
        const auto s = startup(bus, cmd, drive, set, mission, startup_reps, dir);
        const auto c = tp::bench::percentiles(s.cmd_ms), d = tp::bench::percentiles(s.drive_ms);
        finite = finite && std::isfinite(c.p50) && std::isfinite(d.p50);
        t.rows.push_back({set == "vehicle" ? "vehicle (system clock, no plant)"
                                           : "sim (bus clock, plant at rtf 1)",
                          std::to_string(s.cmd_ms.size()), fmt("%.0f", c.p50),
                          fmt("%.0f", c.min) + " .. " + fmt("%.0f", c.max), fmt("%.0f", d.p50),
                          fmt("%.0f", d.min) + " .. " + fmt("%.0f", d.max)});
      }
      drive_r.reset();
      cmd_r.reset();
      text << "start-up to first command (from launching the set)\n" << t.text() << "\n";
      md << "### Start-up time to first command\n\n" << t.markdown() << "\n";
      settings << "- start-up: from fork of deploy/launch.sh SET to the first sample on the bus "
                  "(listener of a subscriber created before the launch, so it includes DDS "
                  "discovery of the new processes); "
               << startup_reps
               << " launches per set; the first commands are inactive (no mission): the "
                  "figure is how soon the command path is alive\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_system: " << e.what() << "\n";
    return 1;
  }
  std::cout << text.str() << settings.str();
  if (!out.empty()) {
    try {
      tp::bench::write_file(out, md.str() + settings.str());
    } catch (const std::exception& e) {
      std::cerr << "bench_system: " << e.what() << "\n";
      return 1;
    }
  }
  if (g_interrupted) return 130;
  if (!finite) {
    std::cerr << "bench_system: some figures are not finite (logs in " << dir << ")\n";
    return 1;
  }
  if (std::getenv("TP_BENCH_KEEP_LOGS")) {
    std::cerr << "bench_system: logs in " << dir << "\n";
  } else {
    std::filesystem::remove_all(dir);
  }
  return 0;
}
