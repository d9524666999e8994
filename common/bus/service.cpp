#include "bus/service.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>

#include <pthread.h>
#include <sched.h>

#include "bus/bus_clock.hpp"
#include "bus/topics.hpp"
#include "bus/watchdog.hpp"
#include "cli/cli.hpp"
#include "config/process_config.hpp"
#include "security/pki.hpp"

namespace tp::bus {
namespace {

std::atomic<bool> g_stop{false};
std::string g_config_dir = ".";
void on_signal(int) {
  g_stop.store(true);
}

std::string security_line(const SecurityStatus& s) {
  if (s.secured)
    return "DDS Security as " + s.identity + ", " + s.subject + ", certificate valid until " +
           security::iso_utc(static_cast<std::time_t>(s.not_after_s)) + "Z";
  return s.warning.empty() ? "no DDS Security" : s.warning;
}

}  // namespace

void add_security_options(CLI::App& app, SecurityOptions& options, const std::string& name) {
  app.add_option(
         "--keystore", options.keystore,
         "DDS Security keystore (tp-keys init; default: the profile's tp.security.keystore)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--identity", options.identity,
                 "DDS Security identity HOST/NAME (default: the profile's host / " + name + ")");
  app.add_flag("--insecure", options.insecure,
               "run without DDS Security although the profile requires it (Health warns)");
}

int run_service(int argc, char** argv, const ServiceSpec& spec, tp::params::Registry& params,
                const std::function<void(ServiceContext&)>& body) {
  CLI::App app{spec.description, spec.name};
  BusOptions bus_opt;
  bus_opt.name = spec.name;
  std::vector<std::string> config_files;
  std::string clock_kind = "bus";
  std::vector<std::string> sets;
  bool print_params = false;
  app.add_option("--domain", bus_opt.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profile", bus_opt.profile_file, "Fast DDS XML profile file")
      ->check(CLI::ExistingFile);
  app.add_option("--participant-profile", bus_opt.participant_profile,
                 "participant profile name in the XML file");
  app.add_option("--vehicle-id", bus_opt.vehicle_id, "vehicle id (the topic instance key)");
  app.add_option(
      "--dds-statistics", bus_opt.statistics,
      "Fast DDS statistics topics to publish for monitoring tools, ';'-separated "
      "(e.g. PUBLICATION_THROUGHPUT_TOPIC;HISTORY_LATENCY_TOPIC; see common/bus/bus.hpp)");
  app.add_option("--config", config_files,
                 "parameter file (YAML); repeat to layer files, later wins")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--set", sets, "override a parameter: name=value (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--clock", clock_kind, "time source: bus (simulation clock) or system")
      ->check(CLI::IsMember({"bus", "system"}));
  app.add_flag("--print-params", print_params, "print the parameter table and exit");
  add_security_options(app, bus_opt.security, spec.name);
  if (spec.add_options) spec.add_options(app);
  if (const auto rc = tp::cli::parse(app, argc, argv)) return *rc;
  if (bus_opt.vehicle_id.empty() || bus_opt.vehicle_id.size() > 31) {
    std::cerr << spec.name << ": --vehicle-id must be 1-31 characters\n";
    return 2;
  }
  if (!config_files.empty()) {
    g_config_dir = std::filesystem::path(config_files.back()).parent_path().string();
    if (g_config_dir.empty()) g_config_dir = ".";
  }
  try {
    tp::params::load_config_files(params, config_files, tp::config::known_sections());
    for (const auto& s : sets) params.set_assignment(s);
    if (spec.validate) spec.validate();
  } catch (const tp::params::ParamError& e) {
    std::cerr << spec.name << ": bad parameter: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << spec.name << ": bad configuration: " << e.what() << "\n";
    return 2;
  }
  if (print_params) {
    std::cout << params.table();
    return 0;
  }
  if (spec.run_without_bus) {
    try {
      if (const auto rc = spec.run_without_bus()) return *rc;
    } catch (const std::exception& e) {
      std::cerr << spec.name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    for (int rejoins = 0;; ++rejoins) {
      Bus bus(bus_opt);
      auto clock = make_clock(bus, clock_kind);
      ServiceContext ctx{spec.name, bus, *clock, g_stop, rejoins};
      if (rejoins == 0) {
        std::cerr << spec.name << ": running on domain " << bus_opt.domain_id << " as vehicle '"
                  << bus_opt.vehicle_id << "' (clock: " << clock_kind << "; "
                  << security_line(bus.security()) << ")\n";
        if (const auto& sec = bus.security(); sec.secured) {
          const double days = static_cast<double>(sec.not_after_s - std::time(nullptr)) / 86400.0;
          if (days <= HealthReporter::kExpiryWarningDays)
            std::cerr << spec.name << ": WARNING: the DDS Security certificate of " << sec.identity
                      << " expires in " << static_cast<int>(days) << " days (tp-keys renew)\n";
        }
      }
      try {
        body(ctx);
        break;
      } catch (const RejoinBus& e) {
        if (g_stop.load()) break;
        std::cerr << spec.name << ": " << e.what() << "; leaving the bus and joining again as a "
                  << "new participant (rejoin " << rejoins + 1 << ")\n";
      }
    }
    std::cerr << spec.name << ": stopped\n";
  } catch (const SecurityConfigError& e) {
    std::cerr << spec.name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << spec.name << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

HealthReporter::HealthReporter(Bus& bus, std::string service, double hold_s)
    : writer_(bus.writer<msg::Health>(topic::kHealth, qos::kDiagnostics)),
      security_(bus.security()),
      service_(std::move(service)),
      hold_ns_(time::from_seconds(hold_s)) {
  set(msg::HEALTH_STARTING);
}

void HealthReporter::set(std::uint8_t state, const std::string& error) {
  wanted_state_ = state;
  wanted_error_ = error.substr(0, 255);
  // Running without the security the profile asks for, or on a certificate about to expire, is
  // a standing warning (the service's own problems come first).
  if (state == msg::HEALTH_OK || state == msg::HEALTH_STARTING) {
    if (!security_.warning.empty()) {
      wanted_state_ = msg::HEALTH_WARN;
      wanted_error_ = security_.warning;
    } else if (const auto soon = expiry_warning()) {
      wanted_state_ = msg::HEALTH_WARN;
      wanted_error_ = *soon;
    }
  }
}

std::optional<std::string> HealthReporter::expiry_warning() const {
  if (!security_.secured) return std::nullopt;
  // Certificates are dated in wall time, so this one comparison uses it.
  const double days = static_cast<double>(security_.not_after_s - std::time(nullptr)) / 86400.0;
  if (days > kExpiryWarningDays) return std::nullopt;
  if (days < 0) return "DDS Security certificate of " + security_.identity + " has expired";
  return "DDS Security certificate of " + security_.identity + " expires in " +
         std::to_string(static_cast<int>(days)) + " days (tp-keys renew)";
}

void HealthReporter::step(time::Nanos now) {
  ++steps_;
  // A refused participant or permission is news for the operator: shown as a WARN (held).
  std::string refused;
  for (auto& e : SecurityEvents::instance().since(security_seen_)) refused = std::move(e);
  if (!refused.empty() && wanted_state_ != msg::HEALTH_ERROR &&
      wanted_state_ != msg::HEALTH_STOPPED) {
    wanted_state_ = msg::HEALTH_WARN;
    wanted_error_ = ("DDS Security: " + refused).substr(0, 255);
  }
  const bool problem = wanted_state_ == msg::HEALTH_WARN || wanted_state_ == msg::HEALTH_ERROR;
  const bool holding =
      (state_ == msg::HEALTH_WARN || state_ == msg::HEALTH_ERROR) && now - raised_ < hold_ns_;
  // A problem replaces whatever is shown unless a worse one is being held; anything else waits
  // for the hold to run out.
  const bool take = wanted_state_ == msg::HEALTH_STOPPED ||
                    (problem ? !(holding && wanted_state_ < state_) : !holding);
  if (take && (wanted_state_ != state_ || wanted_error_ != error_)) {
    state_ = wanted_state_;
    error_ = wanted_error_;
    changed_ = true;
  }
  if (problem && take) raised_ = now;
  if (changed_ || now >= next_) publish_now(now);
}

void HealthReporter::publish_now(time::Nanos now) {
  msg::Health h;
  h.service(service_);
  h.state(state_);
  h.last_error(error_);
  h.steps(steps_);
  h.identity(security_.identity.substr(0, 64));
  h.identity_expires_s(security_.not_after_s);
  writer_->publish(h, now);
  changed_ = false;
  next_ = now + 1'000'000'000;
}

void run_periodic(time::Clock& clock, time::Nanos period, const std::atomic<bool>& stop,
                  const std::function<void(time::Nanos)>& step) {
  // Before the first bus clock sample now() is negative: wait for time to start.
  Watchdog watchdog;  // READY=1 at the first step, WATCHDOG=1 from this loop (systemd units)
  if (!clock.wait_until(0, stop)) return;
  time::Nanos next = clock.now();
  while (!stop.load()) {
    if (!clock.wait_until(next, stop)) break;
    const time::Nanos now = clock.now();
    step(now);
    watchdog.step();
    next += period;
    if (now - next > period) next = now + period;
  }
  watchdog.stopping();
}

std::string set_loop_priority(int priority) {
  if (priority <= 0) return "";
  sched_param sp{};
  sp.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (err == 0) return "";
  return "loop not real-time (SCHED_FIFO " + std::to_string(priority) +
         " refused: " + std::strerror(err) + "; needs CAP_SYS_NICE or LimitRTPRIO)";
}

const std::string& config_dir() {
  return g_config_dir;
}

tp::safety::StampPolicy stamp_policy(const time::Clock& clock, double max_age_s) {
  return {clock.future_tolerance_s(), max_age_s * clock.real_time_factor()};
}

double age_s(time::Nanos now, time::Nanos then) {
  if (then < 0) return std::numeric_limits<double>::infinity();
  return time::to_seconds(now - then);
}

void SampleAge::taken(time::Nanos bus_now, time::Nanos stamp) {
  stamp_ = stamp;
  age_when_taken_s_ = std::max(0.0, time::to_seconds(bus_now - stamp));
  wall_taken_ = std::chrono::steady_clock::now();
}

double SampleAge::age_s(time::Nanos bus_now) const {
  if (stamp_ < 0) return std::numeric_limits<double>::infinity();
  const double bus_age = time::to_seconds(bus_now - stamp_);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_taken_).count();
  if (wall_s >= kMinWall_s) return bus_age;
  return std::min(bus_age, age_when_taken_s_ + wall_s);
}

}  // namespace tp::bus
