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

/// Nanoseconds on the bus clock: simulation time, or on a vehicle the monotonic clock
/// (CLOCK_MONOTONIC, since boot: shared by the processes of one host, never stepped).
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
  /// How far ahead of now() a peer's stamp may be and still be believed [s]: the spread of the
  /// processes' views of this clock. 0.5 s on a vehicle (same-host monotonic clock).
  virtual double future_tolerance_s() const { return 0.5; }
  /// Clock seconds per wall second (1 on a vehicle; N in simulation at N x real time).
  /// Limits that people and networks live by in wall time (an operator command's expiry) are
  /// this many clock seconds long.
  virtual double real_time_factor() const { return 1.0; }
  /// True when every process on the bus reads the same clock (the plant's, in simulation);
  /// false for the monotonic clock, whose origin differs from host to host.
  virtual bool shared_by_all_hosts() const { return false; }
};

/// The vehicle's clock: monotonic (std::chrono::steady_clock, CLOCK_MONOTONIC on Linux), so a
/// step of the wall clock (NTP, an operator, libfaketime) changes no period, timeout or age.
/// Wall time is never subtracted anywhere; logs may print it.
class SystemClock final : public Clock {
 public:
  Nanos now() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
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
