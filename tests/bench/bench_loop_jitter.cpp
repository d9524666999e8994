// bench_loop_jitter: period jitter of the services' periodic loops on the system clock (as on the
// vehicle, --clock system): tp::bus::run_periodic at the rates of deploy/config (control.rate_hz,
// motor_io.rate_hz), with the real controller update (Eq. 12-25) in the control step. Both loops
// run in this process, pinned to CPU 0, in the same window; three windows: no added load, a busy
// loop pinned to the other core (CPU 1), and busy loops on both cores. Wall times are
// CLOCK_MONOTONIC at each step's entry. A program that prints figures, not a test.
//
//   bench_loop_jitter [--seconds S] [--config FILE]... [--out FILE.md]
#include <sched.h>
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>

#include "bench_common.hpp"
#include "bus/service.hpp"
#include "config/process_config.hpp"
#include "control/track_speed_controller.hpp"

namespace {

using tp::bench::mono_ns;

bool pin_to(int cpu) {
  cpu_set_t s;
  CPU_ZERO(&s);
  CPU_SET(cpu, &s);
  return sched_setaffinity(0, sizeof s, &s) == 0;
}

/// A child that spins on `cpu` until killed.
pid_t start_spinner(int cpu) {
  const pid_t pid = fork();
  if (pid == 0) {
    pin_to(cpu);
    volatile std::uint64_t x = 0;
    for (;;) x = x + 1;
  }
  return pid;
}

struct LoopRun {
  std::vector<std::int64_t> wake_mono;  // step entry, CLOCK_MONOTONIC
  std::vector<std::int64_t> now_sys;    // the `now` run_periodic passed (system clock)
};

struct Result {
  tp::bench::Percentiles dev_us, late_us;
  double mean_period_ms = 0;
  std::size_t steps = 0;
  int restarts = 0;  ///< schedule restarts (a step more than 2 periods late)
};

Result evaluate(const LoopRun& r, double rate_hz) {
  Result res;
  const double period_ns = 1e9 / rate_hz;
  std::vector<double> dev, late;
  for (std::size_t i = 1; i < r.wake_mono.size(); ++i)
    dev.push_back(std::abs(static_cast<double>(r.wake_mono[i] - r.wake_mono[i - 1]) - period_ns) *
                  1e-3);
  // Lateness against the schedule run_periodic keeps: next += period after each step, restarted
  // at now + period when a step came more than 2 periods late (counted as a restart).
  const auto period = static_cast<std::int64_t>(period_ns);
  std::int64_t next = r.now_sys.empty() ? 0 : r.now_sys[0];
  for (const auto now : r.now_sys) {
    late.push_back(static_cast<double>(now - next) * 1e-3);
    next += period;
    if (now - next > period) {
      next = now + period;
      ++res.restarts;
    }
  }
  res.dev_us = tp::bench::percentiles(dev);
  res.late_us = tp::bench::percentiles(late);
  res.steps = r.wake_mono.size();
  if (r.wake_mono.size() > 1)
    res.mean_period_ms = static_cast<double>(r.wake_mono.back() - r.wake_mono.front()) /
                         static_cast<double>(r.wake_mono.size() - 1) * 1e-6;
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"period jitter of run_periodic at the configured control and motor_io rates"};
  double seconds = 10;
  const std::string deploy = std::string(TP_SOURCE_DIR) + "/deploy";
  std::vector<std::string> configs{deploy + "/config/vehicle.yaml", deploy + "/config/sim.yaml"};
  std::string out;
  app.add_option("--seconds", seconds, "length of each window [s]")->check(CLI::Range(0.5, 600.0));
  app.add_option("--config", configs, "parameter files (layered), as the services load them")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--out", out, "write a Markdown fragment with the table and settings");
  TP_CLI_PARSE(app, argc, argv);

  tp::config::ControlConfig control;
  tp::config::MotorIoConfig motor_io;
  try {
    tp::params::Registry rc, rm;
    control.declare(rc);
    motor_io.declare(rm);
    tp::params::load_config_files(rc, configs, tp::config::known_sections());
    tp::params::load_config_files(rm, configs, tp::config::known_sections());
    std::string dir = configs.empty() ? "." : configs.back();
    dir = dir.find('/') == std::string::npos ? "." : dir.substr(0, dir.rfind('/'));
    control.validate(dir);
    motor_io.validate();
  } catch (const std::exception& e) {
    std::cerr << "bench_loop_jitter: bad configuration: " << e.what() << "\n";
    return 2;
  }
  const int cpus = static_cast<int>(std::thread::hardware_concurrency());
  const bool pinned = cpus >= 2 && pin_to(0);

  struct Condition {
    std::string name;
    std::vector<int> spin_cpus;
  };
  std::vector<Condition> conditions{{"no added load", {}}};
  if (pinned) {
    conditions.push_back({"busy loop on the other core (CPU 1)", {1}});
    conditions.push_back({"busy loops on both cores (CPU 0 and 1)", {0, 1}});
  } else {
    conditions.push_back({"busy loop (one, unpinned)", {-1}});
  }

