// Starts trackpilot's processes for system tests: each a real child process on its own DDS
// domain, logs in a per-test folder, all stopped (SIGTERM, then SIGKILL) when the test ends.
#pragma once

#include <sys/types.h>

#include <csignal>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tp::systest {

std::string source_dir();
std::string bin_dir();

/// A child process (fork + execvp) with its output in `log` and `env` added to its environment.
/// It dies with the test (PR_SET_PDEATHSIG); the destructor stops it (SIGTERM, then SIGKILL after
/// the stop grace). Used by the system tests, the two-host test and the benchmark programs.
class Process {
 public:
  Process(const std::string& name, const std::vector<std::string>& argv, const std::string& log,
          const std::map<std::string, std::string>& env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  bool alive();
  /// Waits for exit up to `timeout`; returns the exit code (128 + signal), or nullopt.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  /// Sends `sig`, then SIGKILL if it has not exited after `grace`.
  void stop(int sig = SIGTERM, std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  void terminate() { stop(SIGTERM, grace_); }  ///< SIGTERM, then SIGKILL after the stop grace
  void terminate(std::chrono::milliseconds grace) { stop(SIGTERM, grace); }
  void kill_now();  ///< SIGKILL (a crash, as far as the others can tell)
  /// How long terminate() and the destructor wait after SIGTERM (3 s unless set).
  void set_stop_grace(std::chrono::milliseconds g) { grace_ = g; }
  const std::string& name() const { return name_; }
  const std::string& log() const { return log_; }
  pid_t pid() const { return pid_; }
  /// CLOCK_MONOTONIC [ns] just before the fork.
  std::int64_t start_ns() const { return start_ns_; }

 private:
  std::string name_, log_;
  pid_t pid_ = -1;
  std::int64_t start_ns_ = 0;
  std::chrono::milliseconds grace_{3000};
  std::optional<int> status_;
};

/// The simulated vehicle stack: plant, motor_io, fusion, guidance, control.
class Stack {
 public:
  /// `start_mission` places the plant at that mission's start pose. `with_vision`: also the
  /// simulated camera and tp-vision, with deploy/config/sim_vision.yaml (vision in the loop).
  /// `keystore`: a DDS Security keystore (tp-keys init with deploy/security/deployment.yaml):
  /// each process then runs as its enclave, vehicle/NAME (the station surface/station).
  /// `start_gap`: wait this long after starting each process, so that secured participants
  /// authenticate one newcomer at a time (see test_security_stack's lane change).
  Stack(const std::string& test_name, const std::string& start_mission, double rtf,
        const std::vector<std::string>& extra_sets = {}, bool with_vision = false,
        const std::string& keystore = "",
        std::chrono::milliseconds start_gap = std::chrono::milliseconds(0));
  int domain() const { return domain_; }
  /// The domain the next Stack of this process will use (to start a process before it).
  static int next_domain();
  const std::string& dir() const { return dir_; }
  /// Common options every process gets (domain, profile, configs, vehicle id).
  std::vector<std::string> common_args() const;
  Process& proc(const std::string& name) { return *procs_.at(name); }
  /// Runs tp-station with `args` (after the common options) and waits; returns its exit code.
  int station(const std::vector<std::string>& args, std::chrono::seconds timeout);
  /// --keystore and --identity for enclave `identity` (empty without a keystore).
  std::vector<std::string> security_args(const std::string& identity) const;
  /// Names of processes that are not running any more.
  std::vector<std::string> dead();
  /// Last `lines` lines of a process log, for failure messages.
  static std::string tail(const std::string& path, int lines = 15);

 private:
  int domain_;
  bool with_vision_ = false;
  std::string keystore_;
  std::string dir_;
  std::map<std::string, std::unique_ptr<Process>> procs_;
};

}  // namespace tp::systest
