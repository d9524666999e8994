#include "station/web.hpp"

#include <httplib.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bus/mission_convert.hpp"
#include "bus/topics.hpp"

namespace tp::station {

namespace msg = tp::msg;
using json = nlohmann::json;
using Steady = std::chrono::steady_clock;

void WebParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "bed_length_m", &bed_length_m, "m", 0, 1000,
        "bed extent along world x drawn on the web map (the paper's bin: 6.0 m); 0: fit the "
        "mission")
      .add(p + "bed_width_m", &bed_width_m, "m", 0, 1000,
           "bed extent along world y drawn on the web map (the paper's bin: 3.7 m); 0: fit the "
           "mission")
      .add(p + "trail_points", &trail_points, "-", 10, 100000,
           "vehicle poses kept in the web map's trail (oldest dropped)")
      .add(p + "trail_spacing_m", &trail_spacing_m, "m", 0.001, 1.0,
           "a trail point every this much travel")
      .add(p + "trail_period_s", &trail_period_s, "s", 0.01, 60,
           "or this much bus time while moving, whichever comes first")
      .add(p + "history_s", &history_s, "s", 5, 36000,
           "bus time of tracking-error history kept for the web chart")
      .add(p + "history_period_s", &history_period_s, "s", 0.01, 10,
           "bus time between tracking-error history samples")
      .add(p + "page_poll_hz", &page_poll_hz, "Hz", 0.2, 20,
           "how often the web page asks for the state")
      .add(p + "stale_s", &stale_s, "s", 0.2, 600,
           "wall time without a sample after which the web page shows data as stale");
}

void WebParams::validate() const {
  tp::params::require((bed_length_m == 0) == (bed_width_m == 0),
                      "station.web: bed_length_m and bed_width_m are both set or both 0 (fit the "
                      "mission)");
}

namespace {

const std::map<std::string, std::uint8_t>& command_names() {
  static const std::map<std::string, std::uint8_t> names = {
      {"arm", msg::CMD_ARM},     {"disarm", msg::CMD_DISARM}, {"start", msg::CMD_START},
      {"pause", msg::CMD_PAUSE}, {"resume", msg::CMD_RESUME}, {"abort", msg::CMD_ABORT}};
  return names;
}

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

double wall_age(Steady::time_point t, Steady::time_point now) {
  return std::chrono::duration<double>(now - t).count();
}

/// JSON number, or null when not finite (JSON has no NaN).
json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json mission_json(const tp::guidance::Mission& m) {
  json wps = json::array();
  for (const auto& w : m.waypoints) wps.push_back({w.x_m, w.y_m, w.speed_m_s});
  json j{{"id", m.id},
         {"description", m.description},
         {"waypoints", wps},
         {"lookahead_m", m.lookahead_m()},
         {"vehicle_length_m", m.vehicle_length_m},
         {"accept_radius_m", m.accept_radius_m}};
  if (m.start) j["start"] = {m.start->x_m, m.start->y_m, m.start->yaw_rad};
  return j;
}

/// A decimated, bounded trail of (x, y) points.
class Trail {
 public:
  void add(double x, double y, time::Nanos t, const WebParams& p) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    if (!pts_.empty()) {
      const double d = std::hypot(x - pts_.back()[0], y - pts_.back()[1]);
      const double dt = time::to_seconds(t - last_t_);
      if (t < last_t_) {
        pts_.clear();  // the bus clock went back: a new simulation
      } else if (d < p.trail_spacing_m && !(dt >= p.trail_period_s && d > 1e-3)) {
        return;
      }
    }
    pts_.push_back({x, y});
    last_t_ = t;
    while (static_cast<int>(pts_.size()) > p.trail_points) pts_.pop_front();
  }
  void clear() { pts_.clear(); }
  json to_json() const {
    json a = json::array();
    for (const auto& q : pts_)
      a.push_back({std::round(q[0] * 1e4) / 1e4, std::round(q[1] * 1e4) / 1e4});
    return a;
  }

 private:
  std::deque<std::array<double, 2>> pts_;
  time::Nanos last_t_ = 0;
};

}  // namespace

