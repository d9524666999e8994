#include <cmath>
#include <iomanip>
#include <sstream>
#include <thread>

#include "station/station_impl.hpp"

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
           "wall time to wait for guidance to appear")
      .add(p + "link_timeout_s", &link_timeout_s, "s", 0.2, 600,
           "wall time without PathStatus after which the link counts as lost")
      .add(p + "link_wait_s", &link_wait_s, "s", 1, 86400,
           "run: wall time to wait for a lost link to come back before giving up")
      .add(p + "auto_resume", &auto_resume,
           "run: resume a mission the vehicle paused because of link loss once the link is back "
           "(--resume-after-link-loss)");
}

void StationParams::validate() const {
  tp::params::require(heartbeat_period_s < 5.0,
                      "station: heartbeat_period_s must stay below the shortest link-loss timeout");
  tp::params::require(link_wait_s > link_timeout_s,
                      "station: link_wait_s must be longer than link_timeout_s");
}

std::string describe(const msg::PathStatus& s) {
  std::ostringstream o;
  const std::string id = s.mission_id().to_string();
  o << std::fixed << (id.empty() ? std::string("no mission") : "mission '" + id + "'") << " "
    << bus::mission_state_name(s.state()) << ", progress " << std::setprecision(0)
    << 100 * s.progress() << " %, cross-track " << std::setprecision(3) << s.cross_track_m()
    << " m, remaining " << std::setprecision(2) << s.remaining_m() << " m";
  if (!s.reason().to_string().empty()) o << " (" << s.reason().to_string() << ")";
  return o.str();
}

bool paused_by_link_loss(const msg::PathStatus& s) {
  return s.state() == msg::MS_PAUSED && s.reason().to_string().rfind("link lost", 0) == 0;
}

Station::Impl::Impl(bus::ServiceContext& c, const StationParams& params) : ctx(c), p(params) {
  auto& b = ctx.bus;
  mission_w = b.writer<msg::Mission>(bus::topic::kMission, bus::qos::kMission);
  cmd_w = b.writer<msg::MissionCommand>(bus::topic::kMissionCommand, bus::qos::kCommands);
  status_r = b.reader<msg::PathStatus>(bus::topic::kPathStatus, bus::qos::kState);
  health_r = b.reader<msg::Health>(bus::topic::kHealth, bus::qos::kDiagnostics);
  nav_r = b.reader<msg::NavState>(bus::topic::kNavState, bus::qos::kState);
  ref_r = b.reader<msg::GuidanceReference>(bus::topic::kGuidanceReference, bus::qos::kState);
  truth_r = b.reader<msg::PlantTruth>(bus::topic::kPlantTruth, bus::qos::kState);
}

void Station::Impl::poll_health() {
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

std::optional<msg::PathStatus> Station::Impl::poll_status() {
  std::optional<msg::PathStatus> out;
  for (auto& s : status_r->take()) {
    if (s.vehicle_id().to_string() == ctx.bus.vehicle_id()) out = s;
  }
  return out;
}

std::uint32_t Station::Impl::send(std::uint8_t command, const std::string& mission_id) {
  msg::MissionCommand c;
  c.command(command);
  c.mission_id(mission_id);
  const std::uint32_t id = command == msg::CMD_HEARTBEAT ? 0 : next_command_id++;
  c.command_id(id);
  cmd_w->publish(c, now());
  return id;
}

bool Station::Impl::wait_guidance() {
  const auto t = std::chrono::milliseconds(static_cast<int>(p.discovery_timeout_s * 1000));
  if (!mission_w->wait_matched(1, t) || !cmd_w->wait_matched(1, t)) {
    std::cerr << "station: no guidance on domain " << ctx.bus.domain_id() << " for vehicle '"
              << ctx.bus.vehicle_id() << "' after " << p.discovery_timeout_s << " s\n";
    return false;
  }
  return true;
}

bool Station::Impl::command_and_wait(std::uint8_t command, const std::string& mission_id) {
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

int Station::Impl::upload(const tp::guidance::Mission& m) {
  if (!wait_guidance()) return 3;
  msg::Mission out = bus::to_msg(m);
  mission_w->publish(out, now());
  auto s = wait_status(
      [&](const msg::PathStatus& st) {
        return (st.mission_id().to_string() == m.id && st.state() == msg::MS_LOADED) ||
               st.reason().to_string().find("mission '" + m.id + "' rejected") != std::string::npos;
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

int Station::monitor() {
  Impl& s = *impl_;
  std::optional<msg::NavState> nav;
  std::optional<msg::PathStatus> status;
  LinkWatch link(s.p.link_timeout_s, std::chrono::steady_clock::now());
  while (!s.ctx.stop.load()) {
    std::this_thread::sleep_for(1s);
    s.poll_health();
    for (auto& n : s.nav_r->take()) nav = n;
    const auto st = s.poll_status();
    if (st) status = st;
    const auto wall = std::chrono::steady_clock::now();
    const auto event = link.update(st.has_value(), wall);
    if (event == LinkWatch::Event::Lost) {
      std::cerr << "station: link lost: no status from vehicle '" << s.ctx.bus.vehicle_id()
                << "' for " << std::fixed << std::setprecision(1) << link.silent_s(wall) << " s\n";
    } else if (event == LinkWatch::Event::Back) {
      std::cerr << "station: link back after " << std::fixed << std::setprecision(1)
                << link.last_outage_s() << " s: " << describe(*status) << "\n";
    }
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
    if (link.lost())
      line << std::setprecision(0) << "  LINK LOST (no status for " << link.silent_s(wall) << " s)";
    std::cout << line.str() << std::endl;
  }
  return 0;
}

}  // namespace tp::station
