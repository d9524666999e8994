// The plant's published clock as a tp::time::Clock (simulation time on the bus).
#pragma once

#include <atomic>
#include <memory>

#include "bus/bus.hpp"
#include "bus/topics.hpp"

namespace tp::bus {

class BusClock final : public time::Clock {
 public:
  explicit BusClock(Bus& bus);
  /// Simulation time [ns] of the newest clock sample, or -1 before the first one.
  time::Nanos now() const override { return now_.load(); }
  bool wait_until(time::Nanos t, const std::atomic<bool>& stop) override;
  double real_time_factor() const { return rtf_.load(); }

 private:
  std::atomic<time::Nanos> now_{-1};
  std::atomic<double> rtf_{1.0};
  Notifier tick_;
  std::unique_ptr<Reader<msg::Clock>> reader_;
};

/// "bus" (the plant's clock, simulation) or "system" (wall clock, vehicle).
std::unique_ptr<time::Clock> make_clock(Bus& bus, const std::string& kind);

}  // namespace tp::bus
