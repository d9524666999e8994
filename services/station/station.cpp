#include <cmath>
#include <iomanip>
#include <sstream>
#include <thread>

#include "drive/motor_io_step.hpp"
#include "station/readiness.hpp"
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
      .add(p + "rejoin_after_s", &rejoin_after_s, "s", 0, 600,
           "a wait for guidance this long, or for the vehicle's endpoints with the missing list "
           "unchanged this long, leaves the bus and joins again as a new participant, which "
           "starts discovery (and, secured, the handshakes) afresh; 0: never")
      .add(p + "rejoins", &rejoins, "-", 0, 10,
           "how often one station command or run may join again (station.rejoin_after_s)")
      .add(p + "degraded_cross_track_m", &degraded_cross_track_m, "m", 0.001, 100,
           "run: a completed mission with a larger max cross-track is reported degraded")
      .add(p + "degraded_nav_error_m", &degraded_nav_error_m, "m", 0.001, 100,
           "run: a completed mission with a larger max navigation error (vs truth) is reported "
           "degraded")
      .add(p + "link_timeout_s", &link_timeout_s, "s", 0.2, 600,
           "wall time without PathStatus after which the link counts as lost")
      .add(p + "link_wait_s", &link_wait_s, "s", 1, 86400,
           "run: wall time to wait for a lost link to come back before giving up")
      .add(p + "auto_resume", &auto_resume,
           "run: resume a mission the vehicle paused because of link loss once the link is back "
           "(--resume-after-link-loss)")
      .add(p + "monitor.stale_after_s", &monitor.stale_after_s, "s", 0.1, 3600,
           "monitor: a topic (NavState, PathStatus, a service's Health) not seen this long "
           "(wall time) is stale")
      .add(p + "monitor.fix_lost_s", &monitor.fix_lost_s, "s", 0.1, 3600,
           "monitor: warn of a lost fix when NavState.since_fix_s or the time without a "
           "PoseFix exceeds this")
      .add(p + "monitor.eta_window_s", &monitor.eta_window_s, "s", 0.5, 3600,
           "monitor: ETA = remaining / mean speed over this last wall time");
  feasibility.vehicle.declare(r, "vehicle.");
  feasibility.soil.declare(r, "soil.");
  feasibility.declare(r, p + "feasibility.");
  // Unprefixed, as on the vehicle: one host file sets the same limits and region for both.
  feasibility.limits.declare(r, "mission.", "region.");
}

void StationParams::validate() const {
  tp::params::require(heartbeat_period_s < 5.0,
                      "station: heartbeat_period_s must stay below the shortest link-loss timeout");
  tp::params::require(link_wait_s > link_timeout_s,
                      "station: link_wait_s must be longer than link_timeout_s");
  feasibility.validate();
}

namespace {

void print_findings(const tp::guidance::FeasibilityReport& r, std::ostream& out,
                    const std::string& prefix) {
  for (const auto& f : r.findings) out << prefix << tp::guidance::to_string(f) << "\n";
}

std::string verdict(const tp::guidance::Mission& m, const tp::guidance::FeasibilityReport& r) {
  std::ostringstream o;
  o << "mission '" << m.id << "' (" << m.waypoints.size()
    << " way points): " << (r.feasible() ? "feasible" : "NOT feasible") << ", " << r.errors()
    << " error(s), " << r.warnings() << " warning(s)";
  return o.str();
}

}  // namespace

int validate_mission_file(const std::string& path, const StationParams& p, std::ostream& out) {
  tp::guidance::Mission m;
  try {
    m = tp::guidance::read_mission_file(path);
  } catch (const std::exception& e) {
    out << "error: " << e.what() << "\n";
    return 2;
  }
  const auto r = tp::guidance::check_feasibility(m, p.feasibility);
  print_findings(r, out, "");
  out << verdict(m, r) << std::endl;
  return r.feasible() ? 0 : 1;
}

