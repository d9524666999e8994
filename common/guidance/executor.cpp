#include "guidance/executor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tp::guidance {

const char* to_string(State s) {
  switch (s) {
    case State::Idle:
      return "idle";
    case State::Loaded:
      return "loaded";
    case State::Armed:
      return "armed";
    case State::Running:
      return "running";
    case State::Paused:
      return "paused";
    case State::Completed:
      return "completed";
    case State::Aborted:
      return "aborted";
    case State::Failed:
      return "failed";
  }
  return "?";
}

const char* to_string(Command c) {
  switch (c) {
    case Command::Arm:
      return "arm";
    case Command::Disarm:
      return "disarm";
    case Command::Start:
      return "start";
    case Command::Pause:
      return "pause";
    case Command::Resume:
      return "resume";
    case Command::Abort:
      return "abort";
  }
  return "?";
}

std::optional<Command> parse_command(const std::string& text) {
  for (Command c : {Command::Arm, Command::Disarm, Command::Start, Command::Pause, Command::Resume,
                    Command::Abort}) {
    if (text == to_string(c)) {
      return c;
    }
  }
  return std::nullopt;
}

void ExecutorParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "nav_loss_policy", &nav_loss_policy,
        "on loss of navigation while running: pause (keep progress) or fail (end the run)",
        {"pause", "fail"});
}

void ExecutorParams::validate() const {
  tp::params::require(nav_loss_policy == "pause" || nav_loss_policy == "fail",
                      "mission.nav_loss_policy: '" + nav_loss_policy + "' is not pause or fail");
}

MissionExecutor::MissionExecutor(const GuidanceParams& guidance, const ExecutorParams& params)
    : guidance_params_(guidance), params_(params) {
  guidance_params_.validate();
  params_.validate();
}

void MissionExecutor::set_state(State s, std::string why) {
  state_ = s;
  reason_ = std::move(why);
}

Result MissionExecutor::load(const Mission& mission) {
  if (state_ == State::Running) {
    return {false, "load: mission '" + mission_->id + "' is running (pause or abort it first)"};
  }
  std::unique_ptr<LosGuidance> g;
  try {
    g = std::make_unique<LosGuidance>(mission, guidance_params_);
  } catch (const MissionError& e) {
    return {false, std::string("load: ") + e.what()};
  }
  const Waypoint& w0 = mission.waypoints.front();
  last_status_ = g->peek(w0.x_m, w0.y_m, held_yaw_rad_).status;
  mission_ = mission;
  guidance_ = std::move(g);
  std::ostringstream what;
  what << "loaded mission '" << mission.id << "' (" << mission.waypoints.size() << " way points, "
       << guidance_->path().length_m() << " m, " << to_string(guidance_->law()) << ")";
  set_state(State::Loaded, what.str());
  return {true, reason_};
}

Result MissionExecutor::command(Command cmd, bool nav_valid) {
  const std::string name = to_string(cmd);
  const auto refuse = [&](const std::string& why) { return Result{false, name + ": " + why}; };
  const auto no_op = [&] { return Result{true, name + ": already " + to_string(state_)}; };
  const auto go = [&](State s, const std::string& why) {
    set_state(s, why);
    return Result{true, why};
  };
  switch (cmd) {
    case Command::Arm:
      switch (state_) {
        case State::Idle:
          return refuse("no mission loaded");
        case State::Armed:
          return no_op();
        case State::Running:
          return refuse("mission running");
        case State::Paused:
          return refuse("mission paused (resume, or abort first)");
        default:  // Loaded, Completed, Aborted, Failed: a fresh run from the first way point
          guidance_ = std::make_unique<LosGuidance>(*mission_, guidance_params_);
          return go(State::Armed, "armed");
      }
    case Command::Disarm:
      switch (state_) {
        case State::Idle:
          return refuse("no mission loaded");
        case State::Loaded:
          return Result{true, name + ": already disarmed"};
        case State::Running:
          return refuse("mission running (pause or abort first)");
        default:
          return go(State::Loaded, "disarmed");
      }
    case Command::Start:
      switch (state_) {
        case State::Armed:
          if (!nav_valid) {
            return refuse("no valid navigation yet");
          }
          guidance_->reset_rate_filter();
          return go(State::Running, "started");
        case State::Running:
          return no_op();
        case State::Paused:
          return refuse("paused (use resume)");
        default:
          return refuse("not armed");
      }
    case Command::Pause:
      if (state_ == State::Running) {
        return go(State::Paused, "paused by operator");
      }
      if (state_ == State::Paused) {
        return no_op();
      }
      return refuse("not running");
    case Command::Resume:
      if (state_ == State::Paused) {
        if (!nav_valid) {
          return refuse("no valid navigation");
        }
        guidance_->reset_rate_filter();  // the pause is a gap in psi_d, not a turn
        return go(State::Running, "resumed");
      }
      if (state_ == State::Running) {
        return no_op();
      }
      return refuse("not paused");
    case Command::Abort:
      switch (state_) {
        case State::Armed:
        case State::Running:
        case State::Paused:
          return go(State::Aborted, "aborted by operator");
        case State::Aborted:
          return no_op();
        default:
          return refuse(std::string("nothing to abort (") + to_string(state_) + ")");
      }
  }
  return refuse("unknown command");
}

StepOutput MissionExecutor::idle_output(const Status& status) const {
  StepOutput out;
  out.reference = {0.0, held_yaw_rad_, 0.0};
  out.status = status;
  out.state = state_;
  out.active = false;
  return out;
}

StepOutput MissionExecutor::step(double x_m, double y_m, double yaw_rad, bool nav_valid,
                                 double dt_s, double link_age_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0)) {
    throw std::invalid_argument("mission executor: dt_s must be finite and > 0");
  }
  if (std::isnan(link_age_s)) {  // +inf is allowed: never heard from the operator
    throw std::invalid_argument("mission executor: link_age_s is NaN");
  }
  if (link_age_s < 0) {
    throw std::invalid_argument("mission executor: negative link_age_s");
  }
  const bool nav_ok =
      nav_valid && std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(yaw_rad);
  if (nav_ok) {
    held_yaw_rad_ = wrap_angle_rad(yaw_rad);
  }

  if (state_ != State::Running) {
    if (guidance_ && nav_ok) {
      last_status_ = guidance_->peek(x_m, y_m, yaw_rad).status;
    }
    return idle_output(last_status_);
  }
  if (!nav_ok) {
    if (params_.nav_loss_policy == "fail") {
      set_state(State::Failed, "nav lost while running");
    } else {
      set_state(State::Paused, "nav lost while running");
    }
    return idle_output(last_status_);
  }
  if (mission_->link_loss == LinkLossPolicy::Stop && link_age_s > mission_->link_loss_timeout_s) {
    std::ostringstream why;
    why << "link lost: no operator contact for " << link_age_s << " s (timeout "
        << mission_->link_loss_timeout_s << " s)";
    set_state(State::Paused, why.str());
    return idle_output(last_status_);
  }
  const GuidanceOutput g = guidance_->update(x_m, y_m, yaw_rad, dt_s);
  last_status_ = g.status;
  if (g.status.complete) {
    set_state(State::Completed, "completed");
    return idle_output(last_status_);
  }
  StepOutput out;
  out.reference = g.reference;
  out.status = g.status;
  out.state = state_;
  out.active = true;
  return out;
}

}  // namespace tp::guidance
