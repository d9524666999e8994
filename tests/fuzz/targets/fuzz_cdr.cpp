// Fuzzes the CDR decoding of every topic type: the first byte picks the type (topic_types.hpp),
// the rest is a serialized payload as DDS delivers it (encapsulation header, then CDR), decoded
// with the generated type support and eprosima::fastcdr the way the bus and the recorder do.
// A payload may only be refused (an exception, or false); one that decodes must re-encode to
// bytes that decode to the same bytes again, and must go through what the services do with
// it cheaply: the CSV export's cells, the Mission topic's conversion and validation
// (bus::from_msg, which guidance runs on every Mission), the state and cause names.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

#include "bus/mission_convert.hpp"
#include "guidance/mission.hpp"
#include "recorder/csv_fields.hpp"
#include "topic_types.hpp"

namespace {

template <class T>
void check(const std::vector<std::uint8_t>& payload) {
  static tp::recorder::Codec<T> codec;
  T sample;
  try {
    codec.decode(payload, sample);
  } catch (const tp::recorder::BagError&) {
    return;  // refused: fine
  }
  std::vector<std::uint8_t> once, twice;
  codec.encode(sample, once);
  T back;
  codec.decode(once, back);  // must not throw: we wrote it
  codec.encode(back, twice);
  if (once != twice) std::abort();

  static tp::recorder::CsvTable table(tp::recorder::type_name_of<T>());
  if (table.cells(payload).size() != table.columns().size()) std::abort();

  if constexpr (std::is_same_v<T, tp::msg::Mission>) {
    try {
      const auto m = tp::bus::from_msg(sample);
      if (!tp::guidance::mission_problems(m).empty()) std::abort();  // accepted yet malformed
      (void)tp::guidance::mission_problems(m, tp::guidance::MissionLimits{});
    } catch (const tp::guidance::MissionError&) {
    }
  } else if constexpr (std::is_same_v<T, tp::msg::PathStatus>) {
    (void)tp::bus::mission_state_name(sample.state());
    (void)tp::bus::stop_cause_name(sample.stop_cause());
  } else if constexpr (std::is_same_v<T, tp::msg::MissionCommand>) {
    (void)tp::bus::command_name(sample.command());
  } else if constexpr (std::is_same_v<T, tp::msg::Health>) {
    (void)tp::bus::health_name(sample.state());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::vector<std::uint8_t> payload(data + 1, data + size);
  tp::fuzz::with_type_at(data[0] % tp::fuzz::kTopicTypes, [&](auto* type) {
    check<std::remove_pointer_t<decltype(type)>>(payload);
  });
  return 0;
}
