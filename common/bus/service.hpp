// What every service's main() shares: options, parameters, the bus, the clock, signals, health.
//
// A service main() is: declare its parameters, then run_service(...) with a body that builds
// the node and runs it. Bad options or parameters end the process with exit code 2 and the
// reason; a runtime failure with exit code 1.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bus/bus.hpp"
#include "params/params.hpp"
#include "safety/input_check.hpp"
#include "time/clock.hpp"

namespace CLI {
class App;
}

namespace tp::bus {

struct ServiceContext {
  std::string service;  ///< e.g. "guidance"
  Bus& bus;
  time::Clock& clock;
  const std::atomic<bool>& stop;  ///< set by SIGINT/SIGTERM
  int rejoins = 0;  ///< how often the body was started again on a new participant (RejoinBus)
};

/// Thrown by a service body that cannot reach its peers from this participant: run_service
/// deletes the participant (and the clock on it), creates a new one with a new GUID and runs the
/// body again from the start, with ServiceContext::rejoins one higher. The body decides how often
/// it asks. Fast DDS 2.9.1 can leave one pair of participants unmatched for good while both see
/// everyone else; a new participant starts that pair's discovery (and, secured, its handshake)
/// afresh.
struct RejoinBus : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ServiceSpec {
  std::string name;         ///< service name, also its Health key and the participant name
  std::string description;  ///< one line for --help
  /// Cross-parameter checks after the file and --set are applied; throw tp::params::ParamError.
  std::function<void()> validate;
  /// Extra command-line options of this service (may be empty).
  std::function<void(CLI::App&)> add_options;
  /// After the parameters are checked, before the bus: work that needs no bus (e.g. checking a
  /// file) returns the process exit code; std::nullopt goes on to create the bus and run the body.
  std::function<std::optional<int>()> run_without_bus = nullptr;
};

/// Adds --keystore, --identity and --insecure (run_service does it for every service).
void add_security_options(CLI::App& app, SecurityOptions& options, const std::string& name);

/// Parse options, load parameters, create the bus and clock, install signal handlers and run
/// `body`. Returns the process exit code.
int run_service(int argc, char** argv, const ServiceSpec& spec, tp::params::Registry& params,
                const std::function<void(ServiceContext&)>& body);

/// Publishes this service's Health at 1 Hz of bus time, and at once on a change of state.
/// A warning or error is held for at least `hold_s` of bus time after it was last raised, so a
/// one-step problem (a rejected message) is seen by a monitor and not overwritten at once.
class HealthReporter {
 public:
  HealthReporter(Bus& bus, std::string service, double hold_s = 2.0);
  /// The state this step found: one of tp::msg::HEALTH_*; `error` empty when none. An OK
  /// state becomes a WARN while the bus runs without the security its profile requires or the
  /// identity's certificate expires within kExpiryWarningDays.
  void set(std::uint8_t state, const std::string& error = "");
  static constexpr double kExpiryWarningDays = 30;
  /// Call once per loop step with the bus time.
  void step(time::Nanos now);
  void publish_now(time::Nanos now);

 private:
  std::optional<std::string> expiry_warning() const;

  std::unique_ptr<Writer<msg::Health>> writer_;
  const SecurityStatus& security_;
  std::string service_;
  std::uint8_t state_ = 0, wanted_state_ = 0;
  std::string error_, wanted_error_;
  time::Nanos hold_ns_, raised_ = 0;
  bool changed_ = true;
  time::Nanos next_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t security_seen_ = 0;
};

/// Calls `step(now)` every `period` of clock time until stop; returns when stopped. Tells systemd
/// READY=1 at the first step and feeds its watchdog from this loop (bus/watchdog.hpp).
/// If the clock jumps ahead by more than a period (a stalled process, a paused simulation) the
/// schedule restarts from now instead of running a burst of catch-up steps.
void run_periodic(time::Clock& clock, time::Nanos period, const std::atomic<bool>& stop,
                  const std::function<void(time::Nanos)>& step);

/// Runs the calling thread SCHED_FIFO at `priority` (1-99; 0 leaves it as it is) so that a busy
/// machine does not delay a loop's ticks. Returns an empty string when done, else why not (e.g.
/// no CAP_SYS_NICE and no RLIMIT_RTPRIO: systemd's LimitRTPRIO=). Only this thread changes: the
/// threads Fast DDS started before keep their policy.
std::string set_loop_priority(int priority);

/// The folder of the last --config file (or "." without one): relative paths in parameter files
/// are taken against it.
const std::string& config_dir();

/// How a service judges a peer's stamp [s]: ahead of its clock by more than the clock's
/// future_tolerance_s, or older on arrival than `max_age_s` of wall time (in free-running
/// simulation at N x real time, N x as many bus seconds: the processes' views of bus time differ
/// by their wall delays x N), and it is rejected.
tp::safety::StampPolicy stamp_policy(const time::Clock& clock, double max_age_s);

/// Seconds between two bus stamps, or +infinity when `then` is negative ("never").
double age_s(time::Nanos now, time::Nanos then);

/// The age of the last sample a service took, for its timeouts, so that they hold at any
/// simulation speed. The bus clock of a simulation runs N times faster than the wall; a timeout of
/// T bus seconds would then fire after T/N wall seconds, less than a scheduling hiccup at N = 10
/// or more (the "nav lost" / "link lost" pauses measured at --rtf 20-50). So for the first
/// kMinWall_s of wall time after the sample was taken its age is at most its age when taken plus
/// the wall time since; after that, the bus age. In real time (bus = wall) that is the bus age
/// exactly; at N x real time a bus-second timeout T compared with age_s() fires after
/// min(T, kMinWall_s) wall seconds, and fresh() (T x N bus seconds) after about T wall seconds.
class SampleAge {
 public:
  static constexpr double kMinWall_s = 1.0;
  /// The sample stamped `stamp` (bus) was taken now (`bus_now`).
  void taken(time::Nanos bus_now, time::Nanos stamp);
  /// +infinity before any sample.
  double age_s(time::Nanos bus_now) const;
  /// Age within `timeout_s` of wall time: T at real time, T x N bus seconds at N x real time,
  /// the limit stamp_policy() gives a sample on arrival and motor_io's wall scale. A bus-second
  /// timeout would undo what the gate let in: in free-running simulation the processes' clocks
  /// spread by their wall delays x N, so a sample arriving 0.2 s (wall) late at 3x is 0.6 bus
  /// seconds old on arrival, and a 0.5 s navigation timeout paused a running mission as "nav lost".
  bool fresh(time::Nanos bus_now, double timeout_s, const time::Clock& clock) const {
    return age_s(bus_now) <= timeout_s * clock.real_time_factor();
  }
  bool any() const { return stamp_ >= 0; }

 private:
  time::Nanos stamp_ = -1;
  double age_when_taken_s_ = 0;
  std::chrono::steady_clock::time_point wall_taken_{};
};

}  // namespace tp::bus