struct WebServer::Impl {
  bus::ServiceContext& ctx;
  StationParams sp;
  WebParams wp;

  std::unique_ptr<bus::Writer<msg::MissionCommand>> cmd_w;
  std::unique_ptr<bus::Writer<msg::Mission>> mission_w;
  std::unique_ptr<bus::Reader<msg::PathStatus>> status_r;
  std::unique_ptr<bus::Reader<msg::Health>> health_r;
  std::unique_ptr<bus::Reader<msg::NavState>> nav_r;
  std::unique_ptr<bus::Reader<msg::GuidanceReference>> ref_r;
  std::unique_ptr<bus::Reader<msg::PlantTruth>> truth_r;
  std::unique_ptr<bus::Reader<msg::Mission>> mission_r;

  // Everything below is shared by the HTTP threads and the bus thread: under `m`.
  std::mutex m;
  std::condition_variable changed;  ///< a PathStatus arrived, or stopping
  std::uint64_t status_gen = 0;
  std::optional<msg::NavState> nav;
  Steady::time_point nav_wall;
  std::optional<msg::PlantTruth> truth;
  Steady::time_point truth_wall;
  std::optional<msg::GuidanceReference> ref;
  std::optional<msg::PathStatus> status;
  Steady::time_point status_wall;
  struct HealthSeen {
    msg::Health h;
    Steady::time_point wall;
  };
  std::map<std::string, HealthSeen> health;
  struct BusMission {
    std::optional<tp::guidance::Mission> m;
    std::string error;  ///< why it does not parse (guidance rejects it too)
    std::uint64_t order = 0;
  };
  std::map<std::string, BusMission> bus_missions;
  std::uint64_t mission_order = 0;
  std::optional<tp::guidance::Mission> file_mission;
  Trail trail, truth_trail;
  std::deque<std::array<double, 3>> errors;  ///< bus time [s], cross-track [m], heading [rad]
  std::set<std::uint32_t> pending;
  std::map<std::uint32_t, msg::PathStatus> answers;
  json last_answer;              ///< the last command's answer as the page shows it
  std::uint64_t answer_seq = 0;  ///< numbers the answers, so a page never shows an older one
  std::uint32_t next_command_id =
      static_cast<std::uint32_t>(
          (std::chrono::system_clock::now().time_since_epoch().count() ^ (::getpid() << 16)) &
          0x3fffffff) |
      1u;
  time::Nanos last_heartbeat = -1;
  bool stopping = false;

  httplib::Server svr;
  std::thread http_thread, bus_thread;
  bool started = false;

  Impl(bus::ServiceContext& c, const StationParams& s, const WebParams& w) : ctx(c), sp(s), wp(w) {
    auto& b = ctx.bus;
    cmd_w = b.writer<msg::MissionCommand>(bus::topic::kMissionCommand, bus::qos::kCommands);
    mission_w = b.writer<msg::Mission>(bus::topic::kMission, bus::qos::kMission);
    status_r = b.reader<msg::PathStatus>(bus::topic::kPathStatus, bus::qos::kState, false);
    health_r = b.reader<msg::Health>(bus::topic::kHealth, bus::qos::kDiagnostics, false);
    nav_r = b.reader<msg::NavState>(bus::topic::kNavState, bus::qos::kState, false);
    ref_r =
        b.reader<msg::GuidanceReference>(bus::topic::kGuidanceReference, bus::qos::kState, false);
    truth_r = b.reader<msg::PlantTruth>(bus::topic::kPlantTruth, bus::qos::kState, false);
    mission_r = b.reader<msg::Mission>(bus::topic::kMission, bus::qos::kMission, false);
  }

  bool mine(const std::string& vehicle_id) const { return vehicle_id == ctx.bus.vehicle_id(); }

  /// Sends a command (id 0: heartbeat) under `m`; returns its id.
  std::uint32_t send_locked(std::uint8_t command) {
    msg::MissionCommand c;
    c.command(command);
    c.mission_id("");
    const std::uint32_t id = command == msg::CMD_HEARTBEAT ? 0 : next_command_id++;
    c.command_id(id);
    cmd_w->publish(c, std::max<time::Nanos>(ctx.clock.now(), 0));
    return id;
  }

