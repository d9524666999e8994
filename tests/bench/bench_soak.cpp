// bench_soak: a long run of the multi-process stack, a program that prints figures (not a test).
//
// Starts the simulated vehicle (tests/system/stack.hpp: tp-plant, tp-motor-io, tp-fusion,
// tp-guidance, tp-control on their own DDS domain) and flies the missions of deploy/missions
// back to back with `tp-station run`, cycling, until --duration-s of bus time has passed. The
// plant cannot be moved between missions, so each mission is followed by a transit mission (also
// flown with tp-station run) from its last way point back to the next one's start pose: a
// U-turn to the left, a straight return leg and a turn into the start heading, all 0.4 m radius
// arcs inside the operating region.
//
// For each service it prints VmRSS (/proc/PID/status) and the open file count (/proc/PID/fd)
// after the first mission and at the end, and the growth; the missions flown and completed; and
// the track commands dropped, which are, as motor_io and the bus show them:
//  - refused: TrackSpeedCommands motor_io's core refused while armed (its log prints the first
//    and every 100th with the count so far: the largest count printed; exact when 0);
//  - rejected: TrackSpeedCommands motor_io's input gate rejected (stale, from the future, another
//    vehicle: its Health names them with "(N so far)"; the largest N seen);
//  - stale: episodes of motor_io's gate in its Stale failsafe (no command younger than
//    drive.command_timeout_s) and CommandStale latches, from its TrackOdometry;
//  - gaps: TrackSpeedCommand sequence numbers missing at a reliable subscriber of the bench.
// A leg that did not complete is flown again (--retries, default 1: the vehicle stopped on its
// path, so it joins it from there) so that the soak goes on; the run still fails.
// Exit status 1 when any service's RSS grew more than --max-rss-growth-pct, any command was
// dropped, any mission did not complete or a service died; 2 on bad options.
//
//   bench_soak [--duration-s 7200] [--rtf 20] [--out FILE.md] [--min-missions 2] [--retries 1]
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <dirent.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>

#include "bench_common.hpp"
#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "guidance/mission.hpp"

namespace {

namespace msg = tp::msg;
using tp::bench::fmt;
using tp::bench::mono_ns;

std::atomic<bool> g_interrupted{false};
void on_signal(int) {
  g_interrupted = true;
}

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

// ---- /proc ----------------------------------------------------------------------------------

struct Usage {
  long rss_kb = -1;
  long fds = -1;
};

Usage usage_of(pid_t pid) {
  Usage u;
  std::istringstream st(read_all("/proc/" + std::to_string(pid) + "/status"));
  std::string line;
  while (std::getline(st, line)) {
    if (line.rfind("VmRSS:", 0) == 0) u.rss_kb = std::stol(line.substr(6));
  }
  if (DIR* d = opendir(("/proc/" + std::to_string(pid) + "/fd").c_str())) {
    u.fds = 0;
    while (dirent* e = readdir(d)) {
      if (e->d_name[0] != '.') ++u.fds;
    }
    closedir(d);
  }
  return u;
}

// ---- missions ---------------------------------------------------------------------------------

struct Leg {
  std::string file;  ///< mission file flown with tp-station run
  std::string id;
  bool transit = false;
};

/// Points of an arc about (cx, cy) of radius r from angle a0 to a1 [rad], n chords.
void arc(std::vector<tp::guidance::Waypoint>& w, double cx, double cy, double r, double a0,
         double a1, int n, double v) {
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    w.push_back({cx + r * std::cos(a), cy + r * std::sin(a), v});
  }
}

