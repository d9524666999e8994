#include "drive/motor_io_step.hpp"

#include <cmath>
#include <cstdio>

namespace tp::drive {

const char* to_string(StopCause c) {
  switch (c) {
    case StopCause::None:
      return "none";
    case StopCause::Startup:
      return "startup";
    case StopCause::CommandStale:
      return "commands stale";
    case StopCause::StatusStale:
      return "guidance silent";
    case StopCause::DriverFault:
      return "driver fault";
    case StopCause::FeedbackLost:
      return "feedback lost";
    case StopCause::Geofence:
      return "geofence";
    case StopCause::NavInvalid:
      return "navigation invalid";
  }
  return "?";
}

void MotorIoRules::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "status_timeout_s", &status_timeout_s, "s", 0.05, 10,
        "guidance's PathStatus older than this stops and latches the tracks (guidance silent)")
      .add(p + "feedback_timeout_s", &feedback_timeout_s, "s", 0.05, 10,
           "no drive feedback for this long while armed stops and latches the tracks")
      .add(p + "command_expiry_s", &command_expiry_s, "s", 0.1, 30,
           "an operator command issued longer ago than this arms nothing")
      .add(p + "nav_timeout_s", &nav_timeout_s, "s", 0.05, 10,
           "with the geofence on, a fused pose older than this while running stops and latches");
}

void MotorIoRules::validate() const {
  tp::params::require(std::isfinite(status_timeout_s) && status_timeout_s > 0,
                      "motor_io.status_timeout_s must be > 0");
  tp::params::require(std::isfinite(command_expiry_s) && command_expiry_s > 0,
                      "motor_io.command_expiry_s must be > 0");
}

MotorIoStep::MotorIoStep(const DriveLimits& limits, const MotorIoRules& rules, const Fence& fence)
    : gate_(limits), rules_(rules), fence_(fence) {
  rules_.validate();
}

void MotorIoStep::on_status(MissionPhase phase, std::uint32_t last_command_id, bool last_accepted,
                            double stamp_s) {
  if (has_status_ && stamp_s < status_stamp_s_) return;  // an older sample than the one held
  phase_ = phase;
  status_cmd_id_ = last_command_id;
  status_accepted_ = last_accepted;
  status_stamp_s_ = stamp_s;
  has_status_ = true;
}

void MotorIoStep::on_operator_command(bool arming, std::uint32_t command_id, double issued_s) {
  if (!arming || !std::isfinite(issued_s)) return;
  arm_cmd_id_ = command_id;
  arm_issued_s_ = issued_s;
}

CommandVerdict MotorIoStep::on_command(double left_rad_s, double right_rad_s, bool active,
                                       double stamp_s) {
  if (!gate_.armed()) return {false, latched_ ? "latched: " + why_ : "not armed"};
  return gate_.on_command(active ? left_rad_s : 0.0, active ? right_rad_s : 0.0, stamp_s);
}

void MotorIoStep::on_pose(double x_m, double y_m, bool valid, double stamp_s, double yaw_rad,
                          double speed_m_s) {
  pose_x_ = x_m;
  pose_y_ = y_m;
  // Non-finite yaw or speed leave the look-ahead pose non-finite: outside, so a stop.
  const double ahead_m = speed_m_s * fence_.lookahead_s;
  ahead_x_ = x_m + ahead_m * std::cos(yaw_rad);
  ahead_y_ = y_m + ahead_m * std::sin(yaw_rad);
  pose_valid_ = valid && std::isfinite(x_m) && std::isfinite(y_m);
  pose_stamp_s_ = stamp_s;
  has_pose_ = true;
}

void MotorIoStep::on_feedback(double now_s, const std::string& fault) {
  has_feedback_ = true;
  feedback_s_ = now_s;
  fault_ = fault;
}

void MotorIoStep::latch(StopCause c, std::string why) {
  latched_ = true;
  authorised_ = false;
  cause_ = c;
  why_ = std::move(why);
}

