// tp::guidance — the mission state machine: what the guidance service runs.
//
//   Idle --load--> Loaded --Arm--> Armed --Start--> Running --(path end)--> Completed
//                    ^  <--Disarm--  |                |  ^
//                    |               |            Pause| |Resume
//                    |               |                v  |
//                    |               +---Abort--> Aborted <--Abort-- Paused
//   Running --nav lost--> Paused (nav_loss_policy "pause") or Failed ("fail")
//   Running --operator link silent for the mission's timeout, policy stop--> Paused
//
// Only Running produces an active reference; every other state gives speed 0 and holds the last
// valid yaw, and the controller is expected to idle the tracks when `active` is false.
// Completed, Aborted and Failed end a run: Arm restarts the same mission from its beginning,
// Disarm returns to Loaded, load replaces the mission. A repeated command that asks for the state
// the machine is already in is accepted as a no-op (commands may be re-sent over a lossy link).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "guidance/los.hpp"
#include "guidance/mission.hpp"
#include "params/params.hpp"

namespace tp::guidance {

enum class State { Idle, Loaded, Armed, Running, Paused, Completed, Aborted, Failed };
enum class Command { Arm, Disarm, Start, Pause, Resume, Abort };

const char* to_string(State s);
const char* to_string(Command c);
/// "arm", "disarm", "start", "pause", "resume", "abort"; nullopt for anything else.
std::optional<Command> parse_command(const std::string& text);

struct ExecutorParams {
  /// What a loss of navigation while Running does. "pause" (default): a fix gap (tags occluded,
  /// a missed acoustic fix) is usually short, so stop where we are and keep the progress; the
  /// operator resumes once navigation is back. "fail": end the run, for unattended use where an
  /// operator must look at the vehicle before anything moves again (re-Arm restarts the path).
  std::string nav_loss_policy = "pause";

  void declare(tp::params::Registry& r, const std::string& prefix = "mission.");
  void validate() const;
};

struct Result {
  bool accepted = false;
  std::string reason;  ///< why it was refused, or what it did ("armed", "already armed")
};

struct StepOutput {
  Reference reference;  ///< speed 0 unless active
  Status status;        ///< progress on the path (the start of the path before the first run)
  State state = State::Idle;
  bool active = false;  ///< true only while Running: the controller should follow `reference`
};

class MissionExecutor {
 public:
  /// Throws tp::params::ParamError on bad parameters.
  MissionExecutor(const GuidanceParams& guidance, const ExecutorParams& params);

  /// Validates and installs a mission (state Loaded). Refused while Running; a refused load
  /// leaves the current mission and state as they were.
  Result load(const Mission& mission);

  /// An operator command. nav_valid: whether the current navigation solution is usable (Start
  /// and Resume need it).
  Result command(Command cmd, bool nav_valid);

  /// One step with the latest navigation solution: position [m] and yaw [rad] in the world
  /// frame, whether it is valid, dt_s [s] since the previous step (> 0) and link_age_s [s], the
  /// time since the last message from the operator station (0 if unknown / always connected).
  /// A non-finite pose counts as invalid navigation. Throws std::invalid_argument on a bad dt_s
  /// or link_age_s.
  StepOutput step(double x_m, double y_m, double yaw_rad, bool nav_valid, double dt_s,
                  double link_age_s = 0.0);

  State state() const { return state_; }
  /// Why the machine is in its current state ("completed", "nav lost", "aborted by operator").
  const std::string& reason() const { return reason_; }
  /// The loaded mission, or nullptr.
  const Mission* mission() const { return mission_ ? &*mission_ : nullptr; }

 private:
  void set_state(State s, std::string why);
  StepOutput idle_output(const Status& status) const;

  GuidanceParams guidance_params_;
  ExecutorParams params_;
  State state_ = State::Idle;
  std::string reason_ = "no mission";
  std::optional<Mission> mission_;
  std::unique_ptr<LosGuidance> guidance_;
  Status last_status_;
  double held_yaw_rad_ = 0;
};

}  // namespace tp::guidance
