// The systemd service manager's side of a vehicle service: readiness and the watchdog.
//
// The vehicle units are Type=notify with WatchdogSec (deploy/systemd): the service says READY=1
// when its loop runs its first step, and WATCHDOG=1 from the loop itself, so a loop that hangs
// (a handler stuck on a value, a deadlock) stops the pings and systemd kills and restarts the
// process; the restarted motor_io starts latched, so the restart never moves the vehicle. The
// pings go at a quarter of the WATCHDOG_USEC systemd gives (sd_watchdog_enabled), measured on the
// monotonic clock. Without NOTIFY_SOCKET (a shell, a test) every call does nothing.
#pragma once

#include <chrono>
#include <cstdint>

namespace tp::bus {

class Watchdog {
 public:
  Watchdog();
  /// One step of the service loop ran: READY=1 the first time, WATCHDOG=1 when due.
  void step();
  /// The loop is ending (SIGTERM): STOPPING=1.
  void stopping();
  /// The ping interval [us]; 0 when systemd asked for no watchdog.
  std::uint64_t interval_us() const { return interval_us_; }

 private:
  bool ready_sent_ = false;
  std::uint64_t interval_us_ = 0;
  std::chrono::steady_clock::time_point next_{};
};

}  // namespace tp::bus
