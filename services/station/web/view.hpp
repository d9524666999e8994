// What the station's web page is shown (GET /api/state), and the checks a sample from the bus
// passes before it is shown. The web server (station/web.cpp) keeps the state; an HTTP worker
// copies it into a Snapshot under the server's lock and builds the JSON from the copy, without
// the lock. Every string from the bus goes through text(); every number through num().
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bus/types.hpp"
#include "guidance/mission.hpp"
#include "station/web.hpp"
#include "time/clock.hpp"

namespace tp::station::web {

using Steady = std::chrono::steady_clock;
using MissionPtr = std::shared_ptr<const tp::guidance::Mission>;

/// Bytes kept of a string from the bus.
inline constexpr std::size_t kText = 256;

/// A string from the bus, safe for JSON and people (sanitize_text, at most kText bytes).
std::string text(const std::string& s);
/// A JSON number, or null when not finite (JSON has no NaN).
nlohmann::json num(double v);
/// Desired heading minus the navigation heading [rad], wrapped to (-pi, pi]; NaN when guidance
/// does not steer.
double heading_error(const std::optional<msg::GuidanceReference>& ref,
                     const std::optional<msg::NavState>& nav);

/// A decimated, bounded trail of world (x, y) points [m].
class Trail {
 public:
  /// A point at bus time `t` [ns]; kept when far enough from the last one or after
  /// p.trail_period_s; the oldest dropped beyond p.trail_points.
  void add(double x_m, double y_m, time::Nanos t, const WebParams& p);
  void clear() { pts_.clear(); }
  std::vector<std::array<double, 2>> copy() const { return {pts_.begin(), pts_.end()}; }

 private:
  std::deque<std::array<double, 2>> pts_;
  time::Nanos last_t_ = 0;
};

struct HealthSeen {
  msg::Health h;
  Steady::time_point wall;
};

/// The samples of one topic the server refused.
struct Rejects {
  std::uint64_t count = 0;          ///< failed a check
  std::uint64_t other_vehicle = 0;  ///< another vehicle's (not this station's)
  std::string reason;               ///< of the last one that failed a check
};

/// What /api/state shows, copied under the server's lock (copies of small samples and bounded
/// lists, pointer copies of missions).
struct Snapshot {
  std::string vehicle_id;
  int domain = 0;
  Steady::time_point wall;
  time::Nanos now = -1;
  std::optional<msg::NavState> nav;
  Steady::time_point nav_wall;
  std::optional<msg::PlantTruth> truth;
  Steady::time_point truth_wall;
  std::optional<msg::GuidanceReference> ref;
  std::optional<msg::PathStatus> status;
  Steady::time_point status_wall;
  std::vector<std::pair<std::string, HealthSeen>> health;
  MissionPtr mission;
  std::string mission_source;  ///< "bus" or "file"
  std::vector<std::array<double, 2>> trail, truth_trail;
  std::vector<std::array<double, 3>> errors;  ///< bus time [s], cross-track [m], heading [rad]
  std::map<std::string, Rejects> rejected;    ///< by topic name
  std::map<std::string, std::uint64_t> refused_requests;  ///< by refusal reason
  nlohmann::json last_answer, answers;
  bool can_upload = false;
  std::int64_t utc_s = 0;  ///< wall clock [s since 1970, UTC]: certificates end in UTC
};

/// DDS Security as the services' Health reports it (README, "DDS Security"): the services that
/// run without it, and those whose certificate ends within `warn_days` of `utc_s`.
struct SecurityView {
  struct Expiring {
    std::string service, identity;
    double days_left;  ///< negative: expired
  };
  std::vector<std::string> insecure;
  std::vector<Expiring> expiring;  ///< soonest first
};
SecurityView security_view(const std::vector<std::pair<std::string, HealthSeen>>& health,
                           std::int64_t utc_s, double warn_days = 30.0);

/// The body of GET /api/state.
nlohmann::json state_json(const Snapshot& s, const WebParams& wp, double link_timeout_s);

// The checks of every topic the page reads: "" when the sample may be shown, else the reason
// it is rejected (the first failed field). `now` [ns]: the station's clock; a stamp more than
// `future_s` ahead of it is rejected.
std::string check(const msg::NavState& n, time::Nanos now, double future_s);
std::string check(const msg::PlantTruth& t, time::Nanos now, double future_s);
std::string check(const msg::GuidanceReference& r, time::Nanos now, double future_s);
std::string check(const msg::PathStatus& s, time::Nanos now, double future_s);
std::string check(const msg::Health& h, time::Nanos now, double future_s);
std::string check(const msg::Mission& m, time::Nanos now, double future_s);

}  // namespace tp::station::web
