#include "station/monitor_model.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace tp::station {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

const char* to_string(HealthLevel h) {
  switch (h) {
    case HealthLevel::Starting:
      return "STARTING";
    case HealthLevel::Ok:
      return "OK";
    case HealthLevel::Warn:
      return "WARN";
    case HealthLevel::Error:
      return "ERROR";
    case HealthLevel::Stopped:
      return "STOPPED";
  }
  return "?";
}

MonitorModel::MonitorModel(const MonitorConfig& config, double start_s)
    : c_(config), start_s_(start_s) {}

void MonitorModel::nav(const NavSample& s, double t_s) {
  nav_ = {s, t_s};
  if (std::isfinite(s.speed_m_s)) speeds_.emplace_back(t_s, s.speed_m_s);
  while (!speeds_.empty() && speeds_.front().first < t_s - c_.eta_window_s) speeds_.pop_front();
}

void MonitorModel::path(const PathSample& s, double t_s) {
  path_ = {s, t_s};
}

void MonitorModel::health(const HealthSample& s, double t_s) {
  health_[s.service] = {s, t_s};
}

void MonitorModel::fix(double t_s) {
  fix_ = {true, t_s};
}

void MonitorModel::gate(GateState g, double t_s) {
  gate_ = {g, t_s};
}

void MonitorModel::link(bool lost, double silent_s) {
  link_lost_ = lost;
  link_silent_s_ = silent_s;
}

std::optional<double> MonitorModel::eta(double t_s) const {
  if (!path_.value || path_.value->state != "running" || !nav_.value ||
      t_s - nav_.at_s > c_.stale_after_s) {
    return std::nullopt;
  }
  double sum = 0;
  int n = 0;
  for (const auto& [at, v] : speeds_) {
    if (at >= t_s - c_.eta_window_s) {
      sum += v;
      ++n;
    }
  }
  if (n == 0 || sum / n < c_.min_eta_speed_m_s) return std::nullopt;
  return path_.value->remaining_m / (sum / n);
}

void MonitorModel::stale(std::vector<std::string>& w, const char* topic, double at_s, bool seen,
                         double t_s) const {
  if (seen && t_s - at_s > c_.stale_after_s) {
    w.push_back(std::string(topic) + " stale: not seen for " + fixed(t_s - at_s, 1) + " s");
  } else if (!seen && t_s - start_s_ > c_.stale_after_s) {
    w.push_back(std::string("no ") + topic + " yet (" + fixed(t_s - start_s_, 1) + " s)");
  }
}

MonitorView MonitorModel::view(double t_s) const {
  MonitorView v;
  auto& w = v.warnings;
  v.eta_s = eta(t_s);

  std::ostringstream veh;
  veh << "vehicle: ";
  if (nav_.value) {
    const NavSample& n = *nav_.value;
    veh << "x " << fixed(n.x_m, 2) << " m, y " << fixed(n.y_m, 2) << " m, heading "
        << fixed(n.yaw_rad * 180 / kPi, 1) << " deg, speed " << fixed(n.speed_m_s, 3)
        << " m/s, fix " << fixed(n.since_fix_s, 1) << " s ago" << (n.valid ? "" : ", INVALID")
        << (t_s - nav_.at_s > c_.stale_after_s ? " (stale)" : "");
    if (!n.valid) w.push_back("navigation invalid (fusion has no usable estimate)");
    if (n.since_fix_s > c_.fix_lost_s)
      w.push_back("lost fix: the last accepted pose fix is " + fixed(n.since_fix_s, 1) +
                  " s old (dead reckoning)");
  } else {
    veh << "no navigation yet";
  }
  v.lines.push_back(veh.str());
  stale(w, "NavState", nav_.at_s, nav_.value.has_value(), t_s);
  if (fix_.value && t_s - fix_.at_s > c_.fix_lost_s)
    w.push_back("lost fix: no PoseFix for " + fixed(t_s - fix_.at_s, 1) + " s");

  std::ostringstream pth;
  pth << "path: ";
  if (path_.value) {
    const PathSample& p = *path_.value;
    pth << (p.mission_id.empty() ? std::string("no mission") : p.mission_id) << " " << p.state
        << ", " << fixed(100 * p.progress, 0) << " %, xte " << std::showpos
        << fixed(p.cross_track_m, 3) << std::noshowpos << " m, remaining "
        << fixed(p.remaining_m, 2) << " m, ETA "
        << (v.eta_s ? fixed(*v.eta_s, 0) + " s" : std::string("--"));
    if (!p.reason.empty()) pth << " (" << p.reason << ")";
    if (p.paused_by_link_loss) w.push_back("failsafe: the vehicle paused the mission: " + p.reason);
    if (p.state == "failed") w.push_back("mission failed: " + p.reason);
  } else {
    pth << "no status yet";
  }
  v.lines.push_back(pth.str());
  if (link_lost_) {
    w.push_back("LINK LOST: no PathStatus from the vehicle for " + fixed(link_silent_s_, 1) + " s");
  } else {
    stale(w, "PathStatus", path_.at_s, path_.value.has_value(), t_s);
  }

  std::ostringstream hl;
  hl << "health:";
  if (health_.empty()) hl << " no Health yet";
  for (const auto& [name, seen] : health_) {
    const HealthSample& h = *seen.value;
    const bool old = t_s - seen.at_s > c_.stale_after_s;
    hl << " " << name << "=" << (old ? "STALE" : to_string(h.level));
    if (old) {
      w.push_back(name + " Health stale: not seen for " + fixed(t_s - seen.at_s, 1) + " s");
    } else if (h.level == HealthLevel::Error || h.level == HealthLevel::Warn) {
      w.push_back(name + " " + to_string(h.level) + (h.error.empty() ? "" : ": " + h.error));
    }
  }
  v.lines.push_back(hl.str());
  if (gate_.value && t_s - gate_.at_s <= c_.stale_after_s) {
    if (*gate_.value == GateState::Stale)
      w.push_back("failsafe: motor_io stopped the tracks (track commands stale)");
    else if (*gate_.value == GateState::Stopping && path_.value && path_.value->state == "running")
      w.push_back("failsafe: motor_io is ramping the tracks to a stop (disarmed)");
  }
  return v;
}

}  // namespace tp::station
