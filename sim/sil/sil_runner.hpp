// tp::sil — the whole vehicle stack in one process, no DDS: plant + sensors -> fusion ->
// guidance -> control -> motor I/O gate -> plant, each library stepped at its service's rate,
// with the same parameters the services load. Used by the simulation-in-the-loop tests (the way
// PX4 tests its EKF against a sensor simulator) and by batch tools.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/process_config.hpp"
#include "eval/run_eval.hpp"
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
};

struct SilResult {
  tp::eval::RunSummary summary;
  std::vector<tp::eval::RunSample> samples;
  std::string final_state;    ///< executor state at the end ("completed", ...)
  long gate_stale_steps = 0;  ///< motor I/O steps in the Stale failsafe
};

/// Runs `mission` from its start pose (or the plant's configured start) until it ends.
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