/// The transit from `from`'s last way point (reached heading +x, within 0.2 rad) to `to`'s start
/// pose (heading +x or +y). Throws std::invalid_argument for other geometries.
std::vector<tp::guidance::Waypoint> transit(const tp::guidance::Mission& from,
                                            const tp::guidance::Mission& to) {
  constexpr double R = 0.4, v = 0.1, lead = 0.15;
  const auto& end = from.waypoints.back();
  const auto& before = from.waypoints[from.waypoints.size() - 2];
  if (std::abs(std::atan2(end.y_m - before.y_m, end.x_m - before.x_m)) > 0.2 || !to.start)
    throw std::invalid_argument(from.id + " -> " + to.id + ": transit needs a +x end, a start");
  const double xs = to.start->x_m, ys = to.start->y_m, yaw = to.start->yaw_rad;
  std::vector<tp::guidance::Waypoint> w;
  const double ytop = end.y_m + 2 * R;
  arc(w, end.x_m, end.y_m + R, R, -M_PI / 2, M_PI / 2, 18, v);  // U-turn left: now heading -x
  double xa, yb;
  const bool along_x = std::abs(yaw) < 1e-6;
  if (along_x) {
    xa = xs - lead, yb = ys + 2 * R;  // then a left turn: heading +x at (xa, ys)
  } else if (std::abs(yaw - M_PI / 2) < 1e-6) {
    xa = xs + R, yb = ys - lead - R;  // then a right turn: heading +y at (xs, ys - lead)
  } else {
    throw std::invalid_argument(to.id + ": transit needs a start heading of 0 or pi/2");
  }
  // Return leg heading -x: straight, a diagonal from ytop to yb, straight into the turn.
  const double x1 = end.x_m - 0.3, x2 = xa + 0.3;
  const double xd = std::max(x2, x1 - std::abs(ytop - yb) - 0.3);
  w.push_back({x1, ytop, v});
  if (std::abs(ytop - yb) > 1e-6) w.push_back({xd, ytop, v});
  w.push_back({x2, yb, v});
  if (along_x) {
    arc(w, xa, yb - R, R, M_PI / 2, 3 * M_PI / 2, 18, v);
  } else {
    arc(w, xa, yb + R, R, -M_PI / 2, -M_PI, 9, v);
  }
  w.push_back({xs, ys, v});
  std::vector<tp::guidance::Waypoint> out{w.front()};
  for (const auto& p : w) {
    if (std::hypot(p.x_m - out.back().x_m, p.y_m - out.back().y_m) > 1e-6) out.push_back(p);
  }
  return out;
}

/// Writes a transit mission file (the mission file format of deploy/missions) into `dir`.
std::string write_transit(const tp::guidance::Mission& from, const tp::guidance::Mission& to,
                          const std::string& dir) {
  const auto w = transit(from, to);
  const std::string id = "transit_to_" + to.id;
  std::ostringstream y;
  y << std::setprecision(6) << "id: " << id << "\n"
    << "description: \"bench_soak: from " << from.id << "'s end to " << to.id << "'s start\"\n"
    << "law: tangent_los\nlos_k: 1.0\nvehicle_length_m: 0.9\naccept_radius_m: 0.05\n"
    << "link_loss: {policy: stop, timeout_s: " << to.link_loss_timeout_s << "}\n"
    << "start: {x_m: " << w.front().x_m << ", y_m: " << w.front().y_m << ", yaw_rad: 0.0}\n"
    << "waypoints:\n";
  for (const auto& p : w) y << "  - [" << p.x_m << ", " << p.y_m << ", " << p.speed_m_s << "]\n";
  const std::string file = dir + "/" + from.id + "_to_" + to.id + ".yaml";
  tp::bench::write_file(file, y.str());
  tp::guidance::load_mission_file(file);  // it must load as the station will load it
  return file;
}

// ---- what the bench sees on the bus -----------------------------------------------------------

