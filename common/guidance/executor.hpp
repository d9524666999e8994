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

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "guidance/los.hpp"
#include "guidance/mission.hpp"
#include "guidance/region.hpp"
#include "params/params.hpp"

namespace tp::guidance {

enum class State { Idle, Loaded, Armed, Running, Paused, Completed, Aborted, Failed };
enum class Command { Arm, Disarm, Start, Pause, Resume, Abort };
/// Why the machine stopped (PathStatus.stop_cause, STOP_* in idl/mission.idl: same values).
/// The station and web page read this, never the prose of reason().
enum class Cause : std::uint8_t {
  None = 0,
  Operator = 1,     ///< paused, aborted or disarmed by the operator
  NavLost = 2,      ///< navigation invalid or stale while running
  LinkLost = 3,     ///< no operator contact for the mission's link-loss timeout
  Drive = 4,        ///< motor_io latched a fault stop
  Geofence = 5,     ///< held at the operating region's boundary
  Immobilised = 6,  ///< no progress, or slip beyond the limit, for the window
  Completed = 7,    ///< reached the end of the path
  DriveSilent = 8,  ///< no track odometry from motor_io while running
};

const char* to_string(State s);
const char* to_string(Command c);
const char* to_string(Cause c);
/// "arm", "disarm", "start", "pause", "resume", "abort"; nullopt for anything else.
std::optional<Command> parse_command(const std::string& text);

struct ExecutorParams {
  /// What a loss of navigation while Running does. "pause" (default): a fix gap (tags occluded,
  /// a missed acoustic fix) is usually short, so stop where we are and keep the progress; the
  /// operator resumes once navigation is back. "fail": end the run, for unattended use where an
  /// operator must look at the vehicle before anything moves again (re-Arm restarts the path).
  std::string nav_loss_policy = "pause";
  /// Immobilisation (the soil c -50 % case): a running vehicle whose along-track progress over
  /// the last immobile_window_s is below immobile_min_progress of what the commanded speed
  /// would give, or whose mean fused track slip stays above immobile_max_slip for the window,
  /// goes to Failed with cause Immobilised instead of running into a timeout. Opportunity's
  /// drives stopped when measured slip passed 40 % (checked every 5 m of drive); the default
  /// limit is the same 0.4, the window 20 s (2 m of commanded travel at 0.1 m/s).
  double immobile_window_s = 20.0;
  double immobile_min_progress = 0.2;
  double immobile_max_slip = 0.4;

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

/// What the executor hears besides navigation, each step.
struct StepExtras {
  bool drive_stopped = false;  ///< motor_io has latched a fault stop: pause (Cause::Drive)
  bool drive_silent = false;   ///< no fresh odometry from motor_io: pause (Cause::DriveSilent)
  /// Mean |fused track slip| [-] (NavState slip_left/right); NaN when unknown.
  double slip = std::numeric_limits<double>::quiet_NaN();
  /// The operating region: reaching its boundary while running pauses (Cause::Geofence), and
  /// Start/Resume are refused outside it. nullptr: no region.
  const OperatingRegion* region = nullptr;
};

class MissionExecutor {
 public:
  /// Throws tp::params::ParamError on bad parameters.
  MissionExecutor(const GuidanceParams& guidance, const ExecutorParams& params);

  /// Validates and installs a mission (state Loaded). Refused while Running; a refused load
  /// leaves the current mission and state as they were.
  Result load(const Mission& mission);

  /// An operator command. nav_valid: whether the current navigation solution is usable (Start
  /// and Resume need it). `unmatched`: the vehicle's own peers guidance has not matched yet on
  /// the bus (e.g. "GuidanceReference reader (control)"; under DDS Security a match comes after
  /// the key exchange, and samples sent before it are dropped); while not empty Arm, Start and
  /// Resume are refused, naming them.
  Result command(Command cmd, bool nav_valid, const std::string& unmatched = "");

  /// One step with the latest navigation solution: position [m] and yaw [rad] in the world
  /// frame, whether it is valid, dt_s [s] since the previous step (> 0) and link_age_s [s], the
  /// time since the last message from the operator station (0 if unknown / always connected).
  /// A non-finite pose counts as invalid navigation. Throws std::invalid_argument on a bad dt_s
  /// or link_age_s.
  StepOutput step(double x_m, double y_m, double yaw_rad, bool nav_valid, double dt_s,
                  double link_age_s = 0.0, const StepExtras& extras = {});

  State state() const { return state_; }
  /// Why the machine is in its current state ("completed", "nav lost", "aborted by operator").
  const std::string& reason() const { return reason_; }
  /// The typed cause of the current state (None while running or before any stop).
  Cause cause() const { return cause_; }
  /// The loaded mission, or nullptr.
  const Mission* mission() const { return mission_ ? &*mission_ : nullptr; }

 private:
  void set_state(State s, std::string why, Cause cause = Cause::None);
  bool immobilised(double dt_s, double speed_m_s, double along_m, double slip, std::string* why);
  StepOutput idle_output(const Status& status) const;

  GuidanceParams guidance_params_;
  ExecutorParams params_;
  State state_ = State::Idle;
  std::string reason_ = "no mission";
  std::optional<Mission> mission_;
  std::unique_ptr<LosGuidance> guidance_;
  Status last_status_;
  double held_yaw_rad_ = 0;
  Cause cause_ = Cause::None;
  bool outside_region_ = false;  ///< the last pose was outside the region (refuse Start/Resume)
  // Immobilisation window: commanded and achieved travel, time slipping.
  double win_t_s_ = 0, win_expected_m_ = 0, win_along0_m_ = 0, slip_high_s_ = 0;
};

}  // namespace tp::guidance
