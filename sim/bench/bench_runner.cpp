#include "sim/bench/bench_runner.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "drive/command_gate.hpp"
#include "estimation/track_ekf.hpp"
#include "guidance/executor.hpp"
#include "guidance/path.hpp"
#include "sim/model/plant.hpp"
#include "sim/model/sensors.hpp"

namespace tp::bench {
namespace {

using tp::time::Nanos;

/// True once every `period` of simulated time (the services' loop rates).
class Rate {
 public:
  explicit Rate(double hz) : period_(tp::time::from_seconds(1.0 / hz)) {}
  bool due(Nanos t) {
    if (t < next_) return false;
    next_ += period_;
    return true;
  }

 private:
  Nanos period_;
  Nanos next_ = 0;
};

/// The sensor samples that arrived since fusion last ran, fed to it in stamp order.
struct SensorQueue {
  tp::sim::SensorOutputs pending;
  void add(const tp::sim::SensorOutputs& o) {
    auto append = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
    append(pending.encoders, o.encoders);
    append(pending.gyros, o.gyros);
    append(pending.fixes, o.fixes);
  }
  void flush_into(tp::estimation::TrackEkf& ekf) {
    for (const auto& e : pending.encoders) ekf.on_tracks(e.stamp_ns, e.left_rad_s, e.right_rad_s);
    for (const auto& g : pending.gyros) ekf.on_gyro(g.stamp_ns, g.rate_rad_s);
    for (const auto& f : pending.fixes)
      ekf.on_fix(f.capture_stamp_ns, f.x_m, f.y_m, f.yaw_rad, f.cov);
    pending = {};
  }
};

double time_budget_s(const tp::guidance::Mission& m, const tp::sil::SilOptions& opt) {
  if (opt.max_time_s > 0) return opt.max_time_s;
  const tp::guidance::Path path(m.waypoints);
  double mean = 0;
  for (const auto& w : m.waypoints) mean += w.speed_m_s / m.waypoints.size();
  return 3.0 * path.length_m() / std::max(mean, 0.01) + 60;
}

bool armed_state(tp::guidance::State s) {
  using S = tp::guidance::State;
  return s == S::Armed || s == S::Running || s == S::Paused;
}

bool final_state(tp::guidance::State s) {
  using S = tp::guidance::State;
  return s == S::Completed || s == S::Aborted || s == S::Failed;
}

tp::baselines::PathTrackingInputs inputs_of(const tp::guidance::StepOutput& g,
                                            const tp::estimation::NavEstimate& nav) {
  tp::baselines::PathTrackingInputs in;
  in.v_d_m_s = g.reference.speed_m_s;
  in.psi_d_rad = g.reference.heading_rad;
  in.psi_rate_d_rad_s = g.reference.heading_rate_rad_s;
  in.along_track_m = g.status.along_track_m;
  in.x_m = nav.x_m;
  in.y_m = nav.y_m;
  in.psi_rad = nav.yaw_rad;
  in.v_m_s = nav.speed_m_s;
  in.yaw_rate_rad_s = nav.yaw_rate_rad_s;
  return in;
}

tp::eval::RunSample sample_of(const tp::sim::PlantState& s, const tp::guidance::StepOutput& g,
                              const tp::estimation::NavEstimate& nav, double t_s) {
  tp::eval::RunSample r;
  r.t_s = t_s;
  r.x_m = s.x_m;
  r.y_m = s.y_m;
  r.yaw_rad = s.yaw_rad;
  r.speed_m_s = s.vx_m_s;
  r.desired_heading_rad = g.reference.heading_rad;
  r.desired_speed_m_s = g.active ? g.reference.speed_m_s : 0.0;
  r.slip_left = s.slip_left;
  r.slip_right = s.slip_right;
  r.est_x_m = nav.x_m;
  r.est_y_m = nav.y_m;
  return r;
}

}  // namespace

BenchResult run_law(const tp::sil::StackConfig& cfg, const tp::guidance::Mission& mission,
                    TrackLaw& law, const tp::sil::SilOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  tp::sim::Plant plant(cfg.plant.plant);
  tp::sim::SensorModel sensors(cfg.plant.sensors);
  tp::estimation::TrackEkf ekf(cfg.fusion.vehicle, cfg.fusion.ekf);
  tp::guidance::MissionExecutor exec(cfg.guidance.guidance, cfg.guidance.executor);
  tp::drive::CommandGate gate(cfg.motor_io.limits);

  const auto start = mission.start.value_or(
      tp::guidance::Pose2{cfg.plant.start_x_m, cfg.plant.start_y_m, cfg.plant.start_yaw_rad});
  plant.reset(start.x_m, start.y_m, start.yaw_rad);
  if (const auto r = exec.load(mission); !r.accepted) {
    throw std::invalid_argument("mission rejected: " + r.reason);
  }
  const double end_s = time_budget_s(mission, opt) + opt.start_delay_s;

  const Nanos dt = tp::time::from_seconds(1.0 / cfg.plant.rate_hz);
  Rate drive(cfg.motor_io.rate_hz), fuse(cfg.fusion.rate_hz), guide(cfg.guidance.rate_hz),
      control(cfg.control.rate_hz), record(opt.sample_rate_hz);
  SensorQueue queue;
  tp::estimation::NavEstimate nav;
  tp::guidance::StepOutput gout;
  BenchResult res;
  auto& run = res.run;
  Nanos t = 0, t_start = -1;
  while (tp::time::to_seconds(t) < end_s) {
    plant.step(tp::time::to_seconds(dt));
    t += dt;
    const double t_s = tp::time::to_seconds(t);
    queue.add(sensors.update(t, plant.state()));
    if (fuse.due(t)) {
      queue.flush_into(ekf);
      if (ekf.initialised()) nav = ekf.estimate_at(t);
    }
    if (guide.due(t)) {
      if (t_start < 0 && t_s >= opt.start_delay_s && nav.valid) {
        exec.command(tp::guidance::Command::Arm, true);
        if (const auto r = exec.command(tp::guidance::Command::Start, true); !r.accepted) {
          throw std::runtime_error("start refused: " + r.reason);
        }
        t_start = t;
      }
      gout = exec.step(nav.x_m, nav.y_m, nav.yaw_rad, nav.valid, 1.0 / cfg.guidance.rate_hz, 0.0);
      if (t_start >= 0 && final_state(exec.state())) {
        run.final_state = tp::guidance::to_string(exec.state());
        break;
      }
    }
    if (control.due(t)) {
      const bool armed = armed_state(exec.state());
      if (armed != gate.armed()) gate.set_armed(armed);
      if (gout.active && nav.valid) {
        const auto c = law.update(inputs_of(gout, nav), 1.0 / cfg.control.rate_hz);
        ++res.control_steps;
        if (!c.valid) ++res.invalid_commands;
        if (c.rate_limited || c.speed_limited) ++res.limited_commands;
        if (c.valid) gate.on_command(c.left_rad_s, c.right_rad_s, t_s);
      } else {
        law.reset();
        if (gate.armed()) gate.on_command(0, 0, t_s);
      }
    }
    if (drive.due(t)) {
      const auto g = gate.step(t_s, 1.0 / cfg.motor_io.rate_hz);
      if (g.state == tp::drive::GateState::Stale) ++run.gate_stale_steps;
      plant.set_drive(g.left_rad_s, g.right_rad_s, g.enable);
    }
    if (t_start >= 0 && record.due(t)) {
      run.samples.push_back(sample_of(plant.state(), gout, nav, tp::time::to_seconds(t - t_start)));
    }
  }
  if (run.final_state.empty()) run.final_state = t_start >= 0 ? "timeout" : "never started";
  run.summary = tp::eval::evaluate(mission, run.samples, run.final_state);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

BenchResult run_contender(const std::vector<std::string>& files,
                          const std::vector<std::string>& sets, const Contender& contender,
                          const BaselineParams& baselines, const tp::guidance::Mission& mission,
                          const tp::sil::SilOptions& opt) {
  std::vector<std::string> all_sets = sets;
  all_sets.insert(all_sets.end(), contender.sets.begin(), contender.sets.end());
  const auto cfg = tp::sil::StackConfig::load(files, all_sets);
  const auto m = mission_for(contender, mission);
  auto law = make_law(
      contender.kind, cfg,
      contender.baseline_sets.empty() ? baselines : baselines.with(contender.baseline_sets), m);
  return run_law(cfg, m, *law, opt);
}

}  // namespace tp::bench
