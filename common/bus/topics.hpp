// Topic names and the QoS profile (deploy/dds/*.xml) each topic class uses: one place for both.
#pragma once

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

/// The participant profile services are created from.
inline constexpr const char* kParticipantProfile = "trackpilot";

}  // namespace tp::bus
