#include "station/web.hpp"

#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bus/bus_clock.hpp"
#include "bus/mission_convert.hpp"
#include "bus/topics.hpp"
#include "station/readiness.hpp"
#include "station/web/guard.hpp"
#include "station/web/view.hpp"

namespace tp::station {

namespace msg = tp::msg;
using json = nlohmann::json;
using web::check;
using web::heading_error;
using web::HealthSeen;
using web::MissionPtr;
using web::Rejects;
using web::Snapshot;
using web::Steady;
using web::text;
using web::Trail;

namespace {

/// CPU time of the calling thread [ms].
double thread_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

const std::map<std::string, std::uint8_t>& command_names() {
  static const std::map<std::string, std::uint8_t> names = {
      {"arm", msg::CMD_ARM},     {"disarm", msg::CMD_DISARM}, {"start", msg::CMD_START},
      {"pause", msg::CMD_PAUSE}, {"resume", msg::CMD_RESUME}, {"abort", msg::CMD_ABORT}};
  return names;
}

constexpr std::size_t kMaxPending = 4;     ///< commands and uploads waiting for an answer
constexpr std::size_t kMaxAnswers = 16;    ///< answers kept for the page
constexpr std::size_t kMaxServices = 64;   ///< Health keys kept (a forger could make more)
constexpr std::size_t kMaxMissions = 16;   ///< Mission ids kept
constexpr std::size_t kMaxErrors = 50000;  ///< error history samples, whatever the parameters
constexpr std::size_t kMaxLogged = 200;    ///< once-per-reason log lines

}  // namespace

struct WebServer::Impl {
  bus::ServiceContext& ctx;
  StationParams sp;
  WebParams wp;
  web::AuthConfig auth;
  std::unique_ptr<web::RequestGuard> guard;  ///< set by start() before the HTTP thread runs

  // Writers are used by the HTTP workers and the bus thread: under `pub_m`, never under `m`.
  std::mutex pub_m;
  std::unique_ptr<bus::Writer<msg::MissionCommand>> cmd_w;
  bus::VehicleTime vehicle_time;  ///< the vehicle's clock, for stamping commands
  std::unique_ptr<bus::Writer<msg::Mission>> mission_w;
  std::unique_ptr<bus::Reader<msg::PathStatus>> status_r;
  std::unique_ptr<bus::Reader<msg::Health>> health_r;
  std::unique_ptr<bus::Reader<msg::NavState>> nav_r;
  std::unique_ptr<bus::Reader<msg::GuidanceReference>> ref_r;
  std::unique_ptr<bus::Reader<msg::PlantTruth>> truth_r;
  std::unique_ptr<bus::Reader<msg::Mission>> mission_r;
  /// Never read: its match count tells whether motor_io's odometry reaches the station.
  std::unique_ptr<bus::Reader<msg::TrackOdometry>> drive_r;

  struct BusMission {
    MissionPtr m;
    std::string error;  ///< why it does not parse (guidance rejects it too)
    std::uint64_t order = 0;
  };
  /// A command or upload sent, waiting for the vehicle's answer.
  struct Pending {
    std::string name;          ///< "arm", ..., "upload"
    std::uint32_t command_id;  ///< 0 for an upload
    std::string mission_id;    ///< upload: the mission sent
    std::uint64_t after_gen;   ///< upload: count statuses from this generation on
    std::uint64_t seq;         ///< numbers the answer for the page
    Steady::time_point deadline;
  };

  // Everything below is shared by the HTTP threads and the bus thread: under `m`.
  std::mutex m;
  std::condition_variable changed;  ///< stopping
  std::uint64_t status_gen = 0;
  std::optional<msg::NavState> nav;
  Steady::time_point nav_wall;
  std::optional<msg::PlantTruth> truth;
  Steady::time_point truth_wall;
  std::optional<msg::GuidanceReference> ref;
  std::optional<msg::PathStatus> status;
  Steady::time_point status_wall;
  std::map<std::string, HealthSeen> health;  ///< by sanitised service name
  std::map<std::string, BusMission> bus_missions;
  std::uint64_t mission_order = 0;
  MissionPtr file_mission;
  Trail trail, truth_trail;
  std::deque<std::array<double, 3>> errors;  ///< bus time [s], cross-track [m], heading [rad]
  std::map<std::string, Rejects> rejected;   ///< by topic name
  std::map<std::string, std::uint64_t> refused_requests;  ///< by refusal reason
  std::vector<Pending> pending;
  std::deque<json> answers;      ///< the newest answers, oldest first
  json last_answer;              ///< the answer with the highest seq
  std::uint64_t answer_seq = 0;  ///< numbers the requests, so a page never shows an older answer
  std::uint32_t next_command_id =
      static_cast<std::uint32_t>(
          (std::chrono::system_clock::now().time_since_epoch().count() ^ (::getpid() << 16)) &
          0x3fffffff) |
      1u;
  time::Nanos last_heartbeat = -1;
  bool stopping = false;