  // --- bus thread ---------------------------------------------------------------------------
  void bus_loop() {
    // A fixed 40 Hz of wall time, not a wake-up per sample: the page needs no more, and the
    // readers keep the newest samples (a command's answer stays in every later PathStatus).
    while (true) {
      poll();
      std::unique_lock<std::mutex> lk(m);
      if (changed.wait_for(lk, std::chrono::milliseconds(25), [&] { return stopping; })) return;
    }
  }

  void poll() {
    const auto wall = Steady::now();
    auto navs = nav_r->take();
    auto truths = truth_r->take();
    auto refs = ref_r->take();
    auto statuses = status_r->take();
    auto healths = health_r->take();
    auto missions = mission_r->take();
    std::lock_guard<std::mutex> lk(m);
    for (auto& n : navs) {
      if (!mine(n.vehicle_id().to_string())) continue;
      nav = n;
      nav_wall = wall;
      trail.add(n.pose().x_m(), n.pose().y_m(), n.hdr().stamp_ns(), wp);
    }
    for (auto& t : truths) {
      if (!mine(t.vehicle_id().to_string())) continue;
      truth = t;
      truth_wall = wall;
      truth_trail.add(t.pose().x_m(), t.pose().y_m(), t.hdr().stamp_ns(), wp);
    }
    for (auto& r : refs) {
      if (mine(r.vehicle_id().to_string())) ref = r;
    }
    for (auto& h : healths) {
      if (mine(h.vehicle_id().to_string())) health[h.service().to_string()] = {h, wall};
    }
    for (auto& mm : missions) {
      if (!mine(mm.vehicle_id().to_string())) continue;
      BusMission bm;
      bm.order = ++mission_order;
      try {
        bm.m = bus::from_msg(mm);
      } catch (const std::exception& e) {
        bm.error = e.what();
      }
      bus_missions[mm.mission_id().to_string()] = std::move(bm);
    }
    for (auto& s : statuses) {
      if (!mine(s.vehicle_id().to_string())) continue;
      on_status(s);
      status = s;
      status_wall = wall;
      ++status_gen;
    }
    if (!statuses.empty()) changed.notify_all();
    // Heartbeats keep the vehicle's link-loss policy satisfied while this station runs.
    const time::Nanos now = ctx.clock.now();
    if (now >= 0 && (last_heartbeat < 0 || now < last_heartbeat ||
                     now - last_heartbeat >= time::from_seconds(sp.heartbeat_period_s))) {
      send_locked(msg::CMD_HEARTBEAT);
      last_heartbeat = now;
    }
  }

  void on_status(const msg::PathStatus& s) {
    const std::uint32_t id = s.last_command_id();
    if (pending.count(id)) {
      answers[id] = s;
      pending.erase(id);
    }
    const auto prev = status ? status->state() : msg::MS_IDLE;
    const auto st = s.state();
    // A fresh start: the map and the chart show this run only.
    if (st == msg::MS_RUNNING && prev != msg::MS_RUNNING && prev != msg::MS_PAUSED) {
      trail.clear();
      truth_trail.clear();
      errors.clear();
    }
    if (st != msg::MS_RUNNING && st != msg::MS_PAUSED) return;
    const double t = time::to_seconds(s.hdr().stamp_ns());
    if (!errors.empty() && t < errors.back()[0]) errors.clear();
    if (!errors.empty() && t - errors.back()[0] < wp.history_period_s) return;
    errors.push_back({t, s.cross_track_m(), heading_error()});
    while (errors.size() > 1 && errors.back()[0] - errors.front()[0] > wp.history_s)
      errors.pop_front();
  }

  /// Desired heading (GuidanceReference) minus the navigation heading; NaN when guidance does
  /// not steer.
  double heading_error() const {
    if (!ref || !nav || !ref->active()) return std::nan("");
    return wrap(ref->heading_rad() - nav->pose().yaw_rad());
  }