MotorIoOutput MotorIoStep::step(double now_s, double dt_s) {
  const double k = wall_scale_;
  const bool status_fresh = has_status_ && now_s - status_stamp_s_ <= rules_.status_timeout_s * k;
  const bool guidance_armed =
      status_fresh && (phase_ == MissionPhase::Armed || phase_ == MissionPhase::Running ||
                       phase_ == MissionPhase::Paused);
  char buf[160];
  // Faults while authorised latch.
  if (authorised_) {
    if (!status_fresh) {
      std::snprintf(buf, sizeof buf, "guidance status %.2f s old (timeout %.2f s)",
                    has_status_ ? now_s - status_stamp_s_ : INFINITY, rules_.status_timeout_s);
      latch(StopCause::StatusStale, buf);
    } else if (!fault_.empty()) {
      latch(StopCause::DriverFault, "driver fault: " + fault_);
    } else if (!has_feedback_ || now_s - feedback_s_ > rules_.feedback_timeout_s * k) {
      std::snprintf(buf, sizeof buf, "no drive feedback for %.2f s",
                    has_feedback_ ? now_s - feedback_s_ : INFINITY);
      latch(StopCause::FeedbackLost, buf);
    } else if (gate_.last_output().state == GateState::Stale &&
               (stale_since_s_ >= 0 && now_s - stale_since_s_ >= stale_latch_delay_s_)) {
      latch(StopCause::CommandStale, "track speed commands stale: " + gate_.last_output().reason);
    } else if (fence_.enabled && has_pose_ && pose_valid_ &&
               now_s - pose_stamp_s_ <= rules_.nav_timeout_s * k &&
               (!fence_.inside(pose_x_, pose_y_) || !fence_.inside(ahead_x_, ahead_y_))) {
      std::snprintf(buf, sizeof buf,
                    "pose (%.2f, %.2f) m, (%.2f, %.2f) m %.1f s ahead, outside the operating "
                    "region + %.2f m",
                    pose_x_, pose_y_, ahead_x_, ahead_y_, fence_.lookahead_s, fence_.margin_m);
      latch(StopCause::Geofence, buf);
    } else if (fence_.enabled && phase_ == MissionPhase::Running &&
               (!has_pose_ || !pose_valid_ || now_s - pose_stamp_s_ > rules_.nav_timeout_s * k)) {
      latch(StopCause::NavInvalid, "no valid fused pose for the geofence while running");
    } else if (!guidance_armed) {
      authorised_ = false;  // a normal disarm: completed, aborted, disarmed by the operator
    }
  }
  // Arming: a fresh operator command that guidance accepted, not used before, with every peer
  // matched.
  const bool arm_fresh = !authorised_ && arm_cmd_id_ && arm_cmd_id_ != consumed_cmd_id_ &&
                         now_s - arm_issued_s_ <= rules_.command_expiry_s * wall_scale_;
  if (arm_fresh && !unmatched_.empty()) {
    why_ = "arming held: not yet matched on the vehicle: " + unmatched_;
  } else if (arm_fresh && guidance_armed && phase_ != MissionPhase::Paused && status_accepted_ &&
             status_cmd_id_ == *arm_cmd_id_ && fault_.empty() &&
             (!fence_.enabled || (has_pose_ && pose_valid_ && fence_.inside(pose_x_, pose_y_)))) {
    authorised_ = true;
    consumed_cmd_id_ = arm_cmd_id_;
    latched_ = false;
    cause_ = StopCause::None;
    why_.clear();
  }
  if (authorised_ != gate_.armed()) gate_.set_armed(authorised_);
  MotorIoOutput out;
  out.gate = gate_.step(now_s, dt_s);
  if (out.gate.state != GateState::Stale) {
    stale_since_s_ = -1.0;
  } else if (stale_since_s_ < 0) {
    stale_since_s_ = now_s;
  }
  out.armed = authorised_;
  out.latched = latched_;
  out.cause = latched_ ? cause_ : StopCause::None;
  out.reason = latched_ ? why_ : out.gate.reason;
  return out;
}

}  // namespace tp::drive
