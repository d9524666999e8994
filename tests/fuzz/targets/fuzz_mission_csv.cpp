// Fuzzes the mission CSV reader. A parse may fail only with MissionError; the unvalidated read
// (what check_feasibility lists problems of) must agree with the validated one.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "guidance/mission.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tp::guidance::Mission raw;
  try {
    raw = tp::guidance::parse_mission_csv(text, "fuzz.csv", "fuzz", /*validate=*/false);
  } catch (const tp::guidance::MissionError&) {
    return 0;  // a syntax error: the validated read must refuse it too
  }
  const bool sound = tp::guidance::mission_problems(raw).empty();
  (void)tp::guidance::mission_problems(raw, tp::guidance::MissionLimits{});
  bool accepted = true;
  try {
    (void)tp::guidance::parse_mission_csv(text, "fuzz.csv", "fuzz");
  } catch (const tp::guidance::MissionError&) {
    accepted = false;
  }
  if (accepted != sound) std::abort();
  return 0;
}
