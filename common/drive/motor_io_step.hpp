// tp::drive — motor_io's decision rules, DDS-free: when the tracks may move, and the latch.
//
// The vehicle moves only while the operator has asked it to and every link of the chain is
// trusted (../shared/DESIGN.md, "Safety model"). MotorIoStep wraps the CommandGate (limits,
// ramps, staleness) with the arming rule and a latch:
//
//  * Armed needs BOTH the operator and guidance: a fresh operator Arm/Start/Resume command
//    (MissionCommand, issued at most command_expiry_s ago) whose id guidance's PathStatus then
//    reports as accepted in state Armed or Running. A forged RUNNING PathStatus without the
//    operator's command, or an operator command guidance refused, arms nothing.
//  * Every fault stop latches: track commands stale (control killed or stopped), guidance's
//    status stale (guidance killed or stopped), a driver fault, encoder feedback lost, the fused
//    pose outside the operating region + margin, and the start of motor_io itself (a restarted
//    motor_io never moves by itself). While latched the tracks ramp to and hold zero; fresh
//    commands from a restarted controller do not clear it. Only a new operator Arm/Start/Resume
//    accepted by guidance does (PX4/ArduPilot: a failsafe holds until the pilot re-arms).
//  * A normal disarm (guidance left Armed/Running/Paused: completed, aborted, disarmed) is not a
//    fault, but it also needs a new operator command to arm again.
// No clocks inside: the caller passes its clock's seconds.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "drive/command_gate.hpp"
#include "guidance/region.hpp"
#include "params/params.hpp"

namespace tp::drive {

/// Why the tracks are held at zero. Carried on the bus as TrackOdometry.stop_cause
/// (DRIVE_STOP_* in idl/drive.idl: same values). Retired values are never reused.
enum class StopCause : std::uint8_t {
  None = 0,          ///< not stopped by a fault (may still be disarmed)
  Startup = 1,       ///< motor_io (re)started: waiting for the operator
  CommandStale = 2,  ///< no fresh track-speed command (controller dead, stopped or starved)
  StatusStale = 3,   ///< no fresh mission status (guidance dead or stopped)
  DriverFault = 4,   ///< the drive reported a fault
  FeedbackLost = 5,  ///< no encoder feedback from the drive
  Geofence = 6,      ///< the fused pose is outside the operating region + margin
  NavInvalid = 7,    ///< no valid, fresh navigation for the geofence check while moving
};
const char* to_string(StopCause c);

/// What guidance reports (PathStatus), as motor_io needs it.
enum class MissionPhase { Other, Armed, Running, Paused };

struct MotorIoRules {
  double status_timeout_s = 1.0;    ///< guidance's PathStatus older than this: StatusStale [s]
  double feedback_timeout_s = 0.5;  ///< no drive feedback for this long while armed [s]
  double command_expiry_s = 2.0;    ///< an operator command older than this arms nothing [s]
  double nav_timeout_s = 0.5;       ///< pose for the geofence older than this: NavInvalid [s]

  void declare(tp::params::Registry& r, const std::string& prefix = "motor_io.");
  void validate() const;
};

/// The operating region as motor_io enforces it: the region grown by margin_m [m, world frame].
struct Fence {
  bool enabled = false;
  tp::guidance::OperatingRegion region;
  double margin_m = 0.2;
  /// The stop is judged on the pose this far ahead at the present speed [s], so the tracks are
  /// stopped before the vehicle, not its estimate, reaches region + margin (stop ramp, loop and
  /// navigation latency).
  double lookahead_s = 0.5;
  /// Non-finite coordinates are outside (OperatingRegion::contains).
  bool inside(double x_m, double y_m) const {
    return !enabled || region.contains(x_m, y_m, margin_m);
  }
};

struct MotorIoOutput {
  GateOutput gate;                    ///< what the drivers are told
  bool armed = false;                 ///< armed by operator + guidance and not latched
  bool latched = false;               ///< a fault stop holds until the operator arms again
  StopCause cause = StopCause::None;  ///< the latched cause (None when not latched)
  std::string reason;                 ///< for people: the cause with its figure
};

class MotorIoStep {
 public:
  MotorIoStep(const DriveLimits& limits, const MotorIoRules& rules, const Fence& fence = {});

