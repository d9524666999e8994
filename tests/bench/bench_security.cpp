// bench_security: what DDS Security costs across the tether, plain and secured in one run (a
// program that prints figures, not a test). The vehicle host and the surface host are two network
// namespaces joined by a veth pair (tests/system_netns), each started from its deploy files:
// deploy/hosts/run.sh vehicle --with-plant at 1x real time, deploy/hosts/tp-station.sh on the
// surface. Plain is the same deployment with TP_INSECURE=1; secured uses a keystore made here by
// tp-keys from deploy/security/deployment.yaml (domain 0, the deploy files' own, a simulation
// domain so the plant may stand in for the hardware).
//
//  1. discovery: a station joining the running vehicle, N times: from its start to its
//     participant (the "running on domain" line), and from there to every vehicle endpoint
//     matched and each vehicle service's Health heard (the readiness line before an arm; the
//     vehicle holds no mission, so guidance refuses the arm and nothing moves). Health is
//     transient local: it arrives with the match.
//  2. cpu: the lane change flown by tp-station run; CPU (utime + stime) of each vehicle service
//     over a window of W s once the mission runs; the run's outcome and max cross-track.
//
//   bench_security [--joins N] [--window S] [--mission FILE] [--out FILE.md]
//
// Needs root (network namespaces, a veth pair); exits 2 without it.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../system_netns/netns.hpp"
#include "bench_common.hpp"
#include "cli/cli.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using tp::bench::Child;
using tp::bench::fmt;
using tp::bench::mono_ns;
using tp::netns_test::Host;
using tp::netns_test::HostPair;

const char* const kServices[] = {"tp-plant", "tp-motor-io", "tp-fusion", "tp-guidance",
                                 "tp-control"};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Polls `log` every 5 ms until it holds one of `what` or `p` has exited and `limit` passes;
/// returns CLOCK_MONOTONIC [ns] of the first sighting and which string was seen, or -1.
std::pair<std::int64_t, std::string> wait_line(Child& p, const std::string& log,
                                               const std::vector<std::string>& what,
                                               std::chrono::seconds limit) {
  const std::int64_t until = mono_ns() + std::chrono::nanoseconds(limit).count();
  while (mono_ns() < until) {
    const std::string text = slurp(log);
    for (const auto& w : what)
      if (text.find(w) != std::string::npos) return {mono_ns(), w};
    if (!p.alive()) {
      const std::string last = slurp(log);
      for (const auto& w : what)
        if (last.find(w) != std::string::npos) return {mono_ns(), w};
      return {-1, ""};
    }
    std::this_thread::sleep_for(5ms);
  }
  return {-1, ""};
}

/// The pid of the one process named `comm` (/proc/PID/comm), or -1.
pid_t pid_of(const std::string& comm) {
  pid_t found = -1;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string n = e.path().filename().string();
    if (n.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "comm");
    std::string c;
    if (std::getline(f, c) && c == comm) found = static_cast<pid_t>(std::stol(n));
  }
  return found;
}

struct ModeResult {
  std::string mode;
  std::vector<double> up_ms, matched_ms;  ///< per join: start -> participant, participant -> all
  int joins = 0, failed = 0;
  std::map<std::string, double> cpu_percent;  ///< per service over the window
  std::string outcome = "not run";
  double max_cross_track_m = NAN;
};

class Bench {
 public:
  Bench(std::string dir, std::string mission, int joins, double window_s)
      : dir_(std::move(dir)), mission_(std::move(mission)), joins_(joins), window_s_(window_s) {}

  ModeResult run(bool secured) {
    ModeResult r;
    r.mode = secured ? "secured" : "plain";
    const std::string d = dir_ + "/" + r.mode;
    fs::create_directories(d);
    std::map<std::string, std::string> env{{"TP_CLOCK", "bus"}};
    if (secured) {
      env["TP_KEYSTORE"] = keystore();
    } else {
      env["TP_INSECURE"] = "1";
    }
    HostPair net(d);
    const std::string src = tp::systest::source_dir();
    Child vehicle(
        "vehicle",
        net.on(Host::Vehicle, {src + "/deploy/hosts/run.sh", "vehicle", "--with-plant", "--rtf",
                               "1", "--start-from", mission_, "--logs", d + "/vehicle"}),
        d + "/vehicle-launch.log", env);
    vehicle.set_stop_grace(8s);
    // A first join, not counted, waits for every service to be up (they start 1.5 s apart).
    std::cerr << "bench_security: " << r.mode << ": vehicle starting\n";
    if (join(net, env, d + "/warmup.log", 90s) < 0)
      throw std::runtime_error(r.mode + ": the vehicle never became ready (logs in " + d + ")");
    for (int i = 0; i < joins_; ++i) {
      const std::string log = d + "/join-" + std::to_string(i) + ".log";
      double up = 0;
      const double m = join(net, env, log, 30s, &up);
      ++r.joins;
      if (m < 0) {
        ++r.failed;
      } else {
        r.up_ms.push_back(up);
        r.matched_ms.push_back(m);
      }
      std::cerr << "bench_security: " << r.mode << ": join " << i + 1 << "/" << joins_ << ": "
                << (m < 0 ? std::string("not matched in 30 s") : fmt("%.0f ms", m)) << "\n";
    }
    fly(net, env, d, r);
    vehicle.terminate();
    return r;
  }

