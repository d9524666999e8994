// Fuzzes the mission YAML reader (what tp-station reads from an operator's file or upload).
// A parse may fail only with MissionError; a mission it accepts must pass the form checks, be
// judged by the operator limits without trouble, and come back unchanged through to_yaml
// (mission.hpp promises parse_mission_yaml(to_yaml(m)) == m).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "guidance/mission.hpp"

namespace {

bool same(const tp::guidance::Mission& a, const tp::guidance::Mission& b) {
  if (a.id != b.id || a.description != b.description || a.law != b.law || a.los_k != b.los_k ||
      a.vehicle_length_m != b.vehicle_length_m || a.accept_radius_m != b.accept_radius_m ||
      a.link_loss != b.link_loss || a.link_loss_timeout_s != b.link_loss_timeout_s ||
      a.start.has_value() != b.start.has_value() || a.waypoints.size() != b.waypoints.size()) {
    return false;
  }
  if (a.start && (a.start->x_m != b.start->x_m || a.start->y_m != b.start->y_m ||
                  a.start->yaw_rad != b.start->yaw_rad)) {
    return false;
  }
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    const auto& p = a.waypoints[i];
    const auto& q = b.waypoints[i];
    if (p.x_m != q.x_m || p.y_m != q.y_m || p.speed_m_s != q.speed_m_s) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tp::guidance::Mission m;
  try {
    m = tp::guidance::parse_mission_yaml(text, "fuzz.yaml");
  } catch (const tp::guidance::MissionError&) {
    return 0;
  }
  if (!tp::guidance::mission_problems(m).empty()) std::abort();  // accepted yet malformed
  (void)tp::guidance::mission_problems(m, tp::guidance::MissionLimits{});
  const std::string again = tp::guidance::to_yaml(m);
  try {
    if (!same(m, tp::guidance::parse_mission_yaml(again, "to_yaml"))) std::abort();
  } catch (const tp::guidance::MissionError&) {
    std::abort();  // to_yaml wrote what the reader refuses
  }
  return 0;
}
