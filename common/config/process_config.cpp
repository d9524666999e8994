#include "config/process_config.hpp"

#include <cmath>
#include <filesystem>

namespace tp::config {

using tp::params::require;

const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> s = {"vehicle.",    "soil.",     "motor.",    "hose.",
                                             "sensors.",    "plant.",    "guidance.", "control.",
                                             "fusion.",     "motor_io.", "station.",  "vision.",
                                             "camera_sim.", "region.",   "mission."};
  return s;
}

std::string resolve_path(const std::string& path, const std::string& base_dir) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir.empty() ? "." : base_dir) / path).string();
}

void ControlConfig::declare(tp::params::Registry& r) {
  vehicle.declare(r, "vehicle.");
  controller.declare(r, "control.");
  declared_gains_ = controller.gains;
  declared_inertia_ = controller.model_inertia_kg_m2;
  std::vector<std::string> presets = tp::control::preset_names();
  presets.push_back("custom");
  r.add("control.preset", &preset,
        "gain set: a named preset, or custom (control.k_v_p ... k_psi and model_inertia_kg_m2)",
        presets)
      .add("control.slip_curve_file", &slip_curve_file,
           "net force vs slip curve (YAML or CSV), relative to the config file")
      .add("control.rate_hz", &rate_hz, "Hz", 1, 500, "control loop rate")
      .add("control.nav_timeout_s", &nav_timeout_s, "s", 0.01, 10,
           "navigation older than this stops the tracks")
      .add("control.reference_timeout_s", &reference_timeout_s, "s", 0.01, 10,
           "a guidance reference older than this stops the tracks")
      .add("control.ownership_strength", &ownership_strength, "-", 1, 1000000,
           "command authority: motor_io follows the strongest live controller (a standby "
           "runs with a lower value)");
}

void ControlConfig::validate(const std::string& base_dir) {
  vehicle.validate();
  if (preset != "custom" && applied_preset_ != preset) {
    const auto& g = controller.gains;
    const auto& d = declared_gains_;
    require(g.k_v_p == d.k_v_p && g.k_v_i == d.k_v_i && g.k_psi_d == d.k_psi_d &&
                g.k_psi_p == d.k_psi_p && g.k_psi == d.k_psi &&
                controller.model_inertia_kg_m2 == declared_inertia_,
            "control: gains or model_inertia_kg_m2 are set one by one but control.preset is '" +
                preset + "', which would replace them; set control.preset: custom");
    tp::control::apply_preset(preset, controller);
    applied_preset_ = preset;
  }
  controller.validate();
  const std::string path = resolve_path(slip_curve_file, base_dir);
  try {
    curve_ = tp::control::SlipCurve::load(path);
  } catch (const std::exception& e) {
    throw tp::params::ParamError("control.slip_curve_file: " + std::string(e.what()));
  }
}

void GuidanceConfig::declare(tp::params::Registry& r) {
  guidance.declare(r, "guidance.");
  executor.declare(r, "guidance.mission.");
  region.declare(r, "region.");
  limits.declare(r, "mission.", "");  // its region is region above (copied in validate)
  r.add("guidance.rate_hz", &rate_hz, "Hz", 1, 200, "guidance loop rate")
      .add("guidance.nav_timeout_s", &nav_timeout_s, "s", 0.01, 10,
           "navigation older than this counts as lost")
      .add("guidance.command_expiry_s", &command_expiry_s, "s", 0.1, 30,
           "an operator command issued longer ago than this is refused (a resume clicked during "
           "an outage must not run when the link returns)")
      .add("guidance.odometry_timeout_s", &odometry_timeout_s, "s", 0.05, 10,
           "no track odometry from motor_io for this long while running pauses the mission");
}

void GuidanceConfig::validate() const {
  guidance.validate();
  executor.validate();
  region.validate();
  limits.validate();
}

void FusionConfig::declare(tp::params::Registry& r) {
  vehicle.declare(r, "vehicle.");
  ekf.declare(r, "fusion.");
  r.add("fusion.rate_hz", &rate_hz, "Hz", 1, 1000, "state publication rate")
      .add("fusion.fix_warn_s", &fix_warn_s, "s", 0.1, 3600,
           "warn when no fix was accepted for this long")
      .add("fusion.sensor_warn_s", &sensor_warn_s, "s", 0.05, 60,
           "warn when no track odometry or no gyro sample was accepted for this long of wall "
           "time (without the gyro the yaw rate comes from the tracks, which slip)")
      .add("fusion.valid_after_fixes", &valid_after_fixes, "-", 1, 1000,
           "after navigation was invalid (start, fix outage) it is valid again only after this "
           "many consecutive accepted fixes");
}

void FusionConfig::validate() const {
  vehicle.validate();
  ekf.validate();
}

void MotorIoConfig::declare(tp::params::Registry& r) {
  limits.declare(r, "motor_io.");
  rules.declare(r, "motor_io.");
  region.declare(r, "region.");
  r.add("motor_io.rate_hz", &rate_hz, "Hz", 10, 1000, "drive loop rate")
      .add("motor_io.loop_priority", &loop_priority, "", 0, 99,
           "SCHED_FIFO priority of the drive loop thread, so other processes cannot delay its "
           "ticks (0: normal scheduling; not granted: a standing Health WARN)")
      .add("motor_io.region_lookahead_s", &region_lookahead_s, "s", 0, 10,
           "the geofence stop is judged on the fused pose this far ahead at the present speed "
           "(the tracks stop before the vehicle reaches region + margin)")
      .add("motor_io.region_margin_m", &region_margin_m, "m", 0, 100,
           "the fused pose this far outside the operating region stops and latches the tracks")
      .add("motor_io.driver", &driver, "motor driver backend", {"sim"});
}

tp::drive::Fence MotorIoConfig::fence() const {
  tp::drive::Fence f;
  f.enabled = true;
  f.region = region;
  f.margin_m = region_margin_m;
  f.lookahead_s = region_lookahead_s;
  return f;
}

void MotorIoConfig::validate() const {
  limits.validate();
  rules.validate();
  region.validate();
  require(limits.command_timeout_s >= 2.0 / rate_hz,
          "motor_io: command_timeout_s must cover at least two drive loop periods");
}

}  // namespace tp::config
