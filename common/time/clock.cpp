#include "time/clock.hpp"

#include <algorithm>
#include <thread>

namespace tp::time {

bool SystemClock::wait_until(Nanos t, const std::atomic<bool>& stop) {
  // Sleep in slices so that a stop request is seen within 50 ms.
  while (!stop.load()) {
    const Nanos left = t - now();
    if (left <= 0) return true;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<Nanos>(left, 50'000'000)));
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