  std::mutex log_m;
  std::set<std::string> logged;

  httplib::Server svr;
  std::thread http_thread, bus_thread;
  bool started = false;

  Impl(bus::ServiceContext& c, const StationParams& s, const WebParams& w) : ctx(c), sp(s), wp(w) {
    if (!wp.auth_file.empty()) auth = web::load_auth_file(wp.auth_file);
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
    drive_r = b.reader<msg::TrackOdometry>(bus::topic::kTrackOdometry, bus::qos::kSensors, false);
    for (const char* t :
         {bus::topic::kNavState, bus::topic::kPlantTruth, bus::topic::kGuidanceReference,
          bus::topic::kPathStatus, bus::topic::kHealth, bus::topic::kMission})
      rejected[t];
  }

  bool mine(const std::string& vehicle_id) const { return vehicle_id == ctx.bus.vehicle_id(); }

  /// Prints `line` the first time `key` comes up (a flood of forged samples or refused requests
  /// must not flood the log; the counts are in /api/state).
  void log_once(const std::string& key, const std::string& line) {
    std::lock_guard<std::mutex> lk(log_m);
    if (logged.size() >= kMaxLogged || !logged.insert(key).second) return;
    std::cerr << "station: web: " << line << std::endl;
  }

  /// Publishes a command (id 0: heartbeat); not under `m`.
  bool publish_command(std::uint8_t command, std::uint32_t id) {
    msg::MissionCommand c;
    c.command(command);
    c.mission_id("");
    c.command_id(id);
    c.status_stamp_ns(static_cast<std::uint64_t>(vehicle_time.last_heard()));
    std::lock_guard<std::mutex> lk(pub_m);
    // Stamped with the issue time on the vehicle's clock: guidance and motor_io expire it.
    return cmd_w->publish(c, vehicle_time.now(ctx.clock));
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

  /// Under `m`: counts a sample of `topic` that failed a check (or belongs to another vehicle,
  /// `why` empty).
  bool admit(const char* topic, const std::string& vehicle_id, const std::string& why) {
    Rejects& r = rejected[topic];
    if (!mine(vehicle_id)) {
      ++r.other_vehicle;
      return false;
    }
    if (why.empty()) return true;
    ++r.count;
    r.reason = why;
    log_once(std::string("topic:") + topic + ":" + why,
             std::string("rejected a ") + topic + " sample: " + why +
                 " (counted in /api/state \"rejected\"; logged once per reason)");
    return false;
  }

  void poll() {
    const auto wall = Steady::now();
    auto navs = nav_r->take();
    auto truths = truth_r->take();
    auto refs = ref_r->take();
    auto statuses = status_r->take();
    for (const auto& st : statuses) {
      if (st.vehicle_id().to_string() == ctx.bus.vehicle_id())
        vehicle_time.heard(st.hdr().stamp_ns());
    }
    auto healths = health_r->take();
    auto missions = mission_r->take();
    const time::Nanos now = ctx.clock.now();
    const double fut = wp.future_tolerance_s;
    // Parsing a mission (up to 10,000 way points) happens before the lock.
    std::vector<std::pair<std::string, BusMission>> parsed;
    std::vector<std::pair<std::string, std::string>> mission_checks;  // vehicle, why
    for (auto& mm : missions) {
      mission_checks.emplace_back(mm.vehicle_id().to_string(), check(mm, now, fut));
      BusMission bm;
      if (mine(mm.vehicle_id().to_string()) && mission_checks.back().second.empty()) {
        try {
          bm.m = std::make_shared<const tp::guidance::Mission>(bus::from_msg(mm));
        } catch (const std::exception& e) {
          bm.error = text(e.what());
        }
      }
      parsed.emplace_back(text(mm.mission_id().to_string()), std::move(bm));
    }
    bool heartbeat = false;
    {
      std::lock_guard<std::mutex> lk(m);
      for (auto& n : navs) {
        if (!admit(bus::topic::kNavState, n.vehicle_id().to_string(), check(n, now, fut))) continue;
        nav = n;
        nav_wall = wall;
        trail.add(n.pose().x_m(), n.pose().y_m(), n.hdr().stamp_ns(), wp);
      }
      for (auto& t : truths) {
        if (!admit(bus::topic::kPlantTruth, t.vehicle_id().to_string(), check(t, now, fut)))
          continue;
        truth = t;
        truth_wall = wall;
        truth_trail.add(t.pose().x_m(), t.pose().y_m(), t.hdr().stamp_ns(), wp);
      }
      for (auto& r : refs) {
        if (admit(bus::topic::kGuidanceReference, r.vehicle_id().to_string(), check(r, now, fut)))
          ref = r;
      }
      for (auto& h : healths) {
        if (!admit(bus::topic::kHealth, h.vehicle_id().to_string(), check(h, now, fut))) continue;
        const std::string name = text(h.service().to_string());
        if (!health.count(name) && health.size() >= kMaxServices) {
          admit(bus::topic::kHealth, h.vehicle_id().to_string(),
                "more than " + std::to_string(kMaxServices) + " services");
          continue;
        }
        health[name] = {h, wall};
      }
      for (std::size_t i = 0; i < parsed.size(); ++i) {
        if (!admit(bus::topic::kMission, mission_checks[i].first, mission_checks[i].second))
          continue;
        parsed[i].second.order = ++mission_order;
        bus_missions[parsed[i].first] = std::move(parsed[i].second);
        while (bus_missions.size() > kMaxMissions) {
          auto oldest = bus_missions.begin();
          for (auto it = bus_missions.begin(); it != bus_missions.end(); ++it)
            if (it->second.order < oldest->second.order) oldest = it;
          bus_missions.erase(oldest);
        }
      }
      for (auto& s : statuses) {
        if (!admit(bus::topic::kPathStatus, s.vehicle_id().to_string(), check(s, now, fut)))
          continue;
        on_status(s);
        status = s;
        status_wall = wall;
        ++status_gen;
        resolve_uploads();
      }
      expire_pending(wall);
      // Heartbeats keep the vehicle's link-loss policy satisfied while this station runs.
      if (now >= 0 && (last_heartbeat < 0 || now < last_heartbeat ||
                       now - last_heartbeat >= time::from_seconds(sp.heartbeat_period_s))) {
        heartbeat = true;
        last_heartbeat = now;
      }
    }
    if (heartbeat) publish_command(msg::CMD_HEARTBEAT, 0);
  }

  /// Under `m`: the answer to a pending request; keeps it for the page and logs it.
  void answer(const Pending& p, json a) {
    a["command"] = p.name;
    a["seq"] = p.seq;
    if (p.command_id != 0) a["id"] = p.command_id;
    std::cerr << "station: web " << p.name << " "
              << (a.value("accepted", false)
                      ? std::string("accepted")
                      : "refused: " + a.value("reason", a.value("error", std::string())))
              << (a.contains("state") ? " (state " + a["state"].get<std::string>() + ")" : "")
              << "\n";
    answers.push_back(a);
    while (answers.size() > kMaxAnswers) answers.pop_front();
    if (last_answer.is_null() || last_answer.value("seq", std::uint64_t{0}) < p.seq)
      last_answer = std::move(a);
  }

  void on_status(const msg::PathStatus& s) {
    const std::uint32_t id = s.last_command_id();
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->command_id != 0 && it->command_id == id) {
        answer(*it, {{"accepted", s.last_command_accepted()},
                     {"state", bus::mission_state_name(s.state())},
                     {"reason", text(s.reason().to_string())}});
        it = pending.erase(it);
      } else {
        ++it;
      }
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
    errors.push_back({t, s.cross_track_m(), heading_error(ref, nav)});
    while (errors.size() > 1 &&
           (errors.back()[0] - errors.front()[0] > wp.history_s || errors.size() > kMaxErrors))
      errors.pop_front();
  }

