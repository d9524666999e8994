#include "station/station.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "bus/mission_convert.hpp"
#include "bus/topics.hpp"
#include "guidance/path.hpp"

namespace tp::station {

using namespace std::chrono_literals;
namespace msg = tp::msg;

void StationParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "progress_period_s", &progress_period_s, "s", 0.1, 3600,
        "bus time between progress lines")
      .add(p + "heartbeat_period_s", &heartbeat_period_s, "s", 0.05, 60,
           "bus time between heartbeats")
      .add(p + "answer_timeout_s", &answer_timeout_s, "s", 0.5, 600,
           "wall time to wait for an answer")
      .add(p + "run_timeout_factor", &run_timeout_factor, "-", 1.0, 100,
           "give up after this x (path length / mean speed) + 60 s of bus time")
      .add(p + "discovery_timeout_s", &discovery_timeout_s, "s", 1, 600,
           "wall time to wait for guidance to appear");
}

void StationParams::validate() const {
  tp::params::require(heartbeat_period_s < 5.0,
                      "station: heartbeat_period_s must stay below the shortest link-loss timeout");
}

struct Station::Impl {
  bus::ServiceContext& ctx;
  StationParams p;
  std::unique_ptr<bus::Writer<msg::Mission>> mission_w;
  std::unique_ptr<bus::Writer<msg::MissionCommand>> cmd_w;
  std::unique_ptr<bus::Reader<msg::PathStatus>> status_r;
  std::unique_ptr<bus::Reader<msg::Health>> health_r;
  std::unique_ptr<bus::Reader<msg::NavState>> nav_r;
  std::unique_ptr<bus::Reader<msg::GuidanceReference>> ref_r;
  std::unique_ptr<bus::Reader<msg::PlantTruth>> truth_r;
  std::map<std::string, msg::Health> health;
  // Ids differ between station runs (several may talk to one vehicle over a mission), so an
  // answer to an earlier run's command is never taken for ours.
  std::uint32_t next_command_id =
      static_cast<std::uint32_t>(
          (std::chrono::system_clock::now().time_since_epoch().count() ^ (::getpid() << 16)) &
          0x3fffffff) |
      1u;

  Impl(bus::ServiceContext& c, const StationParams& params) : ctx(c), p(params) {
    auto& b = ctx.bus;
    mission_w = b.writer<msg::Mission>(bus::topic::kMission, bus::qos::kMission);
    cmd_w = b.writer<msg::MissionCommand>(bus::topic::kMissionCommand, bus::qos::kCommands);
    status_r = b.reader<msg::PathStatus>(bus::topic::kPathStatus, bus::qos::kState);
    health_r = b.reader<msg::Health>(bus::topic::kHealth, bus::qos::kDiagnostics);
    nav_r = b.reader<msg::NavState>(bus::topic::kNavState, bus::qos::kState);
    ref_r = b.reader<msg::GuidanceReference>(bus::topic::kGuidanceReference, bus::qos::kState);
    truth_r = b.reader<msg::PlantTruth>(bus::topic::kPlantTruth, bus::qos::kState);
  }

  time::Nanos now() const { return std::max<time::Nanos>(ctx.clock.now(), 0); }