int check_before_upload(const std::string& path, const StationParams& p, bool force) {
  tp::guidance::Mission m;
  try {
    m = tp::guidance::read_mission_file(path);
  } catch (const std::exception& e) {
    std::cerr << "station: mission rejected before upload: " << e.what() << "\n";
    return 2;
  }
  const auto r = tp::guidance::check_feasibility(m, p.feasibility);
  print_findings(r, std::cerr, "station: ");
  try {
    // The mission limits (region, speed, K*L, link loss) are not the model's predictions: a
    // mission outside them is never sent, --force or not.
    tp::guidance::validate_mission(m, tp::guidance::effective_limits(p.feasibility));
  } catch (const tp::guidance::MissionError& e) {
    std::cerr << "station: mission rejected before upload (outside the mission limits or "
                 "malformed; --force does not send it): "
              << e.what() << "\n";
    return 2;
  }
  if (!r.feasible()) {
    if (!force) {
      std::cerr << "station: " << verdict(m, r)
                << "; not sent (fix it, or send it anyway with --force)\n";
      return 2;
    }
    std::cerr << "station: --force: sending " << verdict(m, r) << "\n";
  } else if (r.warnings() > 0) {
    std::cerr << "station: " << verdict(m, r) << "\n";
  }
  return 0;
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
  return s.state() == msg::MS_PAUSED && s.stop_cause() == msg::STOP_LINK_LOST;
}

Station::Impl::Impl(bus::ServiceContext& c, const StationParams& params)
    : ctx(c), p(params), model(params.monitor, 0.0) {
  auto& b = ctx.bus;
  mission_w = b.writer<msg::Mission>(bus::topic::kMission, bus::qos::kMission);
  cmd_w = b.writer<msg::MissionCommand>(bus::topic::kMissionCommand, bus::qos::kCommands);
  status_r = b.reader<msg::PathStatus>(bus::topic::kPathStatus, bus::qos::kState);
  health_r = b.reader<msg::Health>(bus::topic::kHealth, bus::qos::kDiagnostics);
  nav_r = b.reader<msg::NavState>(bus::topic::kNavState, bus::qos::kState);
  ref_r = b.reader<msg::GuidanceReference>(bus::topic::kGuidanceReference, bus::qos::kState);
  truth_r = b.reader<msg::PlantTruth>(bus::topic::kPlantTruth, bus::qos::kState);
  drive_r = b.reader<msg::TrackOdometry>(bus::topic::kTrackOdometry, bus::qos::kSensors, false);
}

namespace {

HealthLevel level_of(std::uint8_t state) {
  switch (state) {
    case msg::HEALTH_OK:
      return HealthLevel::Ok;
    case msg::HEALTH_WARN:
      return HealthLevel::Warn;
    case msg::HEALTH_ERROR:
      return HealthLevel::Error;
    case msg::HEALTH_STOPPED:
      return HealthLevel::Stopped;
    default:
      return HealthLevel::Starting;
  }
}

}  // namespace

void Station::Impl::watch_vehicle() {
  if (fix_r) return;
  fix_r = ctx.bus.reader<msg::PoseFix>(bus::topic::kPoseFix, bus::qos::kSensors, false);
  odo_r = ctx.bus.reader<msg::TrackOdometry>(bus::topic::kTrackOdometry, bus::qos::kSensors, false);
}

void Station::Impl::feed_nav(const msg::NavState& n) {
  if (n.vehicle_id().to_string() != ctx.bus.vehicle_id()) return;
  NavSample s;
  s.x_m = n.pose().x_m();
  s.y_m = n.pose().y_m();
  s.yaw_rad = n.pose().yaw_rad();
  s.speed_m_s = n.speed_m_s();
  s.since_fix_s = n.since_fix_s();
  s.valid = n.valid();
  model.nav(s, wall_s());
}

