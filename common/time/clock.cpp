#include "time/clock.hpp"

#include <algorithm>
#include <thread>

namespace tp::time {

bool SystemClock::wait_until(Nanos t, const std::atomic<bool>& stop) {
  // Sleep in slices so that a stop request is seen within 50 ms. sleep_until on steady_clock
  // is clock_nanosleep(CLOCK_MONOTONIC): a wall-clock step does not move the wake-up.
  while (!stop.load()) {
    const Nanos n = now();
    if (n >= t) return true;
    const Nanos until = std::min<Nanos>(t, n + 50'000'000);
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::nanoseconds(until))));
  }
  return false;
}

bool ManualClock::wait_until(Nanos t, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    if (now() >= t) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return false;
}

}  // namespace tp::time
