#include "station/readiness.hpp"

#include <msg/mission.h>

namespace tp::station {

std::vector<std::string> missing_vehicle_endpoints(
    const VehicleEndpoints& matched, const std::function<bool(const std::string&)>& heard) {
  std::vector<std::string> out;
  if (matched.command_readers < 2)
    out.push_back("MissionCommand readers " + std::to_string(matched.command_readers) +
                  " of 2 (guidance, motor_io)");
  if (matched.mission_readers < 1) out.push_back("Mission reader (guidance)");
  if (matched.status_writers < 1) out.push_back("PathStatus writer (guidance)");
  if (matched.nav_writers < 1) out.push_back("NavState writer (fusion)");
  if (matched.drive_writers < 1) out.push_back("TrackOdometry writer (motor_io)");
  std::string silent;
  for (const char* s : kVehicleServices)
    if (!heard(s)) silent += std::string(silent.empty() ? "" : ", ") + s;
  if (!silent.empty()) out.push_back("Health of " + silent);
  return out;
}

std::string join_missing(const std::vector<std::string>& missing) {
  std::string line;
  for (const auto& m : missing) line += (line.empty() ? "" : "; ") + m;
  return line;
}

bool needs_ready_vehicle(std::uint8_t command) {
  return command == msg::CMD_ARM || command == msg::CMD_START || command == msg::CMD_RESUME;
}

}  // namespace tp::station