  void poll_health() {
    for (auto& h : health_r->take()) {
      if (h.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
      auto it = health.find(h.service().to_string());
      const bool changed = it == health.end() || it->second.state() != h.state() ||
                           it->second.last_error().to_string() != h.last_error().to_string();
      if (changed && (h.state() != msg::HEALTH_OK || it != health.end())) {
        std::cerr << "station: health " << h.service().to_string() << " "
                  << bus::health_name(h.state())
                  << (h.last_error().to_string().empty() ? "" : ": " + h.last_error().to_string())
                  << "\n";
      }
      health[h.service().to_string()] = h;
    }
  }

  /// Newest PathStatus of our vehicle seen during this call, if any.
  std::optional<msg::PathStatus> poll_status() {
    std::optional<msg::PathStatus> out;
    for (auto& s : status_r->take()) {
      if (s.vehicle_id().to_string() == ctx.bus.vehicle_id()) out = s;
    }
    return out;
  }

  template <class Pred>
  std::optional<msg::PathStatus> wait_status(Pred pred, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::uint64_t seen = ctx.bus.notifier().generation();
    while (!ctx.stop.load() && std::chrono::steady_clock::now() < until) {
      poll_health();
      if (auto s = poll_status(); s && pred(*s)) return s;
      seen = ctx.bus.notifier().wait(seen, 100ms);
    }
    return std::nullopt;
  }

  std::uint32_t send(std::uint8_t command, const std::string& mission_id) {
    msg::MissionCommand c;
    c.command(command);
    c.mission_id(mission_id);
    const std::uint32_t id = command == msg::CMD_HEARTBEAT ? 0 : next_command_id++;
    c.command_id(id);
    cmd_w->publish(c, now());
    return id;
  }

  bool wait_guidance() {
    const auto t = std::chrono::milliseconds(static_cast<int>(p.discovery_timeout_s * 1000));
    if (!mission_w->wait_matched(1, t) || !cmd_w->wait_matched(1, t)) {
      std::cerr << "station: no guidance on domain " << ctx.bus.domain_id() << " for vehicle '"
                << ctx.bus.vehicle_id() << "' after " << p.discovery_timeout_s << " s\n";
      return false;
    }
    return true;
  }

  /// Sends a command and waits for guidance to answer it; prints the refusal reason.
  bool command_and_wait(std::uint8_t command, const std::string& mission_id) {
    const std::uint32_t id = send(command, mission_id);
    auto s = wait_status([&](const msg::PathStatus& st) { return st.last_command_id() == id; },
                         p.answer_timeout_s);
    if (!s) {
      std::cerr << "station: no answer to '" << bus::command_name(command) << "' within "
                << p.answer_timeout_s << " s\n";
      return false;
    }
    if (!s->last_command_accepted()) {
      std::cerr << "station: '" << bus::command_name(command)
                << "' refused: " << s->reason().to_string() << "\n";
      return false;
    }
    std::cerr << "station: " << bus::command_name(command) << " accepted (state "
              << bus::mission_state_name(s->state()) << ")\n";
    return true;
  }

  int upload(const tp::guidance::Mission& m) {
    if (!wait_guidance()) return 3;
    msg::Mission out = bus::to_msg(m);
    mission_w->publish(out, now());
    auto s = wait_status(
        [&](const msg::PathStatus& st) {
          return (st.mission_id().to_string() == m.id && st.state() == msg::MS_LOADED) ||
                 st.reason().to_string().find("mission '" + m.id + "' rejected") !=
                     std::string::npos;
        },
        p.answer_timeout_s);
    if (!s) {
      std::cerr << "station: guidance did not confirm mission '" << m.id << "'\n";
      return 3;
    }
    if (s->state() != msg::MS_LOADED || s->mission_id().to_string() != m.id) {
      std::cerr << "station: " << s->reason().to_string() << "\n";
      return 3;
    }
    std::cerr << "station: mission '" << m.id << "' loaded (" << m.waypoints.size()
              << " way points)\n";
    return 0;
  }
};

Station::Station(bus::ServiceContext& ctx, const StationParams& params)
    : impl_(std::make_unique<Impl>(ctx, params)) {}
Station::~Station() = default;

int Station::upload(const tp::guidance::Mission& mission) {
  return impl_->upload(mission);
}

int Station::command(const std::string& name) {
  static const std::map<std::string, std::uint8_t> names = {
      {"arm", msg::CMD_ARM},     {"disarm", msg::CMD_DISARM}, {"start", msg::CMD_START},
      {"pause", msg::CMD_PAUSE}, {"resume", msg::CMD_RESUME}, {"abort", msg::CMD_ABORT}};
  if (!impl_->wait_guidance()) return 3;
  return impl_->command_and_wait(names.at(name), "") ? 0 : 3;
}

int Station::run_mission(const tp::guidance::Mission& m, const std::string& out_dir) {
  Impl& s = *impl_;
  if (int rc = s.upload(m); rc != 0) return rc;
  if (!s.command_and_wait(msg::CMD_ARM, m.id)) return 3;
  if (!s.command_and_wait(msg::CMD_START, m.id)) {
    s.send(msg::CMD_DISARM, m.id);
    return 3;
  }
  const tp::guidance::Path path(m.waypoints);
  double mean_speed = 0;
  for (const auto& w : m.waypoints) mean_speed += w.speed_m_s / m.waypoints.size();
  const double limit_s =
      s.p.run_timeout_factor * path.length_m() / std::max(mean_speed, 0.01) + 60.0;
  const time::Nanos t0 = s.now();
  time::Nanos next_progress = t0, next_heartbeat = t0;
  std::vector<tp::eval::RunSample> samples;
  std::optional<msg::NavState> nav;
  std::optional<msg::GuidanceReference> ref;
  std::optional<msg::PathStatus> status;
  std::string outcome = "stopped";
  auto last_clock_move = std::chrono::steady_clock::now();
  time::Nanos last_now = s.now();
  std::uint64_t seen = s.ctx.bus.notifier().generation();
  while (!s.ctx.stop.load()) {
    seen = s.ctx.bus.notifier().wait(seen, 50ms);
    const time::Nanos now = s.now();
    s.poll_health();
    for (auto& n : s.nav_r->take()) nav = n;
    for (auto& r : s.ref_r->take()) ref = r;
    if (auto st = s.poll_status()) status = st;
    const bool have_truth = s.truth_r->matched() > 0;
    auto record = [&](double x, double y, double yaw, double v, double sl, double sr,
                      time::Nanos stamp) {
      tp::eval::RunSample r;
      r.t_s = time::to_seconds(stamp - t0);
      r.x_m = x;
      r.y_m = y;
      r.yaw_rad = yaw;
      r.speed_m_s = v;
      r.slip_left = sl;
      r.slip_right = sr;
      r.desired_heading_rad = ref ? ref->heading_rad() : yaw;
      r.desired_speed_m_s = ref ? ref->speed_m_s() : 0;
      r.est_x_m = nav ? nav->pose().x_m() : x;
      r.est_y_m = nav ? nav->pose().y_m() : y;
      if (r.t_s >= 0) samples.push_back(r);
    };
    if (have_truth) {
      for (auto& t : s.truth_r->take()) {
        record(t.pose().x_m(), t.pose().y_m(), t.pose().yaw_rad(), t.vx_m_s(), t.slip_left(),
               t.slip_right(), t.hdr().stamp_ns());
      }
    } else if (nav) {
      record(nav->pose().x_m(), nav->pose().y_m(), nav->pose().yaw_rad(), nav->speed_m_s(),
             nav->slip_left(), nav->slip_right(), nav->hdr().stamp_ns());
    }
    if (now >= next_heartbeat) {
      s.send(msg::CMD_HEARTBEAT, m.id);
      next_heartbeat = now + time::from_seconds(s.p.heartbeat_period_s);
    }
    if (status && now >= next_progress) {
      std::cerr << std::fixed << std::setprecision(1) << "station: t=" << time::to_seconds(now - t0)
                << " s  " << bus::mission_state_name(status->state()) << "  progress "
                << std::setprecision(0) << 100 * status->progress() << " %  segment "
                << status->segment() << "  cross-track " << std::setprecision(3)
                << status->cross_track_m() << " m  remaining " << std::setprecision(2)
                << status->remaining_m() << " m\n";
      next_progress = now + time::from_seconds(s.p.progress_period_s);
    }
    if (status && status->mission_id().to_string() == m.id) {
      const auto st = status->state();
      if (st == msg::MS_COMPLETED || st == msg::MS_ABORTED || st == msg::MS_FAILED) {
        outcome = bus::mission_state_name(st);
        if (st != msg::MS_COMPLETED)
          std::cerr << "station: mission " << outcome << ": " << status->reason().to_string()
                    << "\n";
        break;
      }
    }
    if (time::to_seconds(now - t0) > limit_s) {
      outcome = "timeout";
      std::cerr << "station: mission not finished after " << limit_s << " s; aborting\n";
      s.send(msg::CMD_ABORT, m.id);
      break;
    }
    if (now != last_now) {
      last_now = now;
      last_clock_move = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_clock_move > 15s) {
      outcome = "clock stopped";
      std::cerr << "station: the bus clock has not moved for 15 s (is the plant running?)\n";
      break;
    }
  }
  s.command_and_wait(msg::CMD_DISARM, m.id);
  const auto summary = tp::eval::evaluate(m, samples, outcome);
  std::cout << tp::eval::format_summary(summary) << std::endl;
  if (!out_dir.empty()) {
    tp::eval::write_run_files(out_dir, m, samples, summary);
    std::cout << "station: wrote " << out_dir
              << "/summary.json, trajectory.csv, trajectory.png, history.png" << std::endl;
  }
  return outcome == "completed" ? 0 : 4;
}

int Station::monitor() {
  Impl& s = *impl_;
  std::optional<msg::NavState> nav;
  std::optional<msg::PathStatus> status;
  while (!s.ctx.stop.load()) {
    std::this_thread::sleep_for(1s);
    s.poll_health();
    for (auto& n : s.nav_r->take()) nav = n;
    if (auto st = s.poll_status()) status = st;
    std::ostringstream line;
    line << std::fixed << std::setprecision(2) << "t=" << time::to_seconds(s.now()) << " s";
    if (status) {
      line << "  " << status->mission_id() << " " << bus::mission_state_name(status->state()) << " "
           << std::setprecision(0) << 100 * status->progress() << "%" << std::setprecision(3)
           << " xte " << status->cross_track_m() << " m";
    }
    if (nav) {
      line << std::setprecision(2) << "  pose (" << nav->pose().x_m() << ", " << nav->pose().y_m()
           << ", " << std::setprecision(0) << nav->pose().yaw_rad() * 180 / M_PI << " deg)"
           << (nav->valid() ? "" : " INVALID");
    }
    for (const auto& [name, h] : s.health)
      line << "  " << name << ":" << bus::health_name(h.state());
    std::cout << line.str() << std::endl;
  }
  return 0;
}

}  // namespace tp::station
