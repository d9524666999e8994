// tp::sil — the whole vehicle stack in one process, no DDS: plant + sensors -> fusion ->
// guidance -> control -> motor I/O -> plant, each stepped at its service's rate, with the same
// parameters the services load and the same DDS-free cores they call: tp::estimation::
// FusionStep (the EKF, NavValidity and the yaw rate NavState carries), tp::guidance::
// MissionExecutor with the StepExtras guidance gives it (DriveWatch, slip, region) and
// tp::drive::MotorIoStep (arming on the operator's command, latched stops, geofence). An operator
// arms and starts the mission as tp-station does. Used by the simulation-in-the-loop tests (the
// way PX4 tests its EKF against a sensor simulator), by the bench tools and by batch runs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/process_config.hpp"
#include "drive/motor_io_step.hpp"
#include "estimation/fusion_step.hpp"
#include "eval/run_eval.hpp"
#include "guidance/executor.hpp"
#include "guidance/mission.hpp"
#include "sim/model/open_loop.hpp"
#include "sim/model/plant_config.hpp"

namespace tp::sil {

/// Every process's parameters, loaded as the services load them.
struct StackConfig {
  tp::sim::PlantConfig plant;
  tp::config::ControlConfig control;
  tp::config::GuidanceConfig guidance;
  tp::config::FusionConfig fusion;
  tp::config::MotorIoConfig motor_io;

  /// Loads the files (layered) and `sets` ("name=value", each applied to every process that
  /// declares it) and validates. Throws tp::params::ParamError with the reason.
  static StackConfig load(const std::vector<std::string>& files,
                          const std::vector<std::string>& sets = {});
};

struct SilOptions {
  double max_time_s = 0;       ///< 0: 3 x (path length / mean speed) + 60 s
  double start_delay_s = 2;    ///< time for fusion to initialise before Start
  double sample_rate_hz = 20;  ///< RunSample recording rate
  /// A fault to inject: the control process sends no command from this long after Start
  /// [s] (< 0: never) ...
  double control_silent_at_s = -1;
  double control_silent_for_s = 0;  ///< ... for this long [s]
};

struct SilResult {
  tp::eval::RunSummary summary;
  std::vector<tp::eval::RunSample> samples;
  /// Executor state at the end: "completed", "aborted", "failed", "paused" (a stop that only the
  /// operator can resume, and the SIL has none), "timeout" or "never started".
  std::string final_state;
  tp::guidance::Cause stop_cause = tp::guidance::Cause::None;  ///< the executor's at the end
  std::string stop_reason;                                     ///< the executor's at the end
  long gate_stale_steps = 0;  ///< motor I/O steps in the Stale failsafe
  /// The first fault stop motor_io latched after it was armed (None: none), with its reason.
  tp::drive::StopCause drive_stop = tp::drive::StopCause::None;
  std::string drive_stop_reason;
  long commands_refused = 0;  ///< track commands motor_io refused while armed
};

/// The control process of the in-process stack: tp-control's controller (run_mission) or a
/// bench law (tp::bench). Stepped at control.rate_hz.
class StackControl {
 public:
  struct Command {
    bool valid = false;  ///< false: refused; the stack sends an inactive (zero) command
    double left_rad_s = 0, right_rad_s = 0;
  };
  virtual ~StackControl() = default;
  /// Guidance is active and navigation valid: sprocket speeds for `guidance`'s reference and
  /// `nav` (as fusion publishes it), dt_s [s] since the previous step.
  virtual Command update(const tp::guidance::StepOutput& guidance,
                         const tp::estimation::NavSolution& nav, double dt_s) = 0;
  /// Called whenever no command is active (guidance idle, navigation invalid, refused).
  virtual void reset() = 0;
};

/// Runs `mission` with `control` from its start pose (or the plant's configured start) until it
/// ends. Throws std::invalid_argument when the mission is refused, std::runtime_error when the
/// operator's Start is.
SilResult run_stack(const StackConfig& cfg, const tp::guidance::Mission& mission,
                    StackControl& control, const SilOptions& opt = {});

/// run_stack with tp-control's controller (tp::control::TrackSpeedController).
SilResult run_mission(const StackConfig& cfg, const tp::guidance::Mission& mission,
                      const SilOptions& opt = {});

/// One truth sample of an open-loop run.
struct TruthSample {
  double t_s, x_m, y_m, yaw_rad, speed_m_s, slip_left, slip_right;
};

/// Drives the plant with a sprocket-speed schedule (no feedback) from (x, y, yaw).
std::vector<TruthSample> run_open_loop(const StackConfig& cfg,
                                       const tp::sim::OpenLoopSchedule& schedule, double x_m,
                                       double y_m, double yaw_rad, double sample_rate_hz = 20);

}  // namespace tp::sil