  /// Under `m`, after a status: an upload is answered once guidance, in a step after the
  /// mission reached it, reports it loaded or rejected.
  void resolve_uploads() {
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->command_id != 0 || !status || status_gen < it->after_gen) {
        ++it;
        continue;
      }
      const std::string reason = status->reason().to_string();
      const bool loaded =
          status->mission_id().to_string() == it->mission_id && status->state() == msg::MS_LOADED;
      const bool refused =
          reason.find("mission '" + it->mission_id + "' rejected") != std::string::npos;
      if (!loaded && !refused) {
        ++it;
        continue;
      }
      answer(*it, {{"accepted", loaded},
                   {"state", bus::mission_state_name(status->state())},
                   {"reason", loaded ? "" : text(reason)}});
      it = pending.erase(it);
    }
  }

  void expire_pending(Steady::time_point wall) {
    for (auto it = pending.begin(); it != pending.end();) {
      if (wall < it->deadline) {
        ++it;
        continue;
      }
      std::ostringstream why;
      if (it->command_id == 0)
        why << "guidance did not confirm mission '" << text(it->mission_id) << "' within "
            << sp.answer_timeout_s << " s";
      else
        why << "no answer to '" << it->name << "' within " << sp.answer_timeout_s << " s";
      answer(*it, {{"accepted", false}, {"error", why.str()}});
      it = pending.erase(it);
    }
  }

  // --- HTTP side ----------------------------------------------------------------------------

  /// Under `m`. The mission the page draws: the one the vehicle has loaded, else the newest on
  /// the bus, else the --mission file.
  void pick_mission(Snapshot& s) const {
    const std::string loaded = status ? text(status->mission_id().to_string()) : "";
    const BusMission* pick = nullptr;
    if (auto it = bus_missions.find(loaded); !loaded.empty() && it != bus_missions.end())
      pick = &it->second;
    if (!pick) {
      for (const auto& [id, bm] : bus_missions)
        if (bm.m && (!pick || bm.order > pick->order)) pick = &bm;
    }
    if (pick && pick->m) {
      s.mission = pick->m;
      s.mission_source = "bus";
    } else if (file_mission) {
      s.mission = file_mission;
      s.mission_source = "file";
    }
  }

  Snapshot snapshot() {
    Snapshot s;
    s.vehicle_id = ctx.bus.vehicle_id();
    s.domain = ctx.bus.domain_id();
    std::lock_guard<std::mutex> lk(m);
    s.wall = Steady::now();
    s.now = ctx.clock.now();
    s.utc_s = static_cast<std::int64_t>(std::time(nullptr));
    s.nav = nav;
    s.nav_wall = nav_wall;
    s.truth = truth;
    s.truth_wall = truth_wall;
    s.ref = ref;
    s.status = status;
    s.status_wall = status_wall;
    s.health.assign(health.begin(), health.end());
    pick_mission(s);
    s.trail = trail.copy();
    s.truth_trail = truth_trail.copy();
    s.errors.assign(errors.begin(), errors.end());
    s.rejected = rejected;
    s.refused_requests = refused_requests;
    s.last_answer = last_answer;
    s.answers = json(answers);
    s.can_upload = file_mission != nullptr;
    return s;
  }

  static void reply(httplib::Response& res, int code, const json& body) {
    res.status = code;
    res.set_header("Cache-Control", "no-store");
    // Every string in it is sanitised already; replace, so that a dump can never throw.
    res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
  }

  static std::optional<std::string> header(const httplib::Request& req, const char* name) {
    if (!req.has_header(name)) return std::nullopt;
    return req.get_header_value(name);
  }

  /// The guard's verdict on `req`; a refusal is answered, counted and logged once per reason.
  bool refused(const httplib::Request& req, httplib::Response& res) {
    web::RequestView v;
    v.method = req.method;
    v.host = header(req, "Host");
    v.origin = header(req, "Origin");
    v.sec_fetch_site = header(req, "Sec-Fetch-Site");
    v.authorization = header(req, "Authorization");
    v.token = header(req, "X-TP-Token");
    v.content_type = header(req, "Content-Type");
    const auto no = guard->check(v);
    if (!no) return false;
    {
      std::lock_guard<std::mutex> lk(m);
      ++refused_requests[no->reason];
    }
    log_once("request:" + no->reason,
             "refused " + req.method + " " + web::sanitize_text(req.path, 100) + " from " +
                 req.remote_addr + ": " + no->message +
                 " (counted in /api/state \"refused_requests\"; logged once per reason)");
    if (no->status == 401)
      res.set_header("WWW-Authenticate", "Basic realm=\"trackpilot station\", charset=\"UTF-8\"");
    reply(res, no->status, {{"accepted", false}, {"error", no->message}, {"reason", no->reason}});
    return true;
  }

  /// Under `m`: room for one more request waiting for the vehicle?
  std::optional<json> busy_locked(const std::string& name) const {
    if (pending.size() < kMaxPending) return std::nullopt;
    return json{{"accepted", false},
                {"command", name},
                {"error", std::to_string(pending.size()) +
                              " requests are waiting for the vehicle's answer; try again"}};
  }

  void handle_command(const std::string& raw_name, httplib::Response& res) {
    const std::string name = web::sanitize_text(raw_name, 64);
    const auto it = command_names().find(raw_name);
    if (it == command_names().end()) {
      std::string known;
      for (const auto& [n, c] : command_names()) known += (known.empty() ? "" : "|") + n;
      reply(res, 400,
            {{"accepted", false},
             {"command", name},
             {"error", "unknown command '" + name + "' (one of " + known + ")"}});
      return;
    }
    if (cmd_w->matched() < 1) {
      reply(res, 503,
            {{"accepted", false},
             {"command", name},
             {"error", "no guidance on domain " + std::to_string(ctx.bus.domain_id()) +
                           " for vehicle '" + text(ctx.bus.vehicle_id()) + "'"}});
      return;
    }
    if (needs_ready_vehicle(it->second)) {
      std::vector<std::string> missing;
      {
        VehicleEndpoints e;
        e.command_readers = cmd_w->matched();
        // mission_r, in this participant, is one of the readers mission_w matches.
        e.mission_readers = std::max(0, mission_w->matched() - 1);
        e.status_writers = status_r->matched();
        e.nav_writers = nav_r->matched();
        e.drive_writers = drive_r->matched();
        std::lock_guard<std::mutex> lk(m);
        missing = station::missing_vehicle_endpoints(
            e, [&](const std::string& s) { return health.count(s) > 0; });
      }
      if (!missing.empty()) {
        reply(res, 503,
              {{"accepted", false},
               {"command", name},
               {"error", name + " refused: not yet matched: " + join_missing(missing)}});
        return;
      }
    }
    Pending p{name, 0, "", 0, 0, {}};
    {
      std::lock_guard<std::mutex> lk(m);
      if (auto busy = busy_locked(name)) return reply(res, 429, *busy);
      if (next_command_id == 0) next_command_id = 1;  // 0 is the heartbeat's
      p.command_id = next_command_id++;
      p.seq = ++answer_seq;
      p.deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                       std::chrono::duration<double>(sp.answer_timeout_s));
      pending.push_back(p);
    }
    if (!publish_command(it->second, p.command_id)) {
      std::lock_guard<std::mutex> lk(m);
      pending.erase(std::remove_if(pending.begin(), pending.end(),
                                   [&](const Pending& q) { return q.seq == p.seq; }),
                    pending.end());
      reply(res, 503, {{"accepted", false}, {"command", name}, {"error", "DDS write failed"}});
      return;
    }
    reply(res, 202, {{"command", name}, {"id", p.command_id}, {"seq", p.seq}, {"pending", true}});
  }

  void handle_upload(httplib::Response& res) {
    MissionPtr mission;
    {
      std::lock_guard<std::mutex> lk(m);
      mission = file_mission;
    }
    if (!mission) {
      reply(res, 404, {{"error", "no mission file given (tp-station serve --mission FILE)"}});
      return;
    }
    if (mission_w->matched() < 1) {
      reply(res, 503, {{"error", "no guidance on domain " + std::to_string(ctx.bus.domain_id())}});
      return;
    }
    msg::Mission out = bus::to_msg(*mission);
    Pending p{"upload", 0, mission->id, 0, 0, {}};
    {
      std::lock_guard<std::mutex> lk(m);
      if (auto busy = busy_locked("upload")) return reply(res, 429, *busy);
      for (const auto& q : pending)
        if (q.command_id == 0)
          return reply(res, 429,
                       {{"accepted", false},
                        {"command", "upload"},
                        {"error", "an upload is waiting for guidance's answer"}});
      // The vehicle's status may say LOADED with this id already (an upload of the same
      // mission again): count only statuses from guidance steps after this one reached it.
      p.after_gen = status_gen + 3;
      p.seq = ++answer_seq;
      p.deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                       std::chrono::duration<double>(sp.answer_timeout_s));
      pending.push_back(p);
    }
    {
      std::lock_guard<std::mutex> lk(pub_m);
      mission_w->publish(out, std::max<time::Nanos>(ctx.clock.now(), 0));
    }
    reply(res, 202, {{"command", "upload"}, {"seq", p.seq}, {"pending", true}});
  }

  /// A POST handler behind the guard; its body, when there is one, must be JSON.
  httplib::Server::Handler guarded(
      const std::function<void(const httplib::Request&, httplib::Response&)>& fn) {
    return [this, fn](const httplib::Request& req, httplib::Response& res) {
      if (refused(req, res)) return;
      if (!req.body.empty() && json::parse(req.body, nullptr, false).is_discarded()) {
        reply(res, 400, {{"accepted", false}, {"error", "the request body is not JSON"}});
        return;
      }
      fn(req, res);
    };
  }

  void routes() {
    // Every GET is checked before routing (it has no body); a POST in its handler, after
    // cpp-httplib has read its body (bounded by max_request_kib), so that the connection stays
    // in step.
    svr.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (req.method == "POST") return httplib::Server::HandlerResponse::Unhandled;
      return refused(req, res) ? httplib::Server::HandlerResponse::Handled
                               : httplib::Server::HandlerResponse::Unhandled;
    });
    // No framing by other sites (clickjacking the arm button), no sniffing, no inline script.
    svr.set_default_headers(
        {{"X-Frame-Options", "DENY"},
         {"X-Content-Type-Options", "nosniff"},
         {"Referrer-Policy", "no-referrer"},
         {"Content-Security-Policy",
          "default-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'"}});
    const auto io = std::chrono::duration_cast<std::chrono::microseconds>(
        std::chrono::duration<double>(wp.io_timeout_s));
    svr.set_read_timeout(io);
    svr.set_write_timeout(io);
    svr.set_keep_alive_timeout(5);
    svr.set_payload_max_length(static_cast<std::size_t>(wp.max_request_kib) * 1024);
    for (const auto& a : web_assets()) {
      const WebAsset* asset = &a;
      auto serve = [asset](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-cache");
        res.set_content(asset->body, asset->content_type.c_str());
      };
      svr.Get(a.path, serve);
      if (a.path == "/index.html") svr.Get("/", serve);
    }
    svr.Get("/api/session", [this](const httplib::Request&, httplib::Response& res) {
      reply(res, 200,
            {{"token", guard->token()}, {"header", "X-TP-Token"}, {"auth", guard->auth_enabled()}});
    });
    svr.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
      // How long the answer took here (lock, copy, JSON) and how much of it was this thread's
      // CPU, as a W3C Server-Timing header: what a slow page is blamed on, and what the tests
      // hold to 100 ms on a loaded machine, where the round trip also counts waiting for a core.
      const auto t0 = Steady::now();
      const double cpu0 = thread_cpu_ms();
      reply(res, 200, web::state_json(snapshot(), wp, sp.link_timeout_s));
      char timing[96];
      std::snprintf(timing, sizeof timing, "state;dur=%.2f, cpu;dur=%.2f",
                    std::chrono::duration<double, std::milli>(Steady::now() - t0).count(),
                    thread_cpu_ms() - cpu0);
      res.set_header("Server-Timing", timing);
    });
    svr.Post(R"(/api/command/([^/]*))",
             guarded([this](const httplib::Request& req, httplib::Response& res) {
               handle_command(req.matches[1], res);
             }));
    svr.Post("/api/upload", guarded([this](const httplib::Request&, httplib::Response& res) {
               handle_upload(res);
             }));
    svr.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          std::string what = "internal error";
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            what = e.what();
          } catch (...) {
          }
          reply(res, 500, {{"error", web::sanitize_text(what, 200)}});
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
  auto p = std::make_shared<const tp::guidance::Mission>(m);
  std::lock_guard<std::mutex> lk(impl_->m);
  impl_->file_mission = std::move(p);
}

int WebServer::start(const std::string& bind, int port) {
  Impl& s = *impl_;
  if (s.started) throw std::runtime_error("web server already started");
  if (!web::is_loopback_address(bind) && !s.auth.enabled()) {
    throw WebConfigError("--bind " + bind +
                         " is not a loopback address: the page then needs authentication, an "
                         "auth file (--auth-file FILE or station.web.auth_file; format in "
                         "--help)");
  }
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
  s.guard = std::make_unique<web::RequestGuard>(bind, bound, s.wp.allowed_hosts, s.auth,
                                                web::random_hex(16));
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
  } catch (const WebConfigError& e) {
    std::cerr << "station: web: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "station: web: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "station: serving http://" << bind << ":" << bound << "/ (Ctrl-C stops)"
            << (impl_->auth.enabled() ? "; authentication from " + impl_->wp.auth_file : "")
            << std::endl;
  while (!impl_->ctx.stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stop();
  return 0;
}

}  // namespace tp::station
