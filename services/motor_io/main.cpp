// tp-motor-io: the only process that touches the motor drivers. It enforces the speed and
// acceleration limits and stops the tracks when commands go stale or the vehicle is disarmed.
//
// Armed follows guidance's mission state (PathStatus: armed, running or paused) rather than
// the operator's raw commands, so a refused ARM never powers the tracks, and a guidance that
// falls silent (status older than status_timeout_s) disarms them.
#include <cmath>
#include <iostream>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "motor_io/sim_driver.hpp"

namespace {

using MotorIoParams = tp::config::MotorIoConfig;

class MotorIoNode {
 public:
  MotorIoNode(tp::bus::ServiceContext& ctx, const MotorIoParams& p)
      : ctx_(ctx),
        p_(p),
        gate_(p.limits),
        driver_(ctx.bus, ctx.clock),
        gyro_(ctx.bus),
        health_(ctx.bus, ctx.service) {
    auto& b = ctx.bus;
    cmd_r_ = b.reader<tp::msg::TrackSpeedCommand>(tp::bus::topic::kTrackSpeedCommand,
                                                  tp::bus::qos::kCommands, false);
    status_r_ =
        b.reader<tp::msg::PathStatus>(tp::bus::topic::kPathStatus, tp::bus::qos::kState, false);
    odo_w_ =
        b.writer<tp::msg::TrackOdometry>(tp::bus::topic::kTrackOdometry, tp::bus::qos::kSensors);
    yaw_w_ = b.writer<tp::msg::YawRate>(tp::bus::topic::kYawRate, tp::bus::qos::kSensors);
    health_.set(tp::msg::HEALTH_STARTING);
  }

  void run() {
    const auto period = tp::time::from_seconds(1.0 / p_.rate_hz);
    tp::bus::run_periodic(ctx_.clock, period, ctx_.stop, [&](tp::time::Nanos now) { step(now); });
    driver_.command(0, 0, false);
  }

 private:
  void step(tp::time::Nanos now) {
    const double now_s = tp::time::to_seconds(now);
    const double dt = last_ < 0 ? 1.0 / p_.rate_hz : tp::time::to_seconds(now - last_);
    last_ = now;
    std::string problem;
    // Inputs: mission state (arming), track speed commands.
    for (const auto& s : status_r_->take()) {
      if (s.vehicle_id().to_string() != ctx_.bus.vehicle_id()) continue;
      const auto st = s.state();
      status_armed_ =
          st == tp::msg::MS_ARMED || st == tp::msg::MS_RUNNING || st == tp::msg::MS_PAUSED;
      status_stamp_ = s.hdr().stamp_ns();
    }
    const bool armed = status_armed_ && tp::bus::age_s(now, status_stamp_) <= p_.status_timeout_s;
    if (armed != gate_.armed()) gate_.set_armed(armed);
    for (const auto& c : cmd_r_->take()) {
      if (c.vehicle_id().to_string() != ctx_.bus.vehicle_id() || !gate_.armed()) continue;
      const double l = c.active() ? c.left_rad_s() : 0.0, r = c.active() ? c.right_rad_s() : 0.0;
      const auto verdict = gate_.on_command(l, r, tp::time::to_seconds(c.hdr().stamp_ns()));
      if (!verdict.accepted) {
        problem = "command rejected: " + verdict.reason;
        if (++rejected_ % 100 == 1) {
          std::cerr << "motor_io: " << problem << " (" << rejected_ << " so far)\n";
        }
      }
    }
    // Limits and failsafes, then the drivers.
    const auto out = gate_.step(now_s, dt > 0 ? dt : 1.0 / p_.rate_hz);
    driver_.command(out.left_rad_s, out.right_rad_s, out.enable);
    // Feedback -> odometry and yaw rate.
    if (auto fb = driver_.read()) {
      last_feedback_ = now;
      const double cpr = std::max<std::uint32_t>(driver_.counts_per_rev(), 1);
      tp::msg::TrackOdometry o;
      o.left_rad_s(fb->left_rad_s);
      o.right_rad_s(fb->right_rad_s);
      o.left_rad(2 * M_PI * static_cast<double>(fb->left_counts) / cpr);
      o.right_rad(2 * M_PI * static_cast<double>(fb->right_counts) / cpr);
      o.cmd_left_rad_s(out.left_rad_s);
      o.cmd_right_rad_s(out.right_rad_s);
      o.gate_state(static_cast<std::uint8_t>(out.state));
      odo_w_->publish(o, fb->stamp_ns);
      if (!fb->fault.empty()) problem = "driver fault: " + fb->fault;
    }
    for (const auto& [stamp, rate] : gyro_.read()) {
      tp::msg::YawRate y;
      y.rate_rad_s(rate);
      yaw_w_->publish(y, stamp);
    }
    if (tp::bus::age_s(now, last_feedback_) > p_.feedback_timeout_s && now > 0) {
      health_.set(tp::msg::HEALTH_ERROR, "no feedback from the " + driver_.name() + " drivers");
    } else if (!problem.empty()) {
      health_.set(tp::msg::HEALTH_WARN, problem);
    } else if (out.state == tp::drive::GateState::Stale) {
      health_.set(tp::msg::HEALTH_WARN, "track speed commands stale: tracks stopped");
    } else {
      health_.set(tp::msg::HEALTH_OK, "");
    }
    health_.step(now);
  }

  tp::bus::ServiceContext& ctx_;
  MotorIoParams p_;
  tp::drive::CommandGate gate_;
  tp::motor_io::SimDriver driver_;
  tp::motor_io::SimGyro gyro_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Reader<tp::msg::TrackSpeedCommand>> cmd_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::PathStatus>> status_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::TrackOdometry>> odo_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::YawRate>> yaw_w_;
  bool status_armed_ = false;
  long rejected_ = 0;
  tp::time::Nanos status_stamp_ = -1, last_feedback_ = -1, last_ = -1;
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
