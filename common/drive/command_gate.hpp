// tp::drive — the command gate of motor_io: the last check between the controller and the motors.
//
// It holds the newest accepted track-speed command and turns it into what the drivers are told
// each step: speeds clamped to max_speed_rad_s, changes limited to max_accel_rad_s2, and a ramp
// to zero at stop_decel_rad_s2 when the gate is disarmed or the command has gone stale (older than
// command_timeout_s on the bus clock). Both clamping and ramping scale the two tracks together,
// so the ratio of their speeds — the turn radius — is kept while a change is limited.
//
// Arming clears the held command: after set_armed(true) the motors stay at zero (Idle) until a
// command arrives that was accepted while armed. Commands received while disarmed are rejected.
// No clocks inside: the caller passes bus-clock seconds.
#pragma once

#include <string>

#include "params/params.hpp"

namespace tp::drive {

struct DriveLimits {
  double max_speed_rad_s = 10.0;   ///< |sprocket speed| limit [rad/s]
  double max_accel_rad_s2 = 20.0;  ///< sprocket acceleration limit in normal running [rad/s^2]
  /// A command older than this is stale [s]: 5 periods of a 20 Hz controller, so with the stop
  /// ramp the tracks are commanded to 0 within 0.5 s of a dead controller's last set-point.
  double command_timeout_s = 0.25;
  /// Deceleration of a failsafe/disarm stop [rad/s^2]: 2 rad/s (0.1 m/s) to 0 in 0.1 s.
  double stop_decel_rad_s2 = 20.0;

  void declare(tp::params::Registry& r, const std::string& prefix = "drive.");
  /// Throws tp::params::ParamError naming a non-positive or non-finite limit.
  void validate() const;
};

enum class GateState {
  Disarmed,  ///< disarmed and stopped; drivers disabled
  Idle,      ///< armed, no command yet; holding zero
  Active,    ///< following a fresh command
  Stale,     ///< armed, the last command timed out; ramping to / holding zero
  Stopping,  ///< disarmed, still ramping down to zero
};

const char* to_string(GateState s);

struct CommandVerdict {
  bool accepted = false;
  std::string reason;  ///< why it was rejected ("" when accepted)
};

struct GateOutput {
  double left_rad_s = 0.0;   ///< left sprocket speed to command [rad/s]
  double right_rad_s = 0.0;  ///< right sprocket speed to command [rad/s]
  bool enable = false;       ///< drivers powered (false only when Disarmed)
  GateState state = GateState::Disarmed;
  std::string reason;  ///< what is limiting or stopping the output ("" when following freely)
};

class CommandGate {
 public:
  /// Validates `limits` (throws tp::params::ParamError).
  explicit CommandGate(const DriveLimits& limits);

  /// Arms or disarms. Arming clears any held command; disarming starts a ramp to zero.
  void set_armed(bool armed);
  bool armed() const { return armed_; }

  /// Offers a command: sprocket speeds [rad/s] stamped `stamp_s` [s, bus clock]. Rejected when
  /// disarmed, when any value is not finite, when the stamp is older than the last accepted
  /// command's or than the latest step's now_s at arming, or when it is more than
  /// command_timeout_s ahead of the latest step's now_s (a stamp from the future would otherwise
  /// keep the command fresh with no messages arriving).
  CommandVerdict on_command(double left_rad_s, double right_rad_s, double stamp_s);

  /// Advances the output to bus time `now_s` [s] by `dt_s` [s] (> 0). On a non-finite time or a
  /// negative dt the output is held and the reason says so.
  GateOutput step(double now_s, double dt_s);

  /// Clock seconds per wall second (>= 1): in free-running simulation at N x real time the
  /// processes' views of bus time differ by their wall delays x N, so the command timeout is
  /// command_timeout_s of wall time, N x as many bus seconds (a lock-step simulation would
  /// make the spread zero). 1 on a vehicle.
  void set_timeout_scale(double clock_s_per_wall_s) {
    timeout_scale_ = clock_s_per_wall_s >= 1.0 ? clock_s_per_wall_s : 1.0;
  }

  /// The last output of step() (zero and Disarmed before the first).
  const GateOutput& last_output() const { return out_; }

 private:
  void ramp_towards(double left_rad_s, double right_rad_s, double max_change_rad_s);

  DriveLimits limits_;
  bool armed_ = false;
  bool has_command_ = false;
  double cmd_left_rad_s_ = 0.0;
  double cmd_right_rad_s_ = 0.0;
  double cmd_stamp_s_ = 0.0;
  bool has_stamp_ = false;
  double arm_now_s_ = 0.0;
  bool has_arm_now_ = false;
  bool has_now_ = false;
  double last_now_s_ = 0.0;
  GateOutput out_;
  double timeout_scale_ = 1.0;
};

}  // namespace tp::drive
