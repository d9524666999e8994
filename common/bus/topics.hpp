// Topic names and the QoS profile (deploy/dds/*.xml) each topic class uses: one place for both.
#pragma once

#include <string_view>

namespace tp::bus {

namespace topic {
inline constexpr const char* kTrackSpeedCommand = "tp/control/track_speed_command";
inline constexpr const char* kTrackOdometry = "tp/motor_io/track_odometry";
inline constexpr const char* kYawRate = "tp/motor_io/yaw_rate";
inline constexpr const char* kMotorDrive = "tp/hw/motor_drive";
inline constexpr const char* kDriveFeedback = "tp/hw/drive_feedback";
inline constexpr const char* kGyroSample = "tp/hw/gyro";
inline constexpr const char* kPoseFix = "tp/nav/pose_fix";
inline constexpr const char* kNavState = "tp/nav/state";
inline constexpr const char* kMission = "tp/mission/mission";
inline constexpr const char* kMissionCommand = "tp/mission/command";
inline constexpr const char* kGuidanceReference = "tp/guidance/reference";
inline constexpr const char* kPathStatus = "tp/guidance/path_status";
inline constexpr const char* kHealth = "tp/diag/health";
inline constexpr const char* kClock = "tp/sim/clock";
inline constexpr const char* kPlantTruth = "tp/sim/truth";
inline constexpr const char* kCameraFrame = "tp/vision/frame";
inline constexpr const char* kDrawbarPull = "tp/test_rig/drawbar_pull";  // sensors QoS
}  // namespace topic

/// QoS classes. Each names a <data_writer> profile "<class>.writer" and a <data_reader> profile
/// "<class>.reader" in the XML profile file.
namespace qos {
inline constexpr const char* kCommands = "commands";        // reliable, volatile, keep last
inline constexpr const char* kState = "state";              // best effort, keep last
inline constexpr const char* kSensors = "sensors";          // best effort, deeper history
inline constexpr const char* kMission = "mission";          // reliable, transient local
inline constexpr const char* kDiagnostics = "diagnostics";  // reliable, transient local, per key
inline constexpr const char* kClock = "clock";              // best effort, keep last 1
inline constexpr const char* kFrames = "frames";            // best effort, keep last 2 (large)
}  // namespace qos

/// Command authority. The listed topics have one writer in charge at a time: every endpoint on
/// them uses EXCLUSIVE ownership (set by the bus on top of the topic's QoS class, on every reader
/// and writer alike, because a SHARED endpoint does not match an EXCLUSIVE one), so a reader sees
/// only the strongest live writer of each instance. A writer is live while it writes: liveliness
/// is MANUAL_BY_TOPIC, asserted by each sample, with kLease_s. When the owner dies or its loop
/// stalls, its lease runs out, the reader drops it as owner and the next sample of the next
/// strongest writer takes over (a standby controller: README, "Standby controller"). Not
/// AUTOMATIC liveliness: the participant's own thread asserts that, so a controller whose loop
/// hung would keep the tracks.
namespace authority {
/// Lease [s, wall clock] of every writer of an owned topic. The handover after the owner dies
/// takes this plus up to one period of the standby (0.05 s at 20 Hz), and must stay below
/// motor_io's command timeout (motor_io.command_timeout_s), or the gap stops and latches the
/// tracks. 0.15 s: 3 periods of control at 20 Hz (tp-control requires 3 commands a lease, so a
/// healthy primary keeps the tracks between two of its commands).
inline constexpr double kLease_s = 0.15;
/// Strength of writers that set none (replay, tools): below any controller
/// (control.ownership_strength >= 1).
inline constexpr int kDefaultStrength = 0;
inline constexpr bool owned(std::string_view topic_name) {
  return topic_name == topic::kTrackSpeedCommand;
}
}  // namespace authority

/// The participant profile services are created from.
inline constexpr const char* kParticipantProfile = "trackpilot";

}  // namespace tp::bus