 private:
  /// One station joining: returns participant -> all matched [ms] (start -> participant in
  /// `up_ms`), or -1.
  double join(const HostPair& net, const std::map<std::string, std::string>& env,
              const std::string& log, std::chrono::seconds limit, double* up_ms = nullptr) {
    const std::string src = tp::systest::source_dir();
    Child st(
        "station",
        net.on(Host::Surface, {src + "/deploy/hosts/tp-station.sh", "command", "arm", "--set",
                               "station.rejoin_after_s=0", "--set",
                               "station.discovery_timeout_s=" + std::to_string(limit.count())}),
        log, env);
    const auto up = wait_line(st, log, {"running on domain"}, limit);
    if (up.first < 0) return -1;
    // "every vehicle endpoint matched" follows a refusal line; matched at the first look, the
    // station goes straight to the arm and guidance's answer ("'arm' refused: ...") is next.
    const auto all = wait_line(
        st, log, {"every vehicle endpoint matched", "'arm' refused", "arm accepted"}, limit);
    st.wait(10s);
    if (all.first < 0) return -1;
    if (up_ms) *up_ms = static_cast<double>(up.first - st.start_ns()) / 1e6;
    return static_cast<double>(all.first - up.first) / 1e6;
  }

  void fly(const HostPair& net, const std::map<std::string, std::string>& env, const std::string& d,
           ModeResult& r) {
    const std::string src = tp::systest::source_dir();
    const std::string log = d + "/run.log";
    Child st("run",
             net.on(Host::Surface,
                    {src + "/deploy/hosts/tp-station.sh", "run", mission_, "--out", d + "/run"}),
             log, env);
    st.set_stop_grace(8s);
    std::cerr << "bench_security: " << r.mode << ": flying " << fs::path(mission_).stem() << "\n";
    if (wait_line(st, log, {"start accepted"}, 90s).first < 0) {
      r.outcome = "did not start";
      return;
    }
    std::this_thread::sleep_for(3s);  // past the first acceleration
    std::map<std::string, std::pair<pid_t, double>> before;
    for (const char* s : kServices) {
      const pid_t p = pid_of(s);
      if (p > 0) before[s] = {p, tp::bench::cpu_s(p)};
    }
    const std::int64_t t0 = mono_ns();
    std::this_thread::sleep_for(std::chrono::duration<double>(window_s_));
    const double wall = static_cast<double>(mono_ns() - t0) / 1e9;
    for (const auto& [name, pc] : before) {
      const double now = tp::bench::cpu_s(pc.first);
      if (now >= 0) r.cpu_percent[name] = 100.0 * (now - pc.second) / wall;
    }
    const auto rc = st.wait(300s);
    try {
      const auto j = nlohmann::json::parse(std::ifstream(d + "/run/summary.json"));
      r.outcome = j.value("outcome", std::string("?"));
      r.max_cross_track_m = j.value("max_cross_track_m", NAN);
    } catch (const std::exception&) {
      r.outcome = rc ? "exit " + std::to_string(*rc) + ", no summary" : "no end in 300 s";
    }
  }

  const std::string& keystore() {
    if (!keystore_.empty()) return keystore_;
    std::string dep = slurp(tp::systest::source_dir() + "/deploy/security/deployment.yaml");
    for (auto [from, to] : {std::pair<std::string, std::string>{"production_domains: \"0\"",
                                                                "production_domains: \"232\""},
                            {"simulation_domains: \"1-232\"", "simulation_domains: \"0-231\""}}) {
      const auto at = dep.find(from);
      if (at == std::string::npos)
        throw std::runtime_error("deploy/security/deployment.yaml has no " + from);
      dep.replace(at, from.size(), to);
    }
    std::ofstream(dir_ + "/deployment.yaml") << dep;
    std::string out;
    const std::string ks = dir_ + "/ks";
    if (tp::netns_test::run_command({tp::systest::bin_dir() + "/tp-keys", "init", ks,
                                     "--deployment", dir_ + "/deployment.yaml"},
                                    &out) != 0)
      throw std::runtime_error("tp-keys init failed: " + out);
    keystore_ = ks;
    return keystore_;
  }

