// tp::sil::run_stack — the processes of the vehicle in one loop on the plant's clock. Each
// block below is one process's step, in the order its inputs are produced, calling the core that
// process calls; what crosses the bus between them is passed as the message would carry it.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "guidance/drive_watch.hpp"
#include "guidance/path.hpp"
#include "sim/model/plant.hpp"
#include "sim/model/sensors.hpp"
#include "sim/sil/sil_runner.hpp"

namespace tp::sil {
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

/// The sensor samples that arrived since fusion last ran, fed to it in stamp order as tp-fusion
/// does (a stable sort: on equal stamps odometry, then gyro, then fixes, at capture time).
class SensorQueue {
 public:
  void add(const tp::sim::SensorOutputs& o) {
    for (const auto& e : o.encoders) items_.push_back({e.stamp_ns, 0, pending_.encoders.size()});
    pending_.encoders.insert(pending_.encoders.end(), o.encoders.begin(), o.encoders.end());
    for (const auto& g : o.gyros) items_.push_back({g.stamp_ns, 1, pending_.gyros.size()});
    pending_.gyros.insert(pending_.gyros.end(), o.gyros.begin(), o.gyros.end());
    for (const auto& f : o.fixes) items_.push_back({f.capture_stamp_ns, 2, pending_.fixes.size()});
    pending_.fixes.insert(pending_.fixes.end(), o.fixes.begin(), o.fixes.end());
  }
  void flush_into(tp::estimation::FusionStep& fusion) {
    // tp-fusion takes each topic in arrival order, then stable-sorts the lot by stamp.
    std::stable_sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
      return a.stamp != b.stamp ? a.stamp < b.stamp : a.kind < b.kind;
    });
    for (const auto& it : items_) {
      if (it.kind == 0) {
        const auto& e = pending_.encoders[it.index];
        fusion.on_tracks(e.stamp_ns, e.left_rad_s, e.right_rad_s);
      } else if (it.kind == 1) {
        const auto& g = pending_.gyros[it.index];
        fusion.on_gyro(g.stamp_ns, g.rate_rad_s);
      } else {
        const auto& f = pending_.fixes[it.index];
        fusion.on_fix(f.capture_stamp_ns, f.x_m, f.y_m, f.yaw_rad, f.cov);
      }
    }
    items_.clear();
    pending_ = {};
  }

 private:
  struct Item {
    Nanos stamp;
    int kind;  // 0 odometry, 1 gyro, 2 fix (the order tp-fusion collects them in)
    std::size_t index;
  };
  std::vector<Item> items_;
  tp::sim::SensorOutputs pending_;
};

double time_budget_s(const tp::guidance::Mission& m, const SilOptions& opt) {
  if (opt.max_time_s > 0) return opt.max_time_s;
  const tp::guidance::Path path(m.waypoints);
  double mean = 0;
  for (const auto& w : m.waypoints) mean += w.speed_m_s / m.waypoints.size();
  return 3.0 * path.length_m() / std::max(mean, 0.01) + 60;
}

/// PathStatus.state as motor_io reads it.
tp::drive::MissionPhase phase_of(tp::guidance::State s) {
  using S = tp::guidance::State;
  switch (s) {
    case S::Armed:
      return tp::drive::MissionPhase::Armed;
    case S::Running:
      return tp::drive::MissionPhase::Running;
    case S::Paused:
      return tp::drive::MissionPhase::Paused;
    default:
      return tp::drive::MissionPhase::Other;
  }
}

