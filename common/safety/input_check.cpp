#include "safety/input_check.hpp"

#include <cstdio>
#include <iostream>

namespace tp::safety {

const char* to_string(Reject r) {
  switch (r) {
    case Reject::None:
      return "accepted";
    case Reject::Foreign:
      return "from another vehicle";
    case Reject::Future:
      return "stamped in the future";
    case Reject::Stale:
      return "stale";
    case Reject::NonFinite:
      return "non-finite field";
    case Reject::OutOfRange:
      return "field out of range";
    case Reject::Regressed:
      return "older than the last sample";
  }
  return "?";
}

Reject judge_stamp(time::Nanos now, time::Nanos stamp, const StampPolicy& policy) {
  const double ahead_s = time::to_seconds(stamp - now);
  if (ahead_s > policy.future_tolerance_s) return Reject::Future;
  if (-ahead_s > policy.max_age_s) return Reject::Stale;
  return Reject::None;
}

void InputMonitor::accepted(const std::string& topic) {
  ++accepted_[topic];
}

void InputMonitor::rejected(const std::string& topic, Reject why, time::Nanos now,
                            const std::string& detail) {
  const auto n = ++rejected_[{topic, why}];
  ++total_rejected_;
  if (why == Reject::Foreign) {
    // Another vehicle on a shared bus is not a fault of ours: counted, and logged at 1, 10, 100,
    // ... samples (a bounded log), but not a Health warning.
    if (++foreign_total_ >= next_foreign_log_) {
      std::cerr << "ignored " << foreign_total_
                << " samples of other vehicles so far (newest: " << topic << ", " << detail << ")"
                << std::endl;
      next_foreign_log_ *= 10;
    }
    return;
  }
  last_line_ = "rejected " + topic + ": " + (detail.empty() ? to_string(why) : detail) + " (" +
               std::to_string(n) + " so far)";
  last_at_ = now;
  any_ = true;
}

std::uint64_t InputMonitor::accepted_count(const std::string& topic) const {
  const auto it = accepted_.find(topic);
  return it == accepted_.end() ? 0 : it->second;
}

std::uint64_t InputMonitor::rejected_count(const std::string& topic, Reject why) const {
  const auto it = rejected_.find({topic, why});
  return it == rejected_.end() ? 0 : it->second;
}

std::optional<std::string> InputMonitor::recent(time::Nanos now, double window_s) const {
  if (!any_ || time::to_seconds(now - last_at_) > window_s) return std::nullopt;
  return last_line_;
}

bool InputGate::check(const std::string& topic, const std::string& vehicle_id, time::Nanos stamp,
                      time::Nanos now, const StampPolicy& policy) {
  if (vehicle_id != vehicle_id_) {
    return reject(topic, Reject::Foreign, now, "from vehicle '" + vehicle_id.substr(0, 31) + "'");
  }
  const Reject r = judge_stamp(now, stamp, policy);
  if (r == Reject::Future) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "stamped %.3f s in the future", time::to_seconds(stamp - now));
    return reject(topic, r, now, buf);
  }
  if (r == Reject::Stale) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3f s old on arrival (timeout %.3f s)",
                  time::to_seconds(now - stamp), policy.max_age_s);
    return reject(topic, r, now, buf);
  }
  monitor_.accepted(topic);
  return true;
}

bool InputGate::reject(const std::string& topic, Reject why, time::Nanos now,
                       const std::string& detail) {
  monitor_.rejected(topic, why, now, detail);
  return false;
}

}  // namespace tp::safety
