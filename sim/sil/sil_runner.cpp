#include "sim/sil/sil_runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "control/track_speed_controller.hpp"
#include "drive/command_gate.hpp"
#include "estimation/track_ekf.hpp"
#include "guidance/executor.hpp"
#include "guidance/path.hpp"
#include "sim/model/plant.hpp"
#include "sim/model/sensors.hpp"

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

SilResult run_mission(const StackConfig& cfg, const tp::guidance::Mission& mission,
                      const SilOptions& opt) {
  tp::sim::Plant plant(cfg.plant.plant);
  tp::sim::SensorModel sensors(cfg.plant.sensors);
  tp::estimation::TrackEkf ekf(cfg.fusion.vehicle, cfg.fusion.ekf);
  tp::guidance::MissionExecutor exec(cfg.guidance.guidance, cfg.guidance.executor);
  tp::control::TrackSpeedController ctrl(cfg.control.controller, cfg.control.vehicle,
                                         cfg.control.curve());
  tp::drive::CommandGate gate(cfg.motor_io.limits);

  const auto start = mission.start.value_or(
      tp::guidance::Pose2{cfg.plant.start_x_m, cfg.plant.start_y_m, cfg.plant.start_yaw_rad});
  plant.reset(start.x_m, start.y_m, start.yaw_rad);
  const auto loaded = exec.load(mission);
  if (!loaded.accepted) throw std::invalid_argument("mission rejected: " + loaded.reason);

  const tp::guidance::Path path(mission.waypoints);
  double mean_speed = 0;
  for (const auto& w : mission.waypoints) mean_speed += w.speed_m_s / mission.waypoints.size();
  const double max_time_s =
      opt.max_time_s > 0 ? opt.max_time_s : 3.0 * path.length_m() / std::max(mean_speed, 0.01) + 60;

  const Nanos dt = period_of(cfg.plant.rate_hz);
  Every drive{period_of(cfg.motor_io.rate_hz)}, fuse{period_of(cfg.fusion.rate_hz)},
      guide{period_of(cfg.guidance.rate_hz)}, control{period_of(cfg.control.rate_hz)},
      record{period_of(opt.sample_rate_hz)};
  const double dt_drive = 1.0 / cfg.motor_io.rate_hz, dt_guide = 1.0 / cfg.guidance.rate_hz,
               dt_control = 1.0 / cfg.control.rate_hz;

  tp::sim::SensorOutputs pending;
  tp::estimation::NavEstimate nav;
  tp::guidance::StepOutput gout;
  SilResult res;
  Nanos t = 0, t_start = -1;
  bool started = false;
  while (tp::time::to_seconds(t) < max_time_s + opt.start_delay_s) {
    plant.step(tp::time::to_seconds(dt));
    t += dt;
    auto out = sensors.update(t, plant.state());
    pending.encoders.insert(pending.encoders.end(), out.encoders.begin(), out.encoders.end());
    pending.gyros.insert(pending.gyros.end(), out.gyros.begin(), out.gyros.end());
    pending.fixes.insert(pending.fixes.end(), out.fixes.begin(), out.fixes.end());

    if (fuse.due(t)) {
      // As the fusion service does: every sample since the last step, in stamp order.
      for (const auto& e : pending.encoders) ekf.on_tracks(e.stamp_ns, e.left_rad_s, e.right_rad_s);
      for (const auto& g : pending.gyros) ekf.on_gyro(g.stamp_ns, g.rate_rad_s);
      for (const auto& f : pending.fixes)
        ekf.on_fix(f.capture_stamp_ns, f.x_m, f.y_m, f.yaw_rad, f.cov);
      pending = {};
      if (ekf.initialised()) nav = ekf.estimate_at(t);
    }
    if (guide.due(t)) {
      if (!started && tp::time::to_seconds(t) >= opt.start_delay_s && nav.valid) {
        exec.command(tp::guidance::Command::Arm, true);
        const auto r = exec.command(tp::guidance::Command::Start, true);
        if (!r.accepted) throw std::runtime_error("start refused: " + r.reason);
        started = true;
        t_start = t;
      }
      gout = exec.step(nav.x_m, nav.y_m, nav.yaw_rad, nav.valid, dt_guide, 0.0);
      const auto st = exec.state();
      if (started && (st == tp::guidance::State::Completed || st == tp::guidance::State::Aborted ||
                      st == tp::guidance::State::Failed)) {
        res.final_state = tp::guidance::to_string(st);
        break;
      }
    }
    if (control.due(t)) {
      const auto st = exec.state();
      const bool armed = st == tp::guidance::State::Armed || st == tp::guidance::State::Running ||
                         st == tp::guidance::State::Paused;
      if (armed != gate.armed()) gate.set_armed(armed);
      if (gout.active && nav.valid) {
        tp::control::ControlInputs in;
        in.v_d_m_s = gout.reference.speed_m_s;
        in.psi_d_rad = gout.reference.heading_rad;
        in.psi_rate_d_rad_s = gout.reference.heading_rate_rad_s;
        in.v_m_s = nav.speed_m_s;
        in.psi_rad = nav.yaw_rad;
        in.yaw_rate_rad_s = nav.yaw_rate_rad_s;
        const auto c = ctrl.update(in, dt_control);
        if (c.valid) gate.on_command(c.left_rad_s, c.right_rad_s, tp::time::to_seconds(t));
      } else {
        ctrl.reset();
        if (gate.armed()) gate.on_command(0, 0, tp::time::to_seconds(t));
      }
    }
    if (drive.due(t)) {
      const auto g = gate.step(tp::time::to_seconds(t), dt_drive);
      if (g.state == tp::drive::GateState::Stale) ++res.gate_stale_steps;
      plant.set_drive(g.left_rad_s, g.right_rad_s, g.enable);
    }
    if (started && record.due(t)) {
      const auto& s = plant.state();
      tp::eval::RunSample r;
      r.t_s = tp::time::to_seconds(t - t_start);
      r.x_m = s.x_m;
      r.y_m = s.y_m;
      r.yaw_rad = s.yaw_rad;
      r.speed_m_s = s.vx_m_s;
      r.desired_heading_rad = gout.reference.heading_rad;
      r.desired_speed_m_s = gout.active ? gout.reference.speed_m_s : 0.0;
      r.slip_left = s.slip_left;
      r.slip_right = s.slip_right;
      r.est_x_m = nav.x_m;
      r.est_y_m = nav.y_m;
      res.samples.push_back(r);
    }
  }
  if (res.final_state.empty()) res.final_state = started ? "timeout" : "never started";
  res.summary = tp::eval::evaluate(mission, res.samples, res.final_state);
  return res;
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
