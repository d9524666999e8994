#include "sim/sil/sil_runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "control/track_speed_controller.hpp"
#include "sim/model/plant.hpp"

namespace tp::sil {
namespace {

using tp::time::Nanos;

template <class Config>
void load_one(Config& c, const std::vector<std::string>& files,
              const std::vector<std::string>& sets, std::vector<bool>& used) {
  tp::params::Registry r;
  c.declare(r);
  tp::params::load_config_files(r, files, tp::config::known_sections());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto name = sets[i].substr(0, sets[i].find('='));
    if (r.has(name)) {
      r.set_assignment(sets[i]);
      used[i] = true;
    }
  }
}

/// Calls due(t) every `period` of simulated time.
struct Every {
  Nanos period, next = 0;
  bool due(Nanos t) {
    if (t < next) return false;
    next += period;
    return true;
  }
};

Nanos period_of(double rate_hz) {
  return tp::time::from_seconds(1.0 / rate_hz);
}

}  // namespace

StackConfig StackConfig::load(const std::vector<std::string>& files,
                              const std::vector<std::string>& sets) {
  StackConfig c;
  std::vector<bool> used(sets.size(), false);
  load_one(c.plant, files, sets, used);
  load_one(c.control, files, sets, used);
  load_one(c.guidance, files, sets, used);
  load_one(c.fusion, files, sets, used);
  load_one(c.motor_io, files, sets, used);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (!used[i]) throw tp::params::ParamError(sets[i] + ": unknown parameter");
  }
  const std::string base =
      files.empty() ? "." : std::filesystem::path(files.back()).parent_path().string();
  c.plant.validate();
  c.control.validate(base);
  c.guidance.validate();
  c.fusion.validate();
  c.motor_io.validate();
  return c;
}

namespace {

/// tp-control's controller: the same inputs from the same NavState fields.
class ControllerControl : public StackControl {
 public:
  explicit ControllerControl(const StackConfig& cfg)
      : ctrl_(cfg.control.controller, cfg.control.vehicle, cfg.control.curve()) {}
  Command update(const tp::guidance::StepOutput& g, const tp::estimation::NavSolution& nav,
                 double dt_s) override {
    tp::control::ControlInputs in;
    in.v_d_m_s = g.reference.speed_m_s;
    in.psi_d_rad = g.reference.heading_rad;
    in.psi_rate_d_rad_s = g.reference.heading_rate_rad_s;
    in.v_m_s = nav.estimate.speed_m_s;
    in.psi_rad = nav.estimate.yaw_rad;
    in.yaw_rate_rad_s = nav.yaw_rate_rad_s;
    const auto c = ctrl_.update(in, dt_s);
    return {c.valid, c.left_rad_s, c.right_rad_s};
  }
  void reset() override { ctrl_.reset(); }

 private:
  tp::control::TrackSpeedController ctrl_;
};

}  // namespace

SilResult run_mission(const StackConfig& cfg, const tp::guidance::Mission& mission,
                      const SilOptions& opt) {
  ControllerControl control(cfg);
  return run_stack(cfg, mission, control, opt);
}

std::vector<TruthSample> run_open_loop(const StackConfig& cfg,
                                       const tp::sim::OpenLoopSchedule& schedule, double x_m,
                                       double y_m, double yaw_rad, double sample_rate_hz) {
  tp::sim::Plant plant(cfg.plant.plant);
  plant.reset(x_m, y_m, yaw_rad);
  const double dt = 1.0 / cfg.plant.rate_hz;
  Every record{period_of(sample_rate_hz)};
  std::vector<TruthSample> out;
  Nanos t = 0;
  while (tp::time::to_seconds(t) <= schedule.end_time_s()) {
    const auto d = schedule.at(tp::time::to_seconds(t));
    plant.set_drive(d.left_rad_s, d.right_rad_s, true);
    plant.step(dt);
    t += period_of(cfg.plant.rate_hz);
    if (record.due(t)) {
      const auto& s = plant.state();
      out.push_back(
          {tp::time::to_seconds(t), s.x_m, s.y_m, s.yaw_rad, s.vx_m_s, s.slip_left, s.slip_right});
    }
  }
  return out;
}

}  // namespace tp::sil
