// The one table of trackpilot's topics: name, QoS class, who may write and who may read each,
// and whether it exists only in simulation. The bus's constants (topics.hpp) name the topics; this
// table says who owns them, and the DDS Security permissions (tp-keys), the recorder's topic list
// and the README's topic table are derived from it, so a new topic cannot be forgotten in one of
// them (a unit test checks each against this table).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tp::bus {

/// What a process is on the bus: every secured identity (tp-keys) has one role, and a role's
/// rights are the topics it may write and read below. Several identities may share one role (a
/// standby controller is a second "control").
namespace role {
inline constexpr const char* kPlant = "plant";        // simulation: the vehicle and its sensors
inline constexpr const char* kCamera = "camera";      // simulation: renders camera frames
inline constexpr const char* kVision = "vision";      // AprilTag localisation
inline constexpr const char* kMotorIo = "motor_io";   // the drives and the gyro
inline constexpr const char* kFusion = "fusion";      // odometry + fix fusion
inline constexpr const char* kGuidance = "guidance";  // LOS guidance, mission state
inline constexpr const char* kControl = "control";    // track-speed control
inline constexpr const char* kStation = "station";    // the surface station (operator)
inline constexpr const char* kRecorder = "recorder";  // reads everything, writes its Health
inline constexpr const char* kReplay = "replay";  // writes recorded data into simulation domains
inline constexpr const char* kObserver =
    "observer";  // monitoring tools: reads status, nothing else
}  // namespace role

/// Every role, in a fixed order.
const std::vector<std::string>& all_roles();
bool is_role(std::string_view name);

/// Roles that exist only in simulation: their identities are allowed only on simulation domains.
bool simulation_only_role(std::string_view role);

struct TopicEntry {
  std::string name;                  ///< topic::k*
  std::string qos_class;             ///< qos::k*
  std::vector<std::string> writers;  ///< roles that may publish it
  std::vector<std::string> readers;  ///< roles that may subscribe to it (the recorder reads all)
  bool simulation_only = false;      ///< written only by simulation roles
  /// A command or mission: never replayed, never written by a tool.
  bool command = false;
};

/// All topics, in the order of topics.hpp.
const std::vector<TopicEntry>& topic_table();

/// The entry of `topic_name`, or nullptr.
const TopicEntry* find_topic(std::string_view topic_name);

/// Topics `role` may write / read (exact names).
std::vector<std::string> topics_written_by(std::string_view role);
std::vector<std::string> topics_read_by(std::string_view role);

/// Fast DDS's statistics topics (fastdds/statistics/topic_names.hpp all start with this): every
/// service may publish them (BusOptions::statistics) and monitoring roles read them.
inline constexpr const char* kStatisticsTopicPattern = "_fastdds_statistics_*";

}  // namespace tp::bus
