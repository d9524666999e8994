// What the station waits for before it sends an operator command that can set the vehicle
// moving (arm, start, resume): every vehicle endpoint the mission needs matched, and Health
// heard from each vehicle service. Samples sent before DDS has matched a pair (or, secured,
// before its key exchange) are lost, so a command sent earlier could arm one service and not
// another. DDS-free, shared by the text station and the web server, unit-tested in
// tests/unit/station_web.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tp::station {

/// Matched counts of the station's own endpoints towards the vehicle.
struct VehicleEndpoints {
  int command_readers = 0;  ///< MissionCommand readers (guidance and motor_io)
  int mission_readers = 0;  ///< Mission readers (guidance)
  int status_writers = 0;   ///< PathStatus writers (guidance)
  int nav_writers = 0;      ///< NavState writers (fusion)
  int drive_writers = 0;    ///< TrackOdometry writers (motor_io)
};

/// The vehicle services whose Health the station must have heard.
inline constexpr const char* kVehicleServices[] = {"motor_io", "fusion", "guidance", "control"};

/// What is still missing, one phrase each ("Mission reader (guidance)", "Health of fusion"); empty
/// when the vehicle is ready for a motion command. `heard(service)`: Health of it has arrived.
std::vector<std::string> missing_vehicle_endpoints(
    const VehicleEndpoints& matched, const std::function<bool(const std::string&)>& heard);

/// The missing phrases joined with "; ".
std::string join_missing(const std::vector<std::string>& missing);

/// Arm, start and resume: the commands that may set the vehicle moving, and wait for readiness.
/// Stop, pause, abort and disarm never wait.
bool needs_ready_vehicle(std::uint8_t command);

/// When a readiness wait should give up on its participant (station.rejoin_after_s): the
/// missing list has not changed for `after_s` of wall time. A list that is still shrinking (or
/// growing: a service restarted) is discovery at work, not a stuck pair.
class StalledWait {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StalledWait(double after_s, Clock::time_point now) : after_s_(after_s), changed_(now) {}
  /// This look's missing list; true when it is new (print it).
  bool saw(const std::string& missing, Clock::time_point now) {
    if (missing == last_) return false;
    last_ = missing;
    changed_ = now;
    return true;
  }
  /// Unchanged for after_s (never when after_s is 0).
  bool stalled(Clock::time_point now) const {
    return after_s_ > 0 && now - changed_ >= std::chrono::duration<double>(after_s_);
  }

 private:
  double after_s_;
  Clock::time_point changed_;
  std::string last_;
};

}  // namespace tp::station