  /// Guidance's PathStatus stamped `stamp_s` (already judged for vehicle id and stamp).
  void on_status(MissionPhase phase, std::uint32_t last_command_id, bool last_accepted,
                 double stamp_s);
  /// An operator MissionCommand: `arming` for Arm/Start/Resume, issued at `issued_s`.
  void on_operator_command(bool arming, std::uint32_t command_id, double issued_s);
  /// A track-speed command. Returns the gate's verdict (rejected while not armed).
  CommandVerdict on_command(double left_rad_s, double right_rad_s, bool active, double stamp_s);
  /// The fused pose for the geofence (valid: NavState.valid).
  /// `yaw_rad` and `speed_m_s` (forward positive) place the look-ahead pose of the fence.
  void on_pose(double x_m, double y_m, bool valid, double stamp_s, double yaw_rad = 0,
               double speed_m_s = 0);
  /// Drive feedback arrived at `now_s`; `fault` empty when healthy.
  void on_feedback(double now_s, const std::string& fault);

  /// The peers motor_io needs before it arms that have not matched on the bus yet (e.g.
  /// "TrackSpeedCommand writer (control)"; under DDS Security a match follows the key exchange,
  /// and samples sent before it are dropped). While not empty no operator command arms; the
  /// latch reason says so.
  void set_unmatched(std::string what) { unmatched_ = std::move(what); }

  /// Advances to `now_s` by `dt_s` (> 0): the arming rule, the latch, the gate.
  MotorIoOutput step(double now_s, double dt_s);

  /// Clock seconds per wall second (free-running simulation at N x real time): every timeout
  /// and the operator command expiry are that many wall seconds (CommandGate::set_timeout_scale).
  void set_wall_scale(double clock_s_per_wall_s) {
    wall_scale_ = clock_s_per_wall_s >= 1.0 ? clock_s_per_wall_s : 1.0;
    gate_.set_timeout_scale(wall_scale_);
  }
  /// Free-running simulation only: stale track commands stop the tracks at once but latch only
  /// after they have stayed stale this many clock seconds (a scheduling stall of a loaded
  /// machine at N x real time is not a dead controller). 0 on a vehicle: latch at once.
  void set_stale_latch_delay(double clock_s) { stale_latch_delay_s_ = clock_s > 0 ? clock_s : 0; }
  bool latched() const { return latched_; }
  /// Armed by the operator and guidance, not latched: track commands are taken.
  bool armed_for_commands() const { return authorised_; }
  StopCause cause() const { return cause_; }

 private:
  void latch(StopCause c, std::string why);

  CommandGate gate_;
  MotorIoRules rules_;
  Fence fence_;
  // Latch: set from the start.
  bool latched_ = true;
  StopCause cause_ = StopCause::Startup;
  std::string why_ = "motor_io started: waiting for the operator to arm";
  // Guidance's status.
  MissionPhase phase_ = MissionPhase::Other;
  std::uint32_t status_cmd_id_ = 0;
  bool status_accepted_ = false;
  bool has_status_ = false;
  double status_stamp_s_ = 0;
  // The operator's newest arming command.
  std::optional<std::uint32_t> arm_cmd_id_;
  double arm_issued_s_ = 0;
  std::optional<std::uint32_t> consumed_cmd_id_;  ///< the command that armed the last time
  bool authorised_ = false;  ///< armed by operator + guidance since the last disarm or latch
  std::string unmatched_;    ///< set_unmatched()
  // Pose and feedback.
  bool has_pose_ = false, pose_valid_ = false;
  double pose_x_ = 0, pose_y_ = 0, pose_stamp_s_ = 0;
  double ahead_x_ = 0, ahead_y_ = 0;  // the pose fence_.lookahead_s ahead
  bool has_feedback_ = false;
  double feedback_s_ = 0;
  std::string fault_;
  double wall_scale_ = 1.0;
  double stale_latch_delay_s_ = 0.0;
  double stale_since_s_ = -1.0;
};

}  // namespace tp::drive
