// tp::time — the one clock interface every service reads time through.
//
// On a vehicle it is the system clock; in simulation it is the plant's published clock, so the
// whole multi-process system can run faster than real time and a recorded run can be replayed.
// Algorithms never see a clock: services pass them dt.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace tp::time {

/// Nanoseconds on the bus clock (simulation time or system time since the epoch).
using Nanos = std::int64_t;

constexpr double to_seconds(Nanos ns) {
  return static_cast<double>(ns) * 1e-9;
}
constexpr Nanos from_seconds(double s) {
  return static_cast<Nanos>(s * 1e9);
}

class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time on this clock [ns]. Negative means "not started" (no bus clock seen yet).
  virtual Nanos now() const = 0;
  /// Block until now() >= t or stop is set. Returns false when stopped.
  virtual bool wait_until(Nanos t, const std::atomic<bool>& stop) = 0;
};

/// The system (wall) clock.
class SystemClock final : public Clock {
 public:
  Nanos now() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
  bool wait_until(Nanos t, const std::atomic<bool>& stop) override;
};

/// A clock moved by hand, for tests.
class ManualClock final : public Clock {
 public:
  Nanos now() const override { return t_.load(); }
  void set(Nanos t) { t_.store(t); }
  void advance(Nanos dt) { t_.fetch_add(dt); }
  bool wait_until(Nanos t, const std::atomic<bool>& stop) override;

 private:
  std::atomic<Nanos> t_{0};
};

}  // namespace tp::time