  std::string dir_, mission_;
  int joins_;
  double window_s_;
  std::string keystore_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS Security across the tether: discovery time and CPU, plain vs secured"};
  // The tree whose deploy/ files the hosts use (TP_SOURCE_DIR, else the one this was built
  // from) and this build's binaries (TP_BUILD_DIR, for the deploy scripts and tp-keys).
  setenv("TP_SOURCE_DIR", TP_SOURCE_DIR, 0);
  {
    const std::string exe = tp::bench::self_exe();
    const std::string bin = exe.substr(0, exe.rfind('/'));
    setenv("TP_BUILD_DIR", bin.substr(0, bin.rfind('/')).c_str(), 1);
  }
  int joins = 10;
  double window_s = 20;
  std::string mission = tp::systest::source_dir() + "/deploy/missions/lane_change_0p1.yaml";
  std::string out;
  app.add_option("--joins", joins, "station joins per mode")->check(CLI::Range(1, 1000));
  app.add_option("--window", window_s, "CPU window while the mission runs [s]")
      ->check(CLI::Range(2.0, 120.0));
  app.add_option("--mission", mission, "mission to fly for the CPU window")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "write a Markdown fragment with the tables and settings");
  TP_CLI_PARSE(app, argc, argv);
  if (geteuid() != 0) {
    std::cerr << "bench_security: needs root (network namespaces and a veth pair)\n";
    return 2;
  }
  const std::string dir =
      fs::temp_directory_path().string() + "/tp-bench-security-" + std::to_string(getpid());
  fs::create_directories(dir);
  std::vector<ModeResult> results;
  try {
    Bench b(dir, mission, joins, window_s);
    results.push_back(b.run(false));
    results.push_back(b.run(true));
  } catch (const std::exception& e) {
    std::cerr << "bench_security: " << e.what() << "\n";
    return 1;
  }
  bool finite = true;
  tp::bench::Table disc{{"mode", "joins matched", "start -> participant p50 / max [ms]",
                         "participant -> all matched p50 / p99 / max [ms]"},
                        {}};
  for (const auto& r : results) {
    const auto u = tp::bench::percentiles(r.up_ms);
    const auto m = tp::bench::percentiles(r.matched_ms);
    finite = finite && std::isfinite(m.p50);
    disc.rows.push_back(
        {r.mode, std::to_string(r.joins - r.failed) + " of " + std::to_string(r.joins),
         fmt("%.0f", u.p50) + " / " + fmt("%.0f", u.max),
         fmt("%.0f", m.p50) + " / " + fmt("%.0f", m.p99) + " / " + fmt("%.0f", m.max)});
  }
  const double ratio = tp::bench::percentiles(results[1].matched_ms).p50 /
                       tp::bench::percentiles(results[0].matched_ms).p50;
  tp::bench::Table cpu{{"service", "plain CPU [%]", "secured CPU [%]", "secured / plain"}, {}};
  double sum_p = 0, sum_s = 0;
  for (const char* s : kServices) {
    const double p = results[0].cpu_percent.count(s) ? results[0].cpu_percent.at(s) : NAN;
    const double q = results[1].cpu_percent.count(s) ? results[1].cpu_percent.at(s) : NAN;
    sum_p += p;
    sum_s += q;
    cpu.rows.push_back({s, fmt("%.1f", p), fmt("%.1f", q), fmt("%.2f", q / p)});
  }
  cpu.rows.push_back(
      {"vehicle set", fmt("%.1f", sum_p), fmt("%.1f", sum_s), fmt("%.2f", sum_s / sum_p)});
  finite = finite && std::isfinite(sum_p) && std::isfinite(sum_s);
  tp::bench::Table flown{{"mode", "outcome", "max cross-track [m]"}, {}};
  for (const auto& r : results)
    flown.rows.push_back({r.mode, r.outcome, fmt("%.4f", r.max_cross_track_m)});
  std::cout << "discovery: a station joining the running vehicle across the tether\n"
            << disc.text()
            << "secured / plain (p50 of participant -> all matched): " << fmt("%.2f", ratio)
            << "\n\ncpu of the vehicle set at 1x over " << window_s
            << " s of a running mission (100 % = one core)\n"
            << cpu.text() << "\nthe mission flown\n"
            << flown.text();
  std::ostringstream md;
  md << "## DDS Security across the tether (bench_security)\n\n"
     << "A station joining the running vehicle (two network namespaces, a veth tether), " << joins
     << " times per mode:\n\n"
     << disc.markdown()
     << "\nsecured / plain, p50 of participant -> all matched: " << fmt("%.2f", ratio)
     << "\n\nCPU of the vehicle set at 1x real time over " << window_s
     << " s of a running mission (100 % = one core):\n\n"
     << cpu.markdown() << "\nThe mission flown in each mode:\n\n"
     << flown.markdown() << "\nSettings: " << tp::bench::machine() << "; load "
     << tp::bench::loadavg() << " at the end; mission " << fs::path(mission).filename().string()
     << "; vehicle: deploy/hosts/run.sh vehicle --with-plant --rtf 1 (services 1.5 s apart); "
     << "plain: TP_INSECURE=1 on the same deployment.\n";
  const int rc = tp::bench::finish("bench_security", out, md.str(), finite,
                                   " (a mode that never matched or a service that was not found)");
  if (rc == 0)
    fs::remove_all(dir);
  else
    std::cerr << "bench_security: logs kept in " << dir << "\n";
  return rc;
}