  // --- HTTP side ----------------------------------------------------------------------------
  /// The mission the page draws: the one the vehicle has loaded, else the newest on the bus,
  /// else the --mission file.
  json mission_view() const {
    const std::string loaded = status ? status->mission_id().to_string() : "";
    const BusMission* pick = nullptr;
    if (auto it = bus_missions.find(loaded); !loaded.empty() && it != bus_missions.end())
      pick = &it->second;
    if (!pick) {
      for (const auto& [id, bm] : bus_missions)
        if (bm.m && (!pick || bm.order > pick->order)) pick = &bm;
    }
    if (pick && pick->m) {
      json j = mission_json(*pick->m);
      j["source"] = "bus";
      j["loaded"] = pick->m->id == loaded;
      return j;
    }
    if (file_mission) {
      json j = mission_json(*file_mission);
      j["source"] = "file";
      j["loaded"] = file_mission->id == loaded;
      return j;
    }
    return nullptr;
  }

  json state_json() {
    std::lock_guard<std::mutex> lk(m);
    const auto wall = Steady::now();
    const time::Nanos now = ctx.clock.now();
    json j;
    j["vehicle_id"] = ctx.bus.vehicle_id();
    j["domain"] = ctx.bus.domain_id();
    j["bus_time_s"] = now >= 0 ? json(time::to_seconds(now)) : json(nullptr);
    j["poll_ms"] = static_cast<int>(1000.0 / wp.page_poll_hz);
    j["stale_s"] = wp.stale_s;
    j["mission"] = mission_view();
    if (wp.bed_length_m > 0) {
      j["bed"] = {{"length_m", wp.bed_length_m}, {"width_m", wp.bed_width_m}, {"source", "config"}};
    } else {
      j["bed"] = {{"source", "mission"}};  // the page fits the mission's extent
    }
    if (nav) {
      const auto& p = nav->pose();
      j["nav"] = {{"x_m", num(p.x_m())},
                  {"y_m", num(p.y_m())},
                  {"yaw_rad", num(p.yaw_rad())},
                  {"speed_m_s", num(nav->speed_m_s())},
                  {"yaw_rate_rad_s", num(nav->yaw_rate_rad_s())},
                  {"slip_left", num(nav->slip_left())},
                  {"slip_right", num(nav->slip_right())},
                  {"since_fix_s", num(nav->since_fix_s())},
                  {"valid", nav->valid()},
                  {"stamp_s", time::to_seconds(nav->hdr().stamp_ns())},
                  {"wall_age_s", wall_age(nav_wall, wall)}};
    } else {
      j["nav"] = nullptr;
    }
    if (truth) {
      const auto& p = truth->pose();
      j["truth"] = {{"x_m", num(p.x_m())},
                    {"y_m", num(p.y_m())},
                    {"yaw_rad", num(p.yaw_rad())},
                    {"stamp_s", time::to_seconds(truth->hdr().stamp_ns())},
                    {"wall_age_s", wall_age(truth_wall, wall)}};
    } else {
      j["truth"] = nullptr;
    }
    if (status) {
      const auto& s = *status;
      json eta = nullptr;
      if (s.state() == msg::MS_RUNNING) {
        double v = ref && ref->active() ? ref->speed_m_s() : 0.0;
        if (v < 1e-3 && nav) v = std::abs(nav->speed_m_s());
        if (v > 1e-3) eta = s.remaining_m() / v;
      }
      j["status"] = {{"mission_id", s.mission_id().to_string()},
                     {"state", bus::mission_state_name(s.state())},
                     {"state_code", s.state()},
                     {"segment", s.segment()},
                     {"progress", num(s.progress())},
                     {"remaining_m", num(s.remaining_m())},
                     {"along_track_m", num(s.along_track_m())},
                     {"cross_track_m", num(s.cross_track_m())},
                     {"heading_error_rad", num(heading_error())},
                     {"los", {num(s.los_point().x_m()), num(s.los_point().y_m())}},
                     {"eta_s", eta},
                     {"last_command_id", s.last_command_id()},
                     {"last_command_accepted", s.last_command_accepted()},
                     {"reason", s.reason().to_string()},
                     {"stamp_s", time::to_seconds(s.hdr().stamp_ns())},
                     {"wall_age_s", wall_age(status_wall, wall)}};
      j["link"] = {{"ok", wall_age(status_wall, wall) <= sp.link_timeout_s},
                   {"silent_s", wall_age(status_wall, wall)}};
    } else {
      j["status"] = nullptr;
      j["link"] = {{"ok", false}, {"silent_s", nullptr}};
    }
    json hl = json::array();
    for (const auto& [name, hs] : health) {
      hl.push_back({{"service", name},
                    {"state", bus::health_name(hs.h.state())},
                    {"error", hs.h.last_error().to_string()},
                    {"steps", hs.h.steps()},
                    {"stamp_s", time::to_seconds(hs.h.hdr().stamp_ns())},
                    {"wall_age_s", wall_age(hs.wall, wall)},
                    {"stale", wall_age(hs.wall, wall) > wp.stale_s}});
    }
    j["health"] = hl;
    j["trail"] = trail.to_json();
    j["truth_trail"] = truth_trail.to_json();
    json e = json::array();
    for (const auto& q : errors) e.push_back({q[0], num(q[1]), num(q[2])});
    j["errors"] = e;
    j["last_answer"] = last_answer;
    j["commands"] = {"arm", "start", "pause", "resume", "abort", "disarm"};
    j["can_upload"] = file_mission.has_value();
    return j;
  }

