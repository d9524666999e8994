#include "drive/command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tp::drive {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void DriveLimits::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "max_speed_rad_s", &max_speed_rad_s, "rad/s", 0.01, 1000.0,
        "sprocket speed limit; both tracks scale together above it")
      .add(p + "max_accel_rad_s2", &max_accel_rad_s2, "rad/s^2", 0.01, 1e4,
           "sprocket acceleration limit while following commands")
      .add(p + "command_timeout_s", &command_timeout_s, "s", 0.001, 60.0,
           "a command older than this is stale and the tracks ramp to zero")
      .add(p + "stop_decel_rad_s2", &stop_decel_rad_s2, "rad/s^2", 0.01, 1e4,
           "deceleration of a stop on disarm or stale command");
}

void DriveLimits::validate() const {
  const std::pair<const char*, double> fields[] = {{"max_speed_rad_s", max_speed_rad_s},
                                                   {"max_accel_rad_s2", max_accel_rad_s2},
                                                   {"command_timeout_s", command_timeout_s},
                                                   {"stop_decel_rad_s2", stop_decel_rad_s2}};
  for (const auto& [name, v] : fields) {
    tp::params::require(std::isfinite(v) && v > 0,
                        std::string("drive: ") + name + " must be finite and > 0, got " + num(v));
  }
}

const char* to_string(GateState s) {
  switch (s) {
    case GateState::Disarmed:
      return "Disarmed";
    case GateState::Idle:
      return "Idle";
    case GateState::Active:
      return "Active";
    case GateState::Stale:
      return "Stale";
    case GateState::Stopping:
      return "Stopping";
  }
  return "?";
}

CommandGate::CommandGate(const DriveLimits& limits) : limits_(limits) {
  limits_.validate();
}

void CommandGate::set_armed(bool armed) {
  if (armed && !armed_) {
    has_command_ = false;  // only commands sent after arming may move the tracks
    has_arm_now_ = has_now_;
    arm_now_s_ = last_now_s_;
  }
  armed_ = armed;
}

CommandVerdict CommandGate::on_command(double left_rad_s, double right_rad_s, double stamp_s) {
  if (!armed_) return {false, "disarmed"};
  if (!std::isfinite(left_rad_s) || !std::isfinite(right_rad_s)) {
    return {false, "track speed is not finite"};
  }
  if (!std::isfinite(stamp_s)) return {false, "stamp is not finite"};
  if (has_stamp_ && stamp_s < cmd_stamp_s_) {
    return {false, "stamp " + num(stamp_s) + " s is older than the last accepted " +
                       num(cmd_stamp_s_) + " s"};
  }
  if (has_arm_now_ && stamp_s < arm_now_s_) {
    return {false,
            "stamp " + num(stamp_s) + " s is from before arming at " + num(arm_now_s_) + " s"};
  }
  if (has_now_ && stamp_s > last_now_s_ + limits_.command_timeout_s * timeout_scale_) {
    return {false,
            "stamp " + num(stamp_s) + " s is in the future (now " + num(last_now_s_) + " s)"};
  }
  has_command_ = true;
  has_stamp_ = true;
  cmd_left_rad_s_ = left_rad_s;
  cmd_right_rad_s_ = right_rad_s;
  cmd_stamp_s_ = stamp_s;
  return {true, ""};
}

void CommandGate::ramp_towards(double left_rad_s, double right_rad_s, double max_change_rad_s) {
  const double dl = left_rad_s - out_.left_rad_s;
  const double dr = right_rad_s - out_.right_rad_s;
  const double change = std::max(std::abs(dl), std::abs(dr));
  if (change <= max_change_rad_s) {
    out_.left_rad_s = left_rad_s;
    out_.right_rad_s = right_rad_s;
    return;
  }
  const double scale = max_change_rad_s / change;  // change > 0 here
  out_.left_rad_s += dl * scale;
  out_.right_rad_s += dr * scale;
}

GateOutput CommandGate::step(double now_s, double dt_s) {
  if (!std::isfinite(now_s) || !std::isfinite(dt_s) || dt_s < 0) {
    out_.reason = "invalid time (now_s " + num(now_s) + ", dt_s " + num(dt_s) + "): output held";
    return out_;
  }
  has_now_ = true;
  last_now_s_ = now_s;
  const double stop_step = limits_.stop_decel_rad_s2 * dt_s;

  if (!armed_) {
    ramp_towards(0.0, 0.0, stop_step);
    const bool stopped = out_.left_rad_s == 0.0 && out_.right_rad_s == 0.0;
    out_.state = stopped ? GateState::Disarmed : GateState::Stopping;
    out_.enable = !stopped;
    out_.reason = "disarmed";
    return out_;
  }
  out_.enable = true;
  if (!has_command_) {
    ramp_towards(0.0, 0.0, stop_step);  // may still be moving if re-armed while stopping
    out_.state = GateState::Idle;
    out_.reason = "no command since arming";
    return out_;
  }
  const double age_s = now_s - cmd_stamp_s_;
  if (age_s > limits_.command_timeout_s * timeout_scale_) {
    ramp_towards(0.0, 0.0, stop_step);
    out_.state = GateState::Stale;
    out_.reason = "command stale: age " + num(age_s) + " s > timeout " +
                  num(limits_.command_timeout_s * timeout_scale_) + " s";
    return out_;
  }

  double left = cmd_left_rad_s_;
  double right = cmd_right_rad_s_;
  std::string reason;
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > limits_.max_speed_rad_s) {
    const double scale = limits_.max_speed_rad_s / peak;
    left *= scale;
    right *= scale;
    reason = "speed clamped to " + num(limits_.max_speed_rad_s) + " rad/s";
  }
  ramp_towards(left, right, limits_.max_accel_rad_s2 * dt_s);
  if (out_.left_rad_s != left || out_.right_rad_s != right) {
    reason += (reason.empty() ? "" : "; ") + std::string("acceleration limited");
  }
  out_.state = GateState::Active;
  out_.reason = reason;
  return out_;
}

}  // namespace tp::drive