void Station::Impl::poll_vehicle() {
  const double t = wall_s();
  if (fix_r) {
    for (auto& f : fix_r->take())
      if (f.vehicle_id().to_string() == ctx.bus.vehicle_id()) model.fix(t);
  }
  if (odo_r) {
    for (auto& o : odo_r->take()) {
      if (o.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
      static const GateState gates[] = {GateState::Disarmed, GateState::Idle, GateState::Active,
                                        GateState::Stale, GateState::Stopping};
      if (o.gate_state() <= msg::GATE_STOPPING) model.gate(gates[o.gate_state()], t);
    }
  }
}

void Station::Impl::poll_health() {
  for (auto& h : health_r->take()) {
    if (h.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
    model.health({h.service().to_string(), level_of(h.state()), h.last_error().to_string()},
                 wall_s());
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
  if (out) {
    vehicle_time.heard(out->hdr().stamp_ns());
    PathSample ps;
    ps.mission_id = out->mission_id().to_string();
    ps.state = bus::mission_state_name(out->state());
    ps.progress = out->progress();
    ps.cross_track_m = out->cross_track_m();
    ps.remaining_m = out->remaining_m();
    ps.reason = out->reason().to_string();
    ps.paused_by_link_loss = paused_by_link_loss(*out);
    model.path(ps, wall_s());
  }
  return out;
}

std::uint32_t Station::Impl::send(std::uint8_t command, const std::string& mission_id,
                                  std::uint32_t resend_id) {
  msg::MissionCommand c;
  c.command(command);
  c.mission_id(mission_id);
  const std::uint32_t id =
      command == msg::CMD_HEARTBEAT ? 0 : (resend_id ? resend_id : next_command_id++);
  c.command_id(id);
  c.status_stamp_ns(static_cast<std::uint64_t>(vehicle_time.last_heard()));
  // Stamped with the issue time on the vehicle's clock: guidance and motor_io expire it.
  cmd_w->publish(c, vehicle_time.now(ctx.clock));
  return id;
}

double Station::Impl::rejoin_after_s() const {
  return ctx.rejoins < p.rejoins ? p.rejoin_after_s : 0.0;
}

bool Station::Impl::wait_guidance() {
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(p.discovery_timeout_s);
  const StalledWait stall(rejoin_after_s(), t0);  // nothing to progress: stalls after the time
  while (!ctx.stop.load()) {
    if (mission_w->matched() >= 1 && cmd_w->matched() >= 1) return true;
    if (stall.stalled(std::chrono::steady_clock::now())) {
      std::ostringstream o;
      o << "no guidance (Mission and MissionCommand readers) after " << p.rejoin_after_s
        << " s (station.rejoin_after_s)";
      throw bus::RejoinBus(o.str());
    }
    if (std::chrono::steady_clock::now() >= until) break;
    std::this_thread::sleep_for(50ms);
  }
  if (!ctx.stop.load())
    std::cerr << "station: no guidance on domain " << ctx.bus.domain_id() << " for vehicle '"
              << ctx.bus.vehicle_id() << "' after " << p.discovery_timeout_s << " s\n";
  return false;
}

std::vector<std::string> Station::Impl::missing_vehicle_endpoints() {
  poll_health();
  VehicleEndpoints e;
  e.command_readers = cmd_w->matched();
  e.mission_readers = mission_w->matched();
  e.status_writers = status_r->matched();
  e.nav_writers = nav_r->matched();
  e.drive_writers = drive_r->matched();
  return station::missing_vehicle_endpoints(
      e, [&](const std::string& s) { return health.count(s) > 0; });
}

bool Station::Impl::wait_vehicle_endpoints(std::uint8_t command) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(p.discovery_timeout_s);
  StalledWait stall(rejoin_after_s(), t0);
  bool refused = false;
  while (!ctx.stop.load()) {
    const auto missing = missing_vehicle_endpoints();
    if (missing.empty()) {
      if (refused)
        std::cerr << "station: every vehicle endpoint matched; sending "
                  << bus::command_name(command) << "\n";
      return true;
    }
    const std::string line = join_missing(missing);
    const auto now = std::chrono::steady_clock::now();
    if (stall.saw(line, now)) {
      std::cerr << "station: " << bus::command_name(command)
                << " refused: not yet matched: " << line << "\n";
      refused = true;
    }
    if (stall.stalled(now)) {
      std::ostringstream o;
      o << bus::command_name(command) << ": still missing " << line << ", unchanged for "
        << p.rejoin_after_s << " s (station.rejoin_after_s)";
      throw bus::RejoinBus(o.str());
    }
    if (now >= until) {
      std::cerr << "station: gave up after " << p.discovery_timeout_s
                << " s (station.discovery_timeout_s): still missing " << line << "\n";
      return false;
    }
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

bool Station::Impl::command_and_wait(std::uint8_t command, const std::string& mission_id) {
  // The vehicle moves on these: only once every vehicle endpoint is there to act and report.
  if (needs_ready_vehicle(command) && !wait_vehicle_endpoints(command)) return false;
  // A command carries its issue time on the vehicle's clock; until the station knows that clock
  // (its bus clock started, or a PathStatus heard) the stamp would be refused as expired.
  if (!vehicle_time.known(ctx.clock)) {
    wait_status([&](const msg::PathStatus&) { return vehicle_time.known(ctx.clock); },
                p.answer_timeout_s);
  }
  // Re-sent (same id, fresh issue time) each second until answered: MissionCommand is volatile,
  // and the station may see the topic matched by motor_io before guidance's reader matches.
  const std::uint32_t id = send(command, mission_id);
  std::optional<msg::PathStatus> s;
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(p.answer_timeout_s);
  while (!s && !ctx.stop.load() && std::chrono::steady_clock::now() < until) {
    s = wait_status([&](const msg::PathStatus& st) { return st.last_command_id() == id; }, 1.0);
    if (!s) send(command, mission_id, id);
  }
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
  const bool arming =
      command == msg::CMD_ARM || command == msg::CMD_START || command == msg::CMD_RESUME;
  return !arming || wait_drive_armed(command, mission_id, id);
}

bool Station::Impl::wait_drive_armed(std::uint8_t command, const std::string& mission_id,
                                     std::uint32_t id) {
  // motor_io arms only on the operator's command itself (it reads MissionCommand as well) and its
  // reader may match later than guidance's: the same command is re-sent each second until
  // motor_io's odometry says it is no longer latched. Guidance takes the repeat as a no-op.
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(p.answer_timeout_s);
  auto next_send = t0 + std::chrono::seconds(1);
  bool seen = false;
  std::uint8_t cause = 0;
  std::uint64_t gen = ctx.bus.notifier().generation();
  while (!ctx.stop.load() && std::chrono::steady_clock::now() < until) {
    // Keep the vehicle's status current while waiting: the next command echoes its stamp, and
    // guidance takes an old echo for a link that has been silent that long (link-loss pause).
    poll_status();
    for (const auto& o : drive_r->take()) {
      if (o.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
      if (!o.latched()) return true;
      seen = true;
      cause = o.stop_cause();
    }
    const auto now = std::chrono::steady_clock::now();
    if (!seen && now - t0 > std::chrono::seconds(3)) {
      std::cerr << "station: no track odometry from motor_io: cannot confirm the drive armed\n";
      return true;
    }
    if (now >= next_send) {
      send(command, mission_id, id);
      next_send = now + std::chrono::seconds(1);
    }
    gen = ctx.bus.notifier().wait(gen, std::chrono::milliseconds(100));
  }
  std::cerr << "station: '" << bus::command_name(command)
            << "' accepted by guidance, but motor_io still holds the tracks ("
            << tp::drive::to_string(static_cast<tp::drive::StopCause>(cause)) << ")\n";
  return false;
}

int Station::Impl::upload(const tp::guidance::Mission& m) {
  // Whoever calls (run, upload, the web page), nothing outside the limits leaves the station.
  try {
    tp::guidance::validate_mission(m, tp::guidance::effective_limits(p.feasibility));
  } catch (const tp::guidance::MissionError& e) {
    std::cerr << "station: mission not sent: " << e.what() << "\n";
    return 2;
  }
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
  s.watch_vehicle();
  std::optional<msg::PathStatus> status;
  LinkWatch link(s.p.link_timeout_s, std::chrono::steady_clock::now());
  while (!s.ctx.stop.load()) {
    std::this_thread::sleep_for(1s);
    s.poll_health();
    for (auto& n : s.nav_r->take()) s.feed_nav(n);
    s.poll_vehicle();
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
    const MonitorView v = s.monitor_view(link.lost(), link.silent_s(wall));
    std::ostringstream out;
    out << std::fixed << std::setprecision(1) << "t=" << time::to_seconds(s.now()) << " s\n";
    for (const auto& l : v.lines) out << "  " << l << "\n";
    for (const auto& w : v.warnings) out << "  WARNING: " << w << "\n";
    std::cout << out.str() << std::flush;
  }
  return 0;
}

}  // namespace tp::station
