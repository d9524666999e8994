// tp-motor-io: the only process that touches the motor drivers. Its rules (tp::drive::
// MotorIoStep, common/drive/motor_io_step.hpp): limits and ramps; armed only by a fresh operator
// command that guidance accepted; every fault stop (commands or guidance status stale, driver
// fault, feedback lost, geofence, its own restart) latches until the operator arms again.
// Each step: take inputs -> judge them (vehicle id, stamp, finite) -> the core -> the drivers ->
// odometry and yaw rate -> health.
#include <cmath>
#include <iostream>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "motor_io/sim_driver.hpp"
#include "safety/input_check.hpp"

namespace {

using MotorIoParams = tp::config::MotorIoConfig;
using tp::safety::Reject;

tp::drive::MissionPhase phase_of(std::uint8_t st) {
  switch (st) {
    case tp::msg::MS_ARMED:
      return tp::drive::MissionPhase::Armed;
    case tp::msg::MS_RUNNING:
      return tp::drive::MissionPhase::Running;
    case tp::msg::MS_PAUSED:
      return tp::drive::MissionPhase::Paused;
    default:
      return tp::drive::MissionPhase::Other;
  }
}

class MotorIoNode {
 public:
  MotorIoNode(tp::bus::ServiceContext& ctx, const MotorIoParams& p)
      : ctx_(ctx),
        p_(p),
        core_(p.limits, p.rules, p.fence()),
        driver_(ctx.bus, ctx.clock),
        gyro_(ctx.bus),
        health_(ctx.bus, ctx.service),
        gate_(monitor_, ctx.bus.vehicle_id()) {
    if (!(driver_.command_timeout_s() > 0)) {
      throw std::runtime_error("the " + driver_.name() + " driver has no command timeout");
    }
    auto& b = ctx.bus;
    // One command authority: the bus makes this reader EXCLUSIVE (bus/topics.hpp, authority), so
    // only the strongest live controller's commands arrive; a standby's only after it took over.
    cmd_r_ = b.reader<tp::msg::TrackSpeedCommand>(tp::bus::topic::kTrackSpeedCommand,
                                                  tp::bus::qos::kCommands, false);
    status_r_ =
        b.reader<tp::msg::PathStatus>(tp::bus::topic::kPathStatus, tp::bus::qos::kState, false);
    op_r_ = b.reader<tp::msg::MissionCommand>(tp::bus::topic::kMissionCommand,
                                              tp::bus::qos::kCommands, false);
    nav_r_ = b.reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState, false);
    odo_w_ =
        b.writer<tp::msg::TrackOdometry>(tp::bus::topic::kTrackOdometry, tp::bus::qos::kSensors);
    yaw_w_ = b.writer<tp::msg::YawRate>(tp::bus::topic::kYawRate, tp::bus::qos::kSensors);
    health_.set(tp::msg::HEALTH_STARTING);
  }

  void run() {
    const auto period = tp::time::from_seconds(1.0 / p_.rate_hz);
    not_realtime_ = tp::bus::set_loop_priority(p_.loop_priority);
    if (!not_realtime_.empty()) std::cerr << ctx_.service << ": " << not_realtime_ << "\n";
    tp::bus::run_periodic(ctx_.clock, period, ctx_.stop, [&](tp::time::Nanos now) { step(now); });
    driver_.command(0, 0, false);
  }

 private:
  tp::safety::StampPolicy policy(double max_age_s) const {
    return tp::bus::stamp_policy(ctx_.clock, max_age_s);
  }

  void take_inputs(tp::time::Nanos now) {
    namespace topic = tp::bus::topic;
    for (const auto& s : status_r_->take()) {
      if (!gate_.check(topic::kPathStatus, s.vehicle_id().to_string(), s.hdr().stamp_ns(), now,
                       policy(p_.rules.status_timeout_s)))
        continue;
      core_.on_status(phase_of(s.state()), s.last_command_id(), s.last_command_accepted(),
                      tp::time::to_seconds(s.hdr().stamp_ns()));
    }
    for (const auto& c : op_r_->take()) {
      if (!gate_.check(topic::kMissionCommand, c.vehicle_id().to_string(), c.hdr().stamp_ns(), now,
                       policy(p_.rules.command_expiry_s)))
        continue;
      const auto k = c.command();
      core_.on_operator_command(
          k == tp::msg::CMD_ARM || k == tp::msg::CMD_START || k == tp::msg::CMD_RESUME,
          c.command_id(), tp::time::to_seconds(c.hdr().stamp_ns()));
    }
    for (const auto& n : nav_r_->take()) {
      if (!gate_.check(topic::kNavState, n.vehicle_id().to_string(), n.hdr().stamp_ns(), now,
                       policy(p_.rules.nav_timeout_s)))
        continue;
      if (!tp::safety::all_finite(
              {n.pose().x_m(), n.pose().y_m(), n.pose().yaw_rad(), n.speed_m_s()})) {
        gate_.reject(topic::kNavState, Reject::NonFinite, now, "non-finite pose or speed");
        continue;
      }
      core_.on_pose(n.pose().x_m(), n.pose().y_m(), n.valid(),
                    tp::time::to_seconds(n.hdr().stamp_ns()), n.pose().yaw_rad(), n.speed_m_s());
    }
    for (const auto& c : cmd_r_->take()) {
      if (!gate_.check(topic::kTrackSpeedCommand, c.vehicle_id().to_string(), c.hdr().stamp_ns(),
                       now, policy(p_.limits.command_timeout_s)))
        continue;
      if (c.active() && !tp::safety::all_finite({c.left_rad_s(), c.right_rad_s()})) {
        gate_.reject(topic::kTrackSpeedCommand, Reject::NonFinite, now, "non-finite speed");
        continue;
      }
      const auto v = core_.on_command(c.left_rad_s(), c.right_rad_s(), c.active(),
                                      tp::time::to_seconds(c.hdr().stamp_ns()));
      if (!v.accepted && core_.armed_for_commands() && ++refused_ % 100 == 1) {
        std::cerr << "motor_io: command refused: " << v.reason << " (" << refused_ << " so far)\n";
      }
    }
  }

