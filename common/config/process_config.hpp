// tp::config — what each trackpilot process reads from its parameter files, declared once here
// so the DDS services and the in-process simulation (sim/sil) run with the same parameters,
// names, bounds and cross-checks.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/control_presets.hpp"
#include "control/slip_curve.hpp"
#include "control/track_speed_controller.hpp"
#include "drive/command_gate.hpp"
#include "drive/motor_io_step.hpp"
#include "estimation/ekf_params.hpp"
#include "guidance/executor.hpp"
#include "guidance/los.hpp"
#include "guidance/region.hpp"
#include "params/params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::config {

/// Sections of the shared per-host parameter file, one or more per process.
const std::vector<std::string>& known_sections();

/// A path from a parameter file: absolute as it is, relative against `base_dir`.
std::string resolve_path(const std::string& path, const std::string& base_dir);

struct ControlConfig {
  tp::vehicle::VehicleParams vehicle;
  tp::control::ControllerParams controller;
  std::string preset = "trackpilot";
  std::string slip_curve_file = "slip_curve_plant.yaml";
  double rate_hz = 20.0;
  double nav_timeout_s = 0.5;
  double reference_timeout_s = 0.25;  // 5 guidance periods: a dead guidance stops the tracks
  /// Ownership strength of this controller's TrackSpeedCommand writer: motor_io follows the
  /// strongest live controller, so a standby runs beside the primary with a lower value.
  int ownership_strength = 10;

  void declare(tp::params::Registry& r);
  /// Applies the preset (refusing gains also set one by one), loads the slip curve (relative to
  /// base_dir) and checks everything. Throws tp::params::ParamError with the reason.
  void validate(const std::string& base_dir);
  /// The loaded curve (after validate()).
  const tp::control::SlipCurve& curve() const { return *curve_; }

 private:
  tp::control::ControlGains declared_gains_;
  double declared_inertia_ = 0;
  std::string applied_preset_;
  std::optional<tp::control::SlipCurve> curve_;
};

struct GuidanceConfig {
  tp::guidance::GuidanceParams guidance;
  tp::guidance::ExecutorParams executor;
  tp::guidance::OperatingRegion region;  ///< "region." (shared with motor_io and the station)
  tp::guidance::MissionLimits limits;    ///< "mission." (the station checks the same)
  double rate_hz = 20.0;
  double nav_timeout_s = 0.5;
  double command_expiry_s = 2.0;  ///< operator commands older than this are refused [s]
  /// No TrackOdometry for this long while running pauses [s]. A dead motor_io is stopped first by
  /// the drive's own command timeout; this pause is the second line, so it waits out a stall.
  double odometry_timeout_s = 1.0;

  void declare(tp::params::Registry& r);
  void validate() const;
};

struct FusionConfig {
  tp::vehicle::VehicleParams vehicle;
  tp::estimation::EkfParams ekf;
  double rate_hz = 50.0;
  double fix_warn_s = 5.0;
  double sensor_warn_s = 0.5;  ///< warn when the track odometry or the gyro is silent this long
  int valid_after_fixes = 10;  ///< NavState.valid again only after this many fixes in a row

  void declare(tp::params::Registry& r);
  void validate() const;
};

struct MotorIoConfig {
  tp::drive::DriveLimits limits;
  tp::drive::MotorIoRules rules;
  tp::guidance::OperatingRegion region;  ///< "region." (shared with guidance and the station)
  double region_margin_m = 0.3;          ///< the pose beyond region + this stops the tracks [m]
  double region_lookahead_s = 0.5;       ///< ... judged on the pose this far ahead [s]
  double rate_hz = 100.0;
  int loop_priority = 0;  ///< SCHED_FIFO priority of the drive loop thread (0: normal)
  std::string driver = "sim";

  /// The fence motor_io enforces (the region grown by region_margin_m).
  tp::drive::Fence fence() const;

  void declare(tp::params::Registry& r);
  void validate() const;
};

}  // namespace tp::config
