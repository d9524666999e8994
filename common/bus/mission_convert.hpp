// Conversions between the mission library's structs and the Mission topic type.
#pragma once

#include "bus/types.hpp"
#include "guidance/mission.hpp"

namespace tp::bus {

/// Library mission -> topic (header not filled: the Writer does that).
msg::Mission to_msg(const tp::guidance::Mission& m);
/// Topic -> library mission, validated; throws tp::guidance::MissionError with the reason
/// (bad enum value, NaN, too few points, ...). Never trusts what another process sent.
tp::guidance::Mission from_msg(const msg::Mission& m);

/// Name of a MS_* mission state, a CMD_* command and a HEALTH_* state.
const char* mission_state_name(std::uint8_t state);
/// PathStatus.stop_cause (STOP_*) as a word: "none", "operator", "nav lost", "link lost", ...
const char* stop_cause_name(std::uint8_t cause);
const char* command_name(std::uint8_t command);
const char* health_name(std::uint8_t state);

}  // namespace tp::bus
