#include "bus/topic_table.hpp"

#include <algorithm>

#include "bus/topics.hpp"

namespace tp::bus {

namespace {

namespace t = topic;
namespace q = qos;
namespace r = role;

// Roles that read what every service reads: the clock (simulation time) is read by everyone.
std::vector<std::string> everyone() {
  return all_roles();
}

}  // namespace

const std::vector<std::string>& all_roles() {
  static const std::vector<std::string> roles = {
      r::kPlant,   r::kCamera,  r::kVision,   r::kMotorIo, r::kFusion,   r::kGuidance,
      r::kControl, r::kStation, r::kRecorder, r::kReplay,  r::kObserver,
  };
  return roles;
}

bool is_role(std::string_view name) {
  const auto& roles = all_roles();
  return std::find(roles.begin(), roles.end(), name) != roles.end();
}

bool simulation_only_role(std::string_view role_name) {
  return role_name == r::kPlant || role_name == r::kCamera || role_name == r::kReplay;
}

const std::vector<TopicEntry>& topic_table() {
  // Readers list the services that subscribe (the recorder is added to every topic below);
  // "simulation_only": the topic links the simulated plant or camera to the vehicle services (the
  // sim motor driver, the plant's sensors and truth, the clock), so a vehicle on a production
  // domain neither writes nor reads it.
  static const std::vector<TopicEntry> table = [] {
    std::vector<TopicEntry> v = {
        {t::kTrackSpeedCommand, q::kCommands, {r::kControl}, {r::kMotorIo}, false, true},
        {t::kTrackOdometry,
         q::kSensors,
         {r::kMotorIo},
         {r::kFusion, r::kGuidance, r::kStation, r::kObserver},
         false,
         false},
        {t::kYawRate, q::kSensors, {r::kMotorIo}, {r::kFusion}, false, false},
        {t::kMotorDrive, q::kCommands, {r::kMotorIo}, {r::kPlant}, true, true},
        {t::kDriveFeedback, q::kSensors, {r::kPlant}, {r::kMotorIo}, true, false},
        {t::kGyroSample, q::kSensors, {r::kPlant}, {r::kMotorIo}, true, false},
        {t::kPoseFix,
         q::kSensors,
         {r::kVision, r::kPlant},
         {r::kFusion, r::kStation},
         false,
         false},
        {t::kNavState,
         q::kState,
         {r::kFusion},
         {r::kGuidance, r::kControl, r::kMotorIo, r::kStation, r::kObserver},
         false,
         false},
        {t::kMission,
         q::kMission,
         {r::kStation},
         {r::kGuidance, r::kStation, r::kObserver},
         false,
         true},
        {t::kMissionCommand, q::kCommands, {r::kStation}, {r::kGuidance, r::kMotorIo}, false, true},
        {t::kGuidanceReference,
         q::kState,
         {r::kGuidance},
         {r::kControl, r::kStation, r::kObserver},
         false,
         false},
        {t::kPathStatus,
         q::kState,
         {r::kGuidance},
         {r::kControl, r::kMotorIo, r::kStation, r::kObserver},
         false,
         false},
        {t::kHealth,
         q::kDiagnostics,
         // The recorder's own Health: the only thing it writes.
         {r::kPlant, r::kCamera, r::kVision, r::kMotorIo, r::kFusion, r::kGuidance, r::kControl,
          r::kRecorder},
         {r::kStation, r::kObserver},
         false,
         false},
        {t::kClock, q::kClock, {r::kPlant}, everyone(), true, false},
        {t::kPlantTruth,
         q::kState,
         {r::kPlant},
         {r::kCamera, r::kStation, r::kObserver},
         true,
         false},
        {t::kCameraFrame, q::kFrames, {r::kCamera}, {r::kVision}, true, false},
        {t::kDrawbarPull, q::kSensors, {r::kPlant}, {}, true, false},
    };
    for (auto& e : v) {
      // The recorder reads every topic; the replay writes every topic that is not a command or
      // a mission (tp-replay refuses those too), and only on simulation domains (its role).
      if (std::find(e.readers.begin(), e.readers.end(), r::kRecorder) == e.readers.end())
        e.readers.push_back(r::kRecorder);
      if (!e.command) e.writers.push_back(r::kReplay);
    }
    return v;
  }();
  return table;
}

const TopicEntry* find_topic(std::string_view topic_name) {
  for (const auto& e : topic_table())
    if (e.name == topic_name) return &e;
  return nullptr;
}

namespace {
std::vector<std::string> topics_where(std::string_view role_name,
                                      std::vector<std::string> TopicEntry::*list) {
  std::vector<std::string> out;
  for (const auto& e : topic_table()) {
    const auto& roles = e.*list;
    if (std::find(roles.begin(), roles.end(), role_name) != roles.end()) out.push_back(e.name);
  }
  return out;
}
}  // namespace

std::vector<std::string> topics_written_by(std::string_view role_name) {
  return topics_where(role_name, &TopicEntry::writers);
}

std::vector<std::string> topics_read_by(std::string_view role_name) {
  return topics_where(role_name, &TopicEntry::readers);
}

}  // namespace tp::bus