  void step(tp::time::Nanos now) {
    const double now_s = tp::time::to_seconds(now);
    const double dt = last_ < 0 ? 1.0 / p_.rate_hz : tp::time::to_seconds(now - last_);
    last_ = now;
    core_.set_wall_scale(ctx_.clock.real_time_factor());
    // Free-running simulation: a loaded machine stalls processes for a fraction of a wall second,
    // N x that in bus time. Stop at once, latch after 1 s of wall staleness (vehicle: at once).
    if (ctx_.clock.shared_by_all_hosts()) {
      core_.set_stale_latch_delay(kSimStaleLatchWall_s * ctx_.clock.real_time_factor());
    }
    take_inputs(now);
    // Feedback first, so that a fault in it latches in this step.
    const auto feedback = driver_.read();
    for (const auto& f : feedback) core_.on_feedback(now_s, f.fault);
    // Armed only once control's track commands can reach us (secured: key exchange done).
    core_.set_unmatched(cmd_r_->matched() >= 1 ? "" : "TrackSpeedCommand writer (control)");
    const auto out = core_.step(now_s, dt > 0 ? dt : 1.0 / p_.rate_hz);
    driver_.command(out.gate.left_rad_s, out.gate.right_rad_s, out.gate.enable);
    if (out.latched && out.cause != last_cause_) {
      std::cerr << "motor_io: tracks stopped and latched: " << out.reason << "\n";
    }
    last_cause_ = out.latched ? out.cause : tp::drive::StopCause::None;
    const double cpr = std::max<std::uint32_t>(driver_.counts_per_rev(), 1);
    for (const auto& fb : feedback) {
      tp::msg::TrackOdometry o;
      o.left_rad_s(fb.left_rad_s);
      o.right_rad_s(fb.right_rad_s);
      o.left_rad(2 * M_PI * static_cast<double>(fb.left_counts) / cpr);
      o.right_rad(2 * M_PI * static_cast<double>(fb.right_counts) / cpr);
      o.cmd_left_rad_s(out.gate.left_rad_s);
      o.cmd_right_rad_s(out.gate.right_rad_s);
      o.gate_state(static_cast<std::uint8_t>(out.gate.state));
      o.latched(out.latched);
      o.stop_cause(static_cast<std::uint8_t>(out.cause));
      odo_w_->publish(o, fb.stamp_ns);
    }
    for (const auto& [stamp, rate] : gyro_.read()) {
      tp::msg::YawRate y;
      y.rate_rad_s(rate);
      yaw_w_->publish(y, stamp);
    }
    const auto rejected = monitor_.recent(now);
    if (feedback.empty() && tp::bus::age_s(now, last_feedback_) > p_.rules.feedback_timeout_s &&
        now > 0) {
      health_.set(tp::msg::HEALTH_ERROR, "no feedback from the " + driver_.name() + " drivers");
    } else if (out.latched && out.cause != tp::drive::StopCause::Startup) {
      health_.set(tp::msg::HEALTH_WARN, std::string("tracks latched (") +
                                            tp::drive::to_string(out.cause) + "): " + out.reason);
    } else if (rejected) {
      health_.set(tp::msg::HEALTH_WARN, *rejected);
    } else if (driver_.rejected() + gyro_.rejected() > reported_hw_rejects_) {
      reported_hw_rejects_ = driver_.rejected() + gyro_.rejected();
      health_.set(tp::msg::HEALTH_WARN, "rejected " + std::to_string(reported_hw_rejects_) +
                                            " drive feedback / gyro samples (non-finite)");
    } else if (!not_realtime_.empty()) {
      health_.set(tp::msg::HEALTH_WARN, not_realtime_);
    } else {
      health_.set(tp::msg::HEALTH_OK, "");
    }
    if (!feedback.empty()) last_feedback_ = now;
    health_.step(now);
  }

  tp::bus::ServiceContext& ctx_;
  MotorIoParams p_;
  tp::drive::MotorIoStep core_;
  tp::motor_io::SimDriver driver_;
  tp::motor_io::SimGyro gyro_;
  tp::bus::HealthReporter health_;
  tp::safety::InputMonitor monitor_;
  tp::safety::InputGate gate_;
  std::unique_ptr<tp::bus::Reader<tp::msg::TrackSpeedCommand>> cmd_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::PathStatus>> status_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::MissionCommand>> op_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::NavState>> nav_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::TrackOdometry>> odo_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::YawRate>> yaw_w_;
  tp::drive::StopCause last_cause_ = tp::drive::StopCause::None;
  static constexpr double kSimStaleLatchWall_s = 1.0;
  long refused_ = 0;
  std::uint64_t reported_hw_rejects_ = 0;
  std::string not_realtime_;  ///< why the loop did not get its SCHED_FIFO priority
  tp::time::Nanos last_feedback_ = -1, last_ = -1;
};

}  // namespace

int main(int argc, char** argv) {
  MotorIoParams p;
  tp::params::Registry reg;
  p.declare(reg);
  tp::bus::ServiceSpec spec{
      "motor_io", "trackpilot motor I/O: limits, failsafe, drivers", [&] { p.validate(); }, {}};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    MotorIoNode node(ctx, p);
    node.run();
  });
}
