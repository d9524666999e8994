#include "config/process_config.hpp"

#include <cmath>
#include <filesystem>

namespace tp::config {

using tp::params::require;

const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> s = {
      "vehicle.", "soil.",   "motor.",    "hose.",    "sensors.", "plant.",     "guidance.",
      "control.", "fusion.", "motor_io.", "station.", "vision.",  "camera_sim."};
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
           "a guidance reference older than this stops the tracks");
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
  r.add("guidance.rate_hz", &rate_hz, "Hz", 1, 200, "guidance loop rate")
      .add("guidance.nav_timeout_s", &nav_timeout_s, "s", 0.01, 10,
           "navigation older than this counts as lost");
}

void GuidanceConfig::validate() const {
  guidance.validate();
  executor.validate();
}

void FusionConfig::declare(tp::params::Registry& r) {
  vehicle.declare(r, "vehicle.");
  ekf.declare(r, "fusion.");
  r.add("fusion.rate_hz", &rate_hz, "Hz", 1, 1000, "state publication rate")
      .add("fusion.fix_warn_s", &fix_warn_s, "s", 0.1, 3600,
           "warn when no fix was accepted for this long");
}

void FusionConfig::validate() const {
  vehicle.validate();
  ekf.validate();
}

void MotorIoConfig::declare(tp::params::Registry& r) {
  limits.declare(r, "motor_io.");
  r.add("motor_io.rate_hz", &rate_hz, "Hz", 10, 1000, "drive loop rate")
      .add("motor_io.status_timeout_s", &status_timeout_s, "s", 0.1, 10,
           "guidance status older than this disarms the tracks")
      .add("motor_io.feedback_timeout_s", &feedback_timeout_s, "s", 0.05, 10,
           "no driver feedback for this long is a fault")
      .add("motor_io.driver", &driver, "motor driver backend", {"sim"});
}

void MotorIoConfig::validate() const {
  limits.validate();
  require(limits.command_timeout_s >= 2.0 / rate_hz,
          "motor_io: command_timeout_s must cover at least two drive loop periods");
}

}  // namespace tp::config
