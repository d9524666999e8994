#include "recorder/topic_table.hpp"

#include <sstream>
#include <stdexcept>

#include "bus/topics.hpp"
#include "recorder/codec.hpp"

namespace tp::recorder {

const std::vector<TopicSpec>& trackpilot_topics() {
  namespace t = tp::bus::topic;
  namespace q = tp::bus::qos;
  static const std::vector<TopicSpec> all = {
      {t::kTrackSpeedCommand, type_name_of<msg::TrackSpeedCommand>(), q::kCommands},
      {t::kTrackOdometry, type_name_of<msg::TrackOdometry>(), q::kSensors},
      {t::kYawRate, type_name_of<msg::YawRate>(), q::kSensors},
      {t::kMotorDrive, type_name_of<msg::MotorDrive>(), q::kCommands},
      {t::kDriveFeedback, type_name_of<msg::DriveFeedback>(), q::kSensors},
      {t::kGyroSample, type_name_of<msg::GyroSample>(), q::kSensors},
      {t::kPoseFix, type_name_of<msg::PoseFix>(), q::kSensors},
      {t::kNavState, type_name_of<msg::NavState>(), q::kState},
      {t::kMission, type_name_of<msg::Mission>(), q::kMission},
      {t::kMissionCommand, type_name_of<msg::MissionCommand>(), q::kCommands},
      {t::kGuidanceReference, type_name_of<msg::GuidanceReference>(), q::kState},
      {t::kPathStatus, type_name_of<msg::PathStatus>(), q::kState},
      {t::kHealth, type_name_of<msg::Health>(), q::kDiagnostics},
      {t::kClock, type_name_of<msg::Clock>(), q::kClock},
      {t::kPlantTruth, type_name_of<msg::PlantTruth>(), q::kState},
      {t::kCameraFrame, type_name_of<msg::CameraFrame>(), q::kFrames},
      {t::kDrawbarPull, type_name_of<msg::DrawbarPull>(), q::kSensors},
  };
  return all;
}

std::vector<TopicSpec> select_topics(const std::vector<std::string>& names) {
  if (names.empty()) return trackpilot_topics();
  std::vector<TopicSpec> out;
  for (const auto& n : names) {
    bool found = false;
    for (const auto& t : trackpilot_topics()) {
      if (t.name == n) {
        out.push_back(t);
        found = true;
      }
    }
    if (!found) {
      std::string known;
      for (const auto& t : trackpilot_topics()) known += (known.empty() ? "" : ", ") + t.name;
      throw std::invalid_argument("unknown topic '" + n + "' (known: " + known + ")");
    }
  }
  return out;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace tp::recorder
