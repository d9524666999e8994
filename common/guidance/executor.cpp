#include "guidance/executor.hpp"

#include <algorithm>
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

const char* to_string(Cause c) {
  switch (c) {
    case Cause::None:
      return "none";
    case Cause::Operator:
      return "operator";
    case Cause::NavLost:
      return "nav lost";
    case Cause::LinkLost:
      return "link lost";
    case Cause::Drive:
      return "drive stopped";
    case Cause::Geofence:
      return "geofence";
    case Cause::Immobilised:
      return "immobilised";
    case Cause::Completed:
      return "completed";
    case Cause::DriveSilent:
      return "drive silent";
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
        {"pause", "fail"})
      .add(p + "immobile_window_s", &immobile_window_s, "s", 1, 3600,
           "window of the immobilisation check (progress and slip)")
      .add(p + "immobile_min_progress", &immobile_min_progress, "-", 0, 1,
           "below this fraction of the commanded travel over the window: immobilised (0: off)")
      .add(p + "immobile_max_slip", &immobile_max_slip, "-", 0.01, 1.0,
           "mean fused track slip above this for the whole window: immobilised (1: off)");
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

void MissionExecutor::set_state(State s, std::string why, Cause cause) {
  state_ = s;
  reason_ = std::move(why);
  cause_ = cause;
  if (s == State::Running) {  // a fresh immobilisation window from here
    win_t_s_ = win_expected_m_ = slip_high_s_ = 0;
    win_along0_m_ = last_status_.along_track_m;
  }
}

bool MissionExecutor::immobilised(double dt_s, double speed_m_s, double along_m, double slip,
                                  std::string* why) {
  win_t_s_ += dt_s;
  win_expected_m_ += std::max(0.0, speed_m_s) * dt_s;
  slip_high_s_ =
      (std::isfinite(slip) && slip > params_.immobile_max_slip) ? slip_high_s_ + dt_s : 0.0;
  std::ostringstream w;
  w.precision(3);
  if (slip_high_s_ >= params_.immobile_window_s) {
    w << "immobilised: track slip " << slip << " above " << params_.immobile_max_slip << " for "
      << slip_high_s_ << " s";
    *why = w.str();
    return true;
  }
  if (win_t_s_ < params_.immobile_window_s) return false;
  const double made = along_m - win_along0_m_;
  const bool stuck =
      win_expected_m_ > 0.05 && made < params_.immobile_min_progress * win_expected_m_;
  if (stuck) {
    w << "immobilised: " << made << " m of progress in " << win_t_s_ << " s where the commanded "
      << "speed gives " << win_expected_m_ << " m (limit " << params_.immobile_min_progress * 100
      << " %)";
    *why = w.str();
  }
  win_t_s_ = win_expected_m_ = 0;  // next window
  win_along0_m_ = along_m;
  return stuck;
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

Result MissionExecutor::command(Command cmd, bool nav_valid, const std::string& unmatched) {
  const std::string name = to_string(cmd);
  const auto refuse = [&](const std::string& why) { return Result{false, name + ": " + why}; };
  if (!unmatched.empty() &&
      (cmd == Command::Arm || cmd == Command::Start || cmd == Command::Resume))
    return refuse("not yet matched on the vehicle: " + unmatched);
  const auto no_op = [&] { return Result{true, name + ": already " + to_string(state_)}; };
  const auto go = [&](State s, const std::string& why) {
    set_state(s, why, s == State::Running ? Cause::None : Cause::Operator);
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
          if (outside_region_) {
            return refuse("outside the operating region");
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
        if (outside_region_) {
          return refuse("outside the operating region");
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
                                 double dt_s, double link_age_s, const StepExtras& extras) {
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
    outside_region_ = extras.region && !extras.region->contains(x_m, y_m);
  }

  if (state_ != State::Running) {
    if (guidance_ && nav_ok) {
      last_status_ = guidance_->peek(x_m, y_m, yaw_rad).status;
    }
    return idle_output(last_status_);
  }
  if (!nav_ok) {
    if (params_.nav_loss_policy == "fail") {
      set_state(State::Failed, "nav lost while running", Cause::NavLost);
    } else {
      set_state(State::Paused, "nav lost while running", Cause::NavLost);
    }
    return idle_output(last_status_);
  }
  if (extras.drive_stopped) {
    set_state(State::Paused, "drive stopped: motor_io latched a fault stop", Cause::Drive);
    return idle_output(last_status_);
  }
  if (extras.drive_silent) {
    set_state(State::Paused, "drive silent: no track odometry from motor_io", Cause::DriveSilent);
    return idle_output(last_status_);
  }
  if (outside_region_) {
    std::ostringstream why;
    why << "geofence: holding at the operating region's boundary " << extras.region->describe()
        << " at (" << x_m << ", " << y_m << ") m";
    set_state(State::Paused, why.str(), Cause::Geofence);
    return idle_output(last_status_);
  }
  if (mission_->link_loss == LinkLossPolicy::Stop && link_age_s > mission_->link_loss_timeout_s) {
    std::ostringstream why;
    why << "link lost: no operator contact for " << link_age_s << " s (timeout "
        << mission_->link_loss_timeout_s << " s)";
    set_state(State::Paused, why.str(), Cause::LinkLost);
    return idle_output(last_status_);
  }
  const GuidanceOutput g = guidance_->update(x_m, y_m, yaw_rad, dt_s);
  last_status_ = g.status;
  if (g.status.complete) {
    set_state(State::Completed, "completed", Cause::Completed);
    return idle_output(last_status_);
  }
  std::string stuck;
  if (immobilised(dt_s, g.reference.speed_m_s, g.status.along_track_m, extras.slip, &stuck)) {
    set_state(State::Failed, stuck, Cause::Immobilised);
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