  tp::bench::Table t;
  t.head = {"loop",           "rate Hz",      "load",         "steps",
            "mean period ms", "|dev| p50 us", "|dev| p99 us", "|dev| max us",
            "late p50 us",    "late p99 us",  "late max us"};
  bool finite = true;
  std::vector<std::string> loads;
  for (const auto& c : conditions) {
    std::vector<pid_t> spinners;
    for (int cpu : c.spin_cpus) spinners.push_back(start_spinner(cpu < 0 ? 0 : cpu));
    if (!spinners.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    loads.push_back(tp::bench::loadavg());
    std::atomic<bool> stop{false};
    LoopRun ctl_run, mio_run;
    const auto reserve = static_cast<std::size_t>(seconds * 1100) + 16;
    ctl_run.wake_mono.reserve(reserve);
    ctl_run.now_sys.reserve(reserve);
    mio_run.wake_mono.reserve(reserve);
    mio_run.now_sys.reserve(reserve);
    tp::control::TrackSpeedController controller(control.controller, control.vehicle,
                                                 control.curve());
    volatile double sink = 0;  // keeps the controller call
    std::thread ctl([&] {
      tp::time::SystemClock clock;
      const double dt = 1.0 / control.rate_hz;
      tp::bus::run_periodic(clock, tp::time::from_seconds(dt), stop, [&](tp::time::Nanos now) {
        ctl_run.wake_mono.push_back(mono_ns());
        ctl_run.now_sys.push_back(now);
        tp::control::ControlInputs in;
        in.v_d_m_s = 0.1;
        in.psi_d_rad = 0.05;
        in.v_m_s = 0.09;
        const auto o = controller.update(in, dt);
        sink = sink + o.left_rad_s;
      });
    });
    std::thread mio([&] {
      tp::time::SystemClock clock;
      tp::bus::run_periodic(clock, tp::time::from_seconds(1.0 / motor_io.rate_hz), stop,
                            [&](tp::time::Nanos now) {
                              mio_run.wake_mono.push_back(mono_ns());
                              mio_run.now_sys.push_back(now);
                            });
    });
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    stop = true;
    ctl.join();
    mio.join();
    for (pid_t p : spinners) {
      ::kill(p, SIGKILL);
      waitpid(p, nullptr, 0);
    }
    for (const auto& [name, rate, run] :
         std::vector<std::tuple<std::string, double, const LoopRun*>>{
             {"control (Eq. 12-25 update)", control.rate_hz, &ctl_run},
             {"motor_io (empty step)", motor_io.rate_hz, &mio_run}}) {
      const auto r = evaluate(*run, rate);
      finite = finite && std::isfinite(r.dev_us.p99) && std::isfinite(r.late_us.p99);
      t.rows.push_back({name, tp::bench::fmt("%.0f", rate), c.name, std::to_string(r.steps),
                        tp::bench::fmt("%.3f", r.mean_period_ms),
                        tp::bench::fmt("%.0f", r.dev_us.p50), tp::bench::fmt("%.0f", r.dev_us.p99),
                        tp::bench::fmt("%.0f", r.dev_us.max), tp::bench::fmt("%.0f", r.late_us.p50),
                        tp::bench::fmt("%.0f", r.late_us.p99),
                        tp::bench::fmt("%.0f", r.late_us.max), std::to_string(r.restarts)});
    }
  }
  std::ostringstream s;
  s << "- machine: " << tp::bench::machine()
    << "; shared with other work (load averages 1/5/15 min at each window's start:";
  for (std::size_t i = 0; i < loads.size(); ++i) s << (i ? "; " : " ") << loads[i];
  s << ")\n"
    << "- loops: tp::bus::run_periodic on tp::time::SystemClock (the services' --clock system "
       "path: sleep_for slices of at most 50 ms), rates from";
  for (const auto& c : configs) s << " " << c.substr(c.rfind('/') + 1);
  s << " (control.rate_hz " << control.rate_hz << ", motor_io.rate_hz " << motor_io.rate_hz
    << "); both loops in one process, " << (pinned ? "pinned to CPU 0" : "not pinned")
    << ", default scheduling (SCHED_OTHER, nice 0)\n"
    << "- " << seconds << " s per load condition; |dev| = |measured period - nominal period| "
    << "(CLOCK_MONOTONIC at step entry); late = step time - the time run_periodic scheduled it "
       "for (system clock); restarts = steps more than 2 periods late, after which run_periodic "
       "restarts its schedule\n"
    << "- load: a child process spinning in a loop, pinned as stated\n";
  std::cout << "loop period jitter\n" << t.text() << "\n" << s.str();
  return tp::bench::finish(
      "bench_loop_jitter", out,
      "### Control-loop period jitter (system clock)\n\n" + t.markdown() + "\n" + s.str(), finite,
      " (window too short?)");
}