bool final_state(tp::guidance::State s) {
  using S = tp::guidance::State;
  return s == S::Completed || s == S::Aborted || s == S::Failed;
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

SilResult run_stack(const StackConfig& cfg, const tp::guidance::Mission& mission,
                    StackControl& control, const SilOptions& opt) {
  using tp::time::to_seconds;
  tp::sim::Plant plant(cfg.plant.plant);
  tp::sim::SensorModel sensors(cfg.plant.sensors);
  tp::estimation::FusionStep fusion(cfg.fusion.vehicle, cfg.fusion.ekf,
                                    cfg.fusion.valid_after_fixes);
  tp::guidance::MissionExecutor exec(cfg.guidance.guidance, cfg.guidance.executor);
  tp::guidance::DriveWatch drive_watch(cfg.guidance.odometry_timeout_s);
  tp::drive::MotorIoStep motor(cfg.motor_io.limits, cfg.motor_io.rules, cfg.motor_io.fence());

  const auto start = mission.start.value_or(
      tp::guidance::Pose2{cfg.plant.start_x_m, cfg.plant.start_y_m, cfg.plant.start_yaw_rad});
  plant.reset(start.x_m, start.y_m, start.yaw_rad);
  if (const auto r = exec.load(mission); !r.accepted) {
    throw std::invalid_argument("mission rejected: " + r.reason);
  }
  const double end_s = time_budget_s(mission, opt) + opt.start_delay_s;

  const Nanos dt = tp::time::from_seconds(1.0 / cfg.plant.rate_hz);
  Rate drive(cfg.motor_io.rate_hz), fuse(cfg.fusion.rate_hz), guide(cfg.guidance.rate_hz),
      ctrl(cfg.control.rate_hz), record(opt.sample_rate_hz);
  const double dt_drive = 1.0 / cfg.motor_io.rate_hz, dt_guide = 1.0 / cfg.guidance.rate_hz,
               dt_control = 1.0 / cfg.control.rate_hz;
  SensorQueue queue;
  tp::estimation::NavSolution nav;  // the newest NavState (not valid before the first)
  tp::guidance::StepOutput gout;
  // What guidance answers in PathStatus: the last operator command and its verdict.
  std::uint32_t next_command_id = 1, last_command_id = 0;
  bool last_accepted = false, feedback = false;
  SilResult res;
  Nanos t = 0, t_start = -1;

  // The operator (tp-station run): a MissionCommand to guidance and motor_io, both read it.
  auto operator_command = [&](tp::guidance::Command c, double now_s) {
    using C = tp::guidance::Command;
    const std::uint32_t id = next_command_id++;
    motor.on_operator_command(c == C::Arm || c == C::Start || c == C::Resume, id, now_s);
    const auto r = exec.command(c, nav.valid);
    last_command_id = id;
    last_accepted = r.accepted;
    return r;
  };
  auto control_silent = [&](Nanos now) {
    if (t_start < 0 || opt.control_silent_at_s < 0) return false;
    const double since_start = to_seconds(now - t_start);
    return since_start >= opt.control_silent_at_s &&
           since_start < opt.control_silent_at_s + opt.control_silent_for_s;
  };

  while (to_seconds(t) < end_s) {
    plant.step(to_seconds(dt));
    t += dt;
    const double t_s = to_seconds(t);
    const auto out = sensors.update(t, plant.state());
    if (!out.encoders.empty()) feedback = true;  // the drives' feedback, read by motor_io
    queue.add(out);

    // tp-fusion: every sample since its last step, then the NavState at now.
    if (fuse.due(t)) {
      queue.flush_into(fusion);
      if (const auto n = fusion.publish_at(t)) {
        nav = *n;
        const auto& e = nav.estimate;
        motor.on_pose(e.x_m, e.y_m, nav.valid, t_s, e.yaw_rad, e.speed_m_s);
      }
    }
    // tp-guidance: operator commands, then the executor with what guidance hears besides
    // navigation, then PathStatus (read by motor_io).
    if (guide.due(t)) {
      if (t_start < 0 && t_s >= opt.start_delay_s && nav.valid) {
        operator_command(tp::guidance::Command::Arm, t_s);
        const auto r = operator_command(tp::guidance::Command::Start, t_s);
        if (!r.accepted) throw std::runtime_error("start refused: " + r.reason);
        t_start = t;
      }
      tp::guidance::StepExtras extras;
      extras.region = &cfg.guidance.region;
      drive_watch.judge(t_s, exec.state() == tp::guidance::State::Running, extras);
      const auto& e = nav.estimate;
      if (e.initialised) extras.slip = 0.5 * (std::abs(e.slip_left) + std::abs(e.slip_right));
      gout = exec.step(e.x_m, e.y_m, e.yaw_rad, nav.valid, dt_guide, 0.0, extras);
      motor.on_status(phase_of(gout.state), last_command_id, last_accepted, t_s);
      if (t_start >= 0 && (final_state(gout.state) || gout.state == tp::guidance::State::Paused)) {
        res.final_state = tp::guidance::to_string(gout.state);
        break;
      }
    }
    // tp-control: a command every step, inactive unless guidance is active and navigation valid.
    if (ctrl.due(t) && !control_silent(t)) {
      StackControl::Command c;
      if (gout.active && nav.valid) c = control.update(gout, nav, dt_control);
      if (!c.valid) {
        control.reset();
        c = {};
      }
      const auto v = motor.on_command(c.left_rad_s, c.right_rad_s, c.valid, t_s);
      if (!v.accepted && motor.armed_for_commands()) ++res.commands_refused;
    }
    // tp-motor-io: drive feedback, the core, the drives; TrackOdometry (read by guidance).
    if (drive.due(t)) {
      if (feedback) motor.on_feedback(t_s, "");
      const auto o = motor.step(t_s, dt_drive);
      if (o.gate.state == tp::drive::GateState::Stale) ++res.gate_stale_steps;
      if (o.latched && o.cause != tp::drive::StopCause::Startup &&
          res.drive_stop == tp::drive::StopCause::None) {
        res.drive_stop = o.cause;
        res.drive_stop_reason = o.reason;
      }
      plant.set_drive(o.gate.left_rad_s, o.gate.right_rad_s, o.gate.enable);
      if (feedback) drive_watch.on_odometry(o.latched, t_s);
      feedback = false;
    }
    if (t_start >= 0 && record.due(t)) {
      res.samples.push_back(sample_of(plant.state(), gout, nav.estimate, to_seconds(t - t_start)));
    }
  }
  if (res.final_state.empty()) res.final_state = t_start >= 0 ? "timeout" : "never started";
  res.stop_cause = exec.cause();
  res.stop_reason = exec.reason();
  res.summary = tp::eval::evaluate(mission, res.samples, res.final_state);
  return res;
}

}  // namespace tp::sil
