// tp::safety — judging every input a vehicle service reads before it acts on it.
//
// A service never acts on a sample it cannot trust: one from another vehicle, stamped in the
// future beyond a small tolerance (on a vehicle 0.5 s; in free-running simulation the spread of
// the processes' views of bus time, Clock::future_tolerance_s), older than its timeout, or with
// a non-finite or out-of-range field. Each rejection is counted per topic and reason, and the
// newest one is what Health names ("tp/nav/pose_fix: stamped 86400.0 s in the future (3 so far)").
// PX4 and ArduPilot reject stale set-points the same way (0.5 s).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "time/clock.hpp"

namespace tp::safety {

enum class Reject : std::uint8_t {
  None = 0,
  Foreign,     ///< another vehicle's sample
  Future,      ///< stamped more than the tolerance ahead of now
  Stale,       ///< older than its timeout when it arrived
  NonFinite,   ///< a NaN or infinite field
  OutOfRange,  ///< a field outside its documented range
  Regressed,   ///< older than the newest sample already taken from the same source
};
const char* to_string(Reject r);

/// How a topic's stamps are judged [s].
struct StampPolicy {
  double future_tolerance_s = 0.5;                             ///< > 0
  double max_age_s = std::numeric_limits<double>::infinity();  ///< older on arrival: stale

  /// A durable input (a transient-local mission): any age, but never from the future.
  StampPolicy future_only() const { return {future_tolerance_s}; }
};

/// The verdict on a stamp [ns, the service's clock] at `now` [ns].
Reject judge_stamp(time::Nanos now, time::Nanos stamp, const StampPolicy& policy);

/// True when every value is finite.
inline bool all_finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!(v - v == 0.0)) return false;  // NaN and +-inf
  }
  return true;
}

/// Counts accepted and rejected samples per topic; remembers the newest rejection for Health.
class InputMonitor {
 public:
  void accepted(const std::string& topic);
  /// `detail` says what was wrong in words ("stamped 86400.0 s in the future").
  void rejected(const std::string& topic, Reject why, time::Nanos now, const std::string& detail);

  std::uint64_t accepted_count(const std::string& topic) const;
  std::uint64_t rejected_count(const std::string& topic, Reject why) const;
  std::uint64_t rejected_total() const { return total_rejected_; }
  /// Samples of other vehicles (Reject::Foreign): counted, never a Health warning.
  std::uint64_t foreign_total() const { return foreign_total_; }

  /// The newest rejection (other than of another vehicle's sample) if it happened within
  /// `window_s` before `now`, as one line for Health:
  /// "rejected tp/nav/pose_fix: stamped 86400.0 s in the future (3 so far)".
  std::optional<std::string> recent(time::Nanos now, double window_s = 2.0) const;

 private:
  std::map<std::string, std::uint64_t> accepted_;
  std::map<std::pair<std::string, Reject>, std::uint64_t> rejected_;
  std::uint64_t total_rejected_ = 0;
  std::uint64_t foreign_total_ = 0, next_foreign_log_ = 1;
  std::string last_line_;
  time::Nanos last_at_ = 0;
  bool any_ = false;
};

/// Judges one sample's vehicle id and stamp, counting the verdict. Returns true when the
/// sample may be used. Field checks (finite, range) are the caller's, reported via reject().
class InputGate {
 public:
  InputGate(InputMonitor& monitor, std::string vehicle_id)
      : monitor_(monitor), vehicle_id_(std::move(vehicle_id)) {}

  /// `topic` names it in Health. Judges vehicle id, then the stamp with `policy`.
  bool check(const std::string& topic, const std::string& vehicle_id, time::Nanos stamp,
             time::Nanos now, const StampPolicy& policy);
  /// A field check failed: count it and return false.
  bool reject(const std::string& topic, Reject why, time::Nanos now, const std::string& detail);
  void accept(const std::string& topic) { monitor_.accepted(topic); }

  InputMonitor& monitor() { return monitor_; }

 private:
  InputMonitor& monitor_;
  std::string vehicle_id_;
};

}  // namespace tp::safety
