// The plant's published clock as a tp::time::Clock (simulation time on the bus).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>

#include "bus/bus.hpp"
#include "bus/topics.hpp"

namespace tp::bus {

/// Only the clock of this bus's vehicle id is followed (two simulated vehicles may share a
/// domain). A sample more than kMaxStep_s ahead of the current time is rejected and counted
/// (one far-future sample would otherwise freeze every service that waits on the clock) until
/// kConfirmSamples samples in a row, each within kMaxStep_s of the one before, confirm the new
/// time: a reader that was cut off from the plant (a tether outage) follows again when the link
/// returns. A non-finite or out-of-range real-time factor is rejected too.
class BusClock final : public time::Clock {
 public:
  static constexpr double kMaxStep_s = 5.0;
  static constexpr int kConfirmSamples = 5;
  explicit BusClock(Bus& bus);
  /// Simulation time [ns] of the newest clock sample, or -1 before the first one.
  time::Nanos now() const override { return now_.load(); }
  bool wait_until(time::Nanos t, const std::atomic<bool>& stop) override;
  double real_time_factor() const override {
    const double f = rtf_.load();
    return f > 1.0 ? f : 1.0;
  }
  bool shared_by_all_hosts() const override { return true; }
  /// Free-running simulation at N x real time: the processes' views of bus time differ by their
  /// wall delays x N, so a peer's stamp may be ahead of ours by that much: 0.5 s plus 0.5 s of
  /// wall delay x N (measured: 2.5 s of spread at 5x on a loaded 2-core machine). A lock-step
  /// simulation would make the spread zero.
  double future_tolerance_s() const override;
  /// Clock samples rejected: another vehicle's, a jump ahead beyond kMaxStep_s, a bad factor.
  std::uint64_t rejected() const { return rejected_.load(); }

 private:
  std::atomic<time::Nanos> now_{-1};
  std::atomic<double> rtf_{1.0};
  std::atomic<std::uint64_t> rejected_{0};
  // Only the reader's listener thread touches these.
  bool confirms_jump(time::Nanos t);
  int jump_run_ = 0;
  time::Nanos jump_last_ = 0;
  Notifier tick_;
  std::unique_ptr<Reader<msg::Clock>> reader_;
};

/// The vehicle's clock as a station on another host sees it, for stamping operator commands
/// (MissionCommand.hdr.stamp_ns is the issue time on the vehicle's clock, so guidance and
/// motor_io can expire it). On the shared bus clock that is the station's own clock; on the
/// monotonic clock, whose origin differs per host, it is the newest vehicle stamp heard plus the
/// station's own monotonic time since it was heard (no wall-clock synchronisation needed).
/// Thread-safe (a web server's handlers stamp while its poll thread hears).
class VehicleTime {
 public:
  /// A sample of our vehicle stamped `vehicle_stamp` arrived now.
  void heard(time::Nanos vehicle_stamp);
  /// Whether now() is the vehicle's time: `own` is the shared bus clock and has started, or a
  /// vehicle sample was heard. A command stamped before that would be refused as expired.
  bool known(const time::Clock& own) const;
  /// The vehicle's clock now, estimated; `own` before anything was heard (never negative).
  time::Nanos now(const time::Clock& own) const;
  /// The newest vehicle stamp heard (0 before any): echoed in MissionCommand.status_stamp_ns.
  time::Nanos last_heard() const;

 private:
  mutable std::mutex m_;
  time::Nanos stamp_ = -1;
  std::chrono::steady_clock::time_point at_{};
};

/// "bus" (the plant's clock, simulation) or "system" (wall clock, vehicle).
std::unique_ptr<time::Clock> make_clock(Bus& bus, const std::string& kind);

}  // namespace tp::bus