struct BusWatch {
  std::atomic<std::int64_t> bus_ns{-1};  // newest PathStatus stamp: the bus clock
  std::atomic<long> commands{0}, gaps{0};
  std::atomic<long> stale_episodes{0}, stale_latches{0};
  std::atomic<long> rejected{0};  // largest "(N so far)" of motor_io's track command rejections
  std::uint32_t last_seq = 0;
  bool was_stale = false, was_latched_stale = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_soak: the multi-process stack flying missions back to back"};
  double duration_s = 7200, rtf = 20, max_growth_pct = 2.0;
  int min_missions = 2, retries = 1;
  // TP_SOURCE_DIR in the environment (as for the system tests) names the tree whose deploy/
  // (configs, DDS profile, missions) the stack uses; else the tree this was built from.
  setenv("TP_SOURCE_DIR", TP_SOURCE_DIR, 0);
  const std::string src = std::getenv("TP_SOURCE_DIR");
  std::string out, missions_dir = src + "/deploy/missions";
  app.add_option("--duration-s", duration_s, "bus time to fly missions for [s]")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--rtf", rtf, "real-time factor of the plant")->check(CLI::Range(0.1, 100.0));
  app.add_option("--min-missions", min_missions, "fly at least this many (transits included)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--retries", retries,
                 "fly a leg that did not complete again this many times (the run still fails)")
      ->check(CLI::Range(0, 10));
  app.add_option("--max-rss-growth-pct", max_growth_pct, "fail above this RSS growth [%]");
  app.add_option("--missions", missions_dir, "folder of mission files (*.yaml)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "write the table as Markdown to this file");
  TP_CLI_PARSE(app, argc, argv);

  const std::string exe = tp::bench::self_exe();
  const std::string bin = exe.substr(0, exe.rfind('/'));
  setenv("TP_BUILD_DIR", bin.substr(0, bin.rfind('/')).c_str(), 1);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // The missions (files that load as missions: the open-loop schedules do not), sorted.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(missions_dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, tp::guidance::Mission>> missions;
  for (const auto& f : files) {
    try {
      missions.emplace_back(f, tp::guidance::load_mission_file(f));
    } catch (const std::exception&) {
      continue;  // not a mission (an open-loop schedule)
    }
  }
  if (missions.empty()) {
    std::cerr << "bench_soak: no missions in " << missions_dir << "\n";
    return 2;
  }
  const std::string dir = std::filesystem::temp_directory_path().string() + "/tp-bench-soak-" +
                          std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::vector<Leg> cycle;
  try {
    for (std::size_t i = 0; i < missions.size(); ++i) {
      const auto& [file, m] = missions[i];
      const auto& next = missions[(i + 1) % missions.size()].second;
      cycle.push_back({file, m.id, false});
      cycle.push_back({write_transit(m, next, dir), "transit_to_" + next.id, true});
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_soak: " << e.what() << "\n";
    return 2;
  }

  const std::int64_t wall0 = mono_ns();
  tp::systest::Stack stack("soak", cycle.front().file, rtf);
  const std::vector<std::string> services{"plant", "motor_io", "fusion", "guidance", "control"};
  std::map<std::string, pid_t> pids;
  for (const auto& s : services) pids[s] = stack.proc(s).pid();

  tp::bus::BusOptions bo;
  bo.domain_id = stack.domain();
  bo.profile_file = src + "/deploy/dds/trackpilot.xml";
  bo.name = "bench_soak";
  tp::bus::Bus bus(bo);
  BusWatch watch;
  namespace dds = eprosima::fastdds::dds;
  auto status_r = bus.reader<msg::PathStatus>(
      tp::bus::topic::kPathStatus, tp::bus::qos::kState, false, [&](dds::DataReader* r) {
        msg::PathStatus s;
        dds::SampleInfo info;
        while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data && s.hdr().stamp_ns() > watch.bus_ns)
            watch.bus_ns = s.hdr().stamp_ns();
        }
      });
  auto cmd_r = bus.reader<msg::TrackSpeedCommand>(
      tp::bus::topic::kTrackSpeedCommand, tp::bus::qos::kCommands, false, [&](dds::DataReader* r) {
        msg::TrackSpeedCommand c;
        dds::SampleInfo info;
        while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          ++watch.commands;
          const auto seq = c.hdr().seq();
          if (watch.last_seq != 0 && seq > watch.last_seq + 1)
            watch.gaps += seq - watch.last_seq - 1;
          watch.last_seq = seq;
        }
      });
  auto odo_r = bus.reader<msg::TrackOdometry>(
      tp::bus::topic::kTrackOdometry, tp::bus::qos::kSensors, false, [&](dds::DataReader* r) {
        msg::TrackOdometry o;
        dds::SampleInfo info;
        while (r->take_next_sample(&o, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          const bool stale = o.gate_state() == msg::GATE_STALE;
          const bool latched = o.latched() && o.stop_cause() == msg::DRIVE_STOP_COMMAND_STALE;
          if (stale && !watch.was_stale) ++watch.stale_episodes;
          if (latched && !watch.was_latched_stale) ++watch.stale_latches;
          watch.was_stale = stale;
          watch.was_latched_stale = latched;
        }
      });
  const std::regex so_far(std::string("rejected ") + tp::bus::topic::kTrackSpeedCommand +
                          R"(: .*\(([0-9]+) so far\))");
  auto health_r = bus.reader<msg::Health>(
      tp::bus::topic::kHealth, tp::bus::qos::kState, false, [&](dds::DataReader* r) {
        msg::Health h;
        dds::SampleInfo info;
        while (r->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data || h.service().to_string() != "motor_io") continue;
          std::smatch m;
          const std::string text = h.last_error().to_string();
          if (std::regex_search(text, m, so_far) && std::stol(m[1]) > watch.rejected)
            watch.rejected = std::stol(m[1]);
        }
      });

  std::cerr << "bench_soak: stack on domain " << stack.domain() << ", rtf " << rtf << ", "
            << missions.size() << " missions + transits, until " << duration_s
            << " s of bus time; logs in " << stack.dir() << "\n";
  std::map<std::string, Usage> start, end;
  int flown = 0, completed = 0, flown_transits = 0, retries_left = retries;
  std::size_t next_leg = 0;
  std::vector<std::string> failures;
  std::string died;
  static const std::regex summary_line(R"(([A-Za-z0-9_]+): ([a-z ]+) in ([0-9.]+) s; )"
                                       R"(cross-track max ([0-9.]+) m, RMS ([0-9.]+) m)");
  double bus_first_done_s = NAN;
  while (!g_interrupted) {
    const double bus_s = watch.bus_ns < 0 ? 0.0 : static_cast<double>(watch.bus_ns) * 1e-9;
    if (flown >= min_missions && bus_s >= duration_s) break;
    const Leg& leg = cycle[next_leg % cycle.size()];
    const std::string log = stack.dir() + "/station_" + std::to_string(flown) + ".log";
    std::vector<std::string> sargv{bin + "/tp-station", "run", leg.file, "--out",
                                   stack.dir() + "/run_" + std::to_string(flown)};
    for (const auto& a : stack.common_args()) sargv.push_back(a);
    const std::int64_t w0 = mono_ns();
    int rc = -1;
    {
      tp::systest::Process station("station", sargv, log);
      while (!g_interrupted && station.alive() && mono_ns() - w0 < 900'000'000'000LL)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      rc = station.wait(std::chrono::milliseconds(0)).value_or(-1);
      if (rc == -1) station.terminate();
    }
    ++flown;
    if (leg.transit) ++flown_transits;
    const std::string text = read_all(log);
    std::smatch m;
    std::string outcome = "no summary (station exit " + std::to_string(rc) + ")";
    std::string xt = "-";
    double mission_s = NAN;
    if (std::regex_search(text, m, summary_line)) {
      outcome = m[2];
      mission_s = std::stod(m[3]);
      xt = std::string(m[4]) + " / " + std::string(m[5]) + " m";
    }
    const bool ok = rc == 0 && outcome == "completed";
    if (ok) {
      ++completed;
    } else {
      failures.push_back(std::to_string(flown) + " " + leg.id + ": " + outcome);
    }
    for (const auto& s : services) {
      if (!stack.proc(s).alive()) died += (died.empty() ? "" : ", ") + s;
    }
    if (flown == 1) {
      for (const auto& s : services) start[s] = usage_of(pids[s]);
      bus_first_done_s = static_cast<double>(watch.bus_ns) * 1e-9;
    }
    const double bus_now = static_cast<double>(watch.bus_ns) * 1e-9;
    std::cerr << std::fixed << std::setprecision(1) << "bench_soak: [" << flown << "] " << leg.id
              << ": " << outcome << " in " << mission_s << " s (x-track max/RMS " << xt << "), bus "
              << bus_now << " s, wall " << (mono_ns() - wall0) * 1e-9 << " s, RSS MiB";
    for (const auto& s : services)
      std::cerr << " " << s << " " << std::setprecision(1) << usage_of(pids[s]).rss_kb / 1024.0;
    std::cerr << "; commands " << watch.commands << " gaps " << watch.gaps << " stale "
              << watch.stale_episodes << "\n";
    if (ok) {
      ++next_leg;
      retries_left = retries;
    } else if (died.empty() && retries_left > 0) {
      // The vehicle stopped on the leg's path: flying it again from there joins the path.
      --retries_left;
      std::cerr << "bench_soak: flying " << leg.id << " again (log " << log << ")\n";
      continue;
    }
    if (!ok || !died.empty()) break;  // the cycle assumes the vehicle ended where it was sent
  }
  for (const auto& s : services) end[s] = usage_of(pids[s]);
  const double bus_end_s = static_cast<double>(watch.bus_ns) * 1e-9;
  const double wall_s = (mono_ns() - wall0) * 1e-9;

  // motor_io's own count of refused commands (its log: the first and every 100th).
  long refused = 0;
  {
    const std::string log = read_all(stack.proc("motor_io").log());
    static const std::regex r(R"(command refused: .*\(([0-9]+) so far\))");
    for (auto it = std::sregex_iterator(log.begin(), log.end(), r); it != std::sregex_iterator();
         ++it)
      refused = std::max(refused, std::stol((*it)[1]));
  }
  const long dropped =
      refused + watch.rejected + watch.stale_episodes + watch.stale_latches + watch.gaps;

  tp::bench::Table t;
  t.head = {"service",   "RSS start MiB", "RSS end MiB", "RSS growth %",
            "fds start", "fds end",       "fds growth"};
  bool grew = false;
  for (const auto& s : services) {
    const auto& a = start[s];
    const auto& b = end[s];
    const double g = a.rss_kb > 0 ? 100.0 * (b.rss_kb - a.rss_kb) / a.rss_kb : NAN;
    if (!(g <= max_growth_pct)) grew = true;
    t.rows.push_back({s, fmt("%.1f", a.rss_kb / 1024.0), fmt("%.1f", b.rss_kb / 1024.0),
                      std::isfinite(g) ? fmt("%+.2f", g) : "nan", std::to_string(a.fds),
                      std::to_string(b.fds),
                      (b.fds >= a.fds ? "+" : "") + std::to_string(b.fds - a.fds)});
  }
  std::ostringstream md;
  md << "## Soak: the multi-process stack flying missions back to back\n\n"
     << t.markdown() << "\n"
     << "- missions flown " << flown << " (" << flown - flown_transits << " of deploy/missions, "
     << flown_transits << " transits), completed " << completed << "\n"
     << "- bus time " << fmt("%.0f", bus_end_s) << " s (RSS/fds start after the first mission at "
     << fmt("%.0f", bus_first_done_s) << " s), wall time " << fmt("%.0f", wall_s) << " s, rtf "
     << fmt("%g", rtf) << "\n"
     << "- dropped track commands " << dropped << ": motor_io refused while armed " << refused
     << ", rejected at motor_io's input " << watch.rejected << ", stale-gate episodes "
     << watch.stale_episodes << ", CommandStale latches " << watch.stale_latches
     << ", sequence gaps at a reliable subscriber " << watch.gaps << " (of " << watch.commands
     << " commands seen)\n"
     << "- machine: " << tp::bench::machine() << "; load " << tp::bench::loadavg() << "\n";
  if (!failures.empty()) {
    md << "- not completed (each then flown again, up to --retries " << retries << "):";
    for (const auto& f : failures) md << " " << f << ";";
    md << "\n";
  }
  if (!died.empty()) md << "- services that died: " << died << "\n";
  std::cout << md.str();
  if (!out.empty()) {
    try {
      tp::bench::write_file(out, md.str());
    } catch (const std::exception& e) {
      std::cerr << "bench_soak: " << e.what() << "\n";
      return 2;
    }
  }
  const bool pass = !grew && dropped == 0 && failures.empty() && died.empty() && !g_interrupted;
  std::cerr << "bench_soak: " << (pass ? "PASS" : "FAIL") << " (logs in " << stack.dir() << ")\n";
  return pass ? 0 : 1;
}