  static void reply(httplib::Response& res, int code, const json& body) {
    res.status = code;
    res.set_header("Cache-Control", "no-store");
    res.set_content(body.dump(), "application/json");
  }

  void handle_command(const std::string& name, httplib::Response& res) {
    const auto it = command_names().find(name);
    if (it == command_names().end()) {
      std::string known;
      for (const auto& [n, c] : command_names()) known += (known.empty() ? "" : "|") + n;
      reply(res, 400,
            {{"accepted", false},
             {"command", name},
             {"error", "unknown command '" + name.substr(0, 64) + "' (one of " + known + ")"}});
      return;
    }
    if (!cmd_w->wait_matched(1, std::chrono::seconds(2))) {
      reply(res, 503,
            {{"accepted", false},
             {"command", name},
             {"error", "no guidance on domain " + std::to_string(ctx.bus.domain_id()) +
                           " for vehicle '" + ctx.bus.vehicle_id() + "'"}});
      return;
    }
    std::unique_lock<std::mutex> lk(m);
    const std::uint32_t id = send_locked(it->second);
    pending.insert(id);
    const bool got = changed.wait_for(lk, std::chrono::duration<double>(sp.answer_timeout_s),
                                      [&] { return stopping || answers.count(id) != 0; });
    pending.erase(id);
    if (!got || !answers.count(id)) {
      std::ostringstream why;
      why << "no answer to '" << name << "' within " << sp.answer_timeout_s << " s";
      last_answer = {{"command", name}, {"id", id}, {"accepted", false}, {"error", why.str()}};
      last_answer["seq"] = ++answer_seq;
      reply(res, 504, last_answer);
      return;
    }
    const msg::PathStatus s = answers[id];
    answers.erase(id);
    last_answer = {{"command", name},
                   {"id", id},
                   {"accepted", s.last_command_accepted()},
                   {"state", bus::mission_state_name(s.state())},
                   {"reason", s.reason().to_string()}};
    std::cerr << "station: web " << name << " "
              << (s.last_command_accepted() ? "accepted" : "refused: " + s.reason().to_string())
              << " (state " << bus::mission_state_name(s.state()) << ")\n";
    last_answer["seq"] = ++answer_seq;
    reply(res, 200, last_answer);
  }

