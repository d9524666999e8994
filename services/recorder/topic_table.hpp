// Every trackpilot topic with its type and the QoS class its writers use, so the recorder
// subscribes (and the replay publishes) with matching QoS: a reliable reader would not match a
// best-effort writer, and a transient-local reader would not match a volatile one.
#pragma once

#include <string>
#include <vector>

namespace tp::recorder {

struct TopicSpec {
  std::string name;       ///< common/bus/topics.hpp topic::k*
  std::string type;       ///< DDS type name ("tp::msg::NavState")
  std::string qos_class;  ///< common/bus/topics.hpp qos::k*
};

/// All topics of common/bus/topics.hpp, in the order of that header.
const std::vector<TopicSpec>& trackpilot_topics();

/// The topics named in `names` (all when empty); throws std::invalid_argument naming an
/// unknown one.
std::vector<TopicSpec> select_topics(const std::vector<std::string>& names);

/// Splits "a,b,,c" into {"a","b","c"}.
std::vector<std::string> split_list(const std::string& text);

}  // namespace tp::recorder
