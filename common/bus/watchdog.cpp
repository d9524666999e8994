#include "bus/watchdog.hpp"

#include <systemd/sd-daemon.h>

namespace tp::bus {

Watchdog::Watchdog() {
  std::uint64_t usec = 0;
  // > 0: WATCHDOG_USEC is set for this process (WATCHDOG_PID, if set, is ours).
  if (sd_watchdog_enabled(0, &usec) > 0) interval_us_ = usec / 4;
}

void Watchdog::step() {
  const auto now = std::chrono::steady_clock::now();
  if (!ready_sent_) {
    sd_notify(0, "READY=1");
    ready_sent_ = true;
  }
  if (interval_us_ == 0 || now < next_) return;
  sd_notify(0, "WATCHDOG=1");
  next_ = now + std::chrono::microseconds(interval_us_);
}

void Watchdog::stopping() {
  sd_notify(0, "STOPPING=1");
}

}  // namespace tp::bus