  void handle_upload(httplib::Response& res) {
    std::unique_lock<std::mutex> lk(m);
    if (!file_mission) {
      reply(res, 404, {{"error", "no mission file given (tp-station serve --mission FILE)"}});
      return;
    }
    const tp::guidance::Mission mission = *file_mission;
    lk.unlock();
    if (!mission_w->wait_matched(1, std::chrono::seconds(2))) {
      reply(res, 503, {{"error", "no guidance on domain " + std::to_string(ctx.bus.domain_id())}});
      return;
    }
    msg::Mission out = bus::to_msg(mission);
    lk.lock();
    mission_w->publish(out, std::max<time::Nanos>(ctx.clock.now(), 0));
    // The vehicle's status may say LOADED with this id already (an upload of the same mission
    // again): count only statuses from guidance steps after this one reached it.
    const std::uint64_t after = status_gen + 3;
    const auto ok = [&] {
      if (!status || status_gen < after) return false;
      return (status->mission_id().to_string() == mission.id &&
              status->state() == msg::MS_LOADED) ||
             status->reason().to_string().find("mission '" + mission.id + "' rejected") !=
                 std::string::npos;
    };
    const bool got = changed.wait_for(lk, std::chrono::duration<double>(sp.answer_timeout_s),
                                      [&] { return stopping || ok(); });
    if (!got || !ok()) {
      last_answer = {{"command", "upload"},
                     {"accepted", false},
                     {"error", "guidance did not confirm mission '" + mission.id + "'"}};
      last_answer["seq"] = ++answer_seq;
      reply(res, 504, last_answer);
      return;
    }
    const bool loaded = status->state() == msg::MS_LOADED;
    last_answer = {{"command", "upload"},
                   {"accepted", loaded},
                   {"state", bus::mission_state_name(status->state())},
                   {"reason", loaded ? "" : status->reason().to_string()}};
    last_answer["seq"] = ++answer_seq;
    reply(res, 200, last_answer);
  }

  void routes() {
    for (const auto& a : web_assets()) {
      const WebAsset* asset = &a;
      auto serve = [asset](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-cache");
        res.set_content(asset->body, asset->content_type.c_str());
      };
      svr.Get(a.path, serve);
      if (a.path == "/index.html") svr.Get("/", serve);
    }
    svr.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
      reply(res, 200, state_json());
    });
    svr.Post(R"(/api/command/([^/]*))",
             [this](const httplib::Request& req, httplib::Response& res) {
               handle_command(req.matches[1], res);
             });
    svr.Post("/api/upload",
             [this](const httplib::Request&, httplib::Response& res) { handle_upload(res); });
    svr.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          std::string what = "internal error";
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            what = e.what();
          } catch (...) {
          }
          reply(res, 500, {{"error", what}});
        });
  }
};

WebServer::WebServer(bus::ServiceContext& ctx, const StationParams& station, const WebParams& web)
    : impl_(std::make_unique<Impl>(ctx, station, web)) {
  impl_->routes();
}

WebServer::~WebServer() {
  stop();
}

void WebServer::set_mission_file(const tp::guidance::Mission& m) {
  std::lock_guard<std::mutex> lk(impl_->m);
  impl_->file_mission = m;
}

int WebServer::start(const std::string& bind, int port) {
  Impl& s = *impl_;
  if (s.started) throw std::runtime_error("web server already started");
  // A browser that closes its connection mid-answer must not end the station.
  std::signal(SIGPIPE, SIG_IGN);
  int bound = port;
  if (port == 0) {
    bound = s.svr.bind_to_any_port(bind);
    if (bound <= 0) throw std::runtime_error("cannot bind " + bind + " to any port");
  } else if (!s.svr.bind_to_port(bind, port)) {
    throw std::runtime_error("cannot bind " + bind + ":" + std::to_string(port) +
                             " (in use, or not an address of this host)");
  }
  s.started = true;
  s.bus_thread = std::thread([&s] { s.bus_loop(); });
  s.http_thread = std::thread([&s] { s.svr.listen_after_bind(); });
  return bound;
}

void WebServer::stop() {
  Impl& s = *impl_;
  if (!s.started) return;
  {
    std::lock_guard<std::mutex> lk(s.m);
    s.stopping = true;
  }
  s.changed.notify_all();
  s.svr.stop();
  if (s.http_thread.joinable()) s.http_thread.join();
  if (s.bus_thread.joinable()) s.bus_thread.join();
  s.started = false;
}

int WebServer::serve(const std::string& bind, int port) {
  int bound = 0;
  try {
    bound = start(bind, port);
  } catch (const std::exception& e) {
    std::cerr << "station: web: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "station: serving http://" << bind << ":" << bound << "/ (Ctrl-C stops)"
            << std::endl;
  while (!impl_->ctx.stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stop();
  return 0;
}

}  // namespace tp::station
