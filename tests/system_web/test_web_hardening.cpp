// The station's web server (services/station/web.cpp) started in-process on a private DDS domain,
// fed forged samples by a second participant that also plays guidance, and probed with
// cpp-httplib's client: non-finite and out-of-range samples are rejected and counted while
// /api/state keeps answering fast, invalid UTF-8 from the bus comes out sanitised, cross-site and
// token-less POSTs are refused and send no MissionCommand, a proper POST does, and a non-loopback
// bind needs an auth file.
#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "stack.hpp"
#include "station/web.hpp"
#include "time/clock.hpp"

using namespace std::chrono_literals;
using json = nlohmann::json;
namespace msg = tp::msg;
namespace topic = tp::bus::topic;
namespace qos = tp::bus::qos;

namespace {

const std::string kFffd = "\xEF\xBF\xBD";
constexpr double kInf = std::numeric_limits<double>::infinity();

int test_domain() {
  // Not the formula of test_station_web.cpp, so the two do not meet.
  return 30 + (getpid() * 7 + 53) % 190;
}

tp::bus::BusOptions bus_options(const std::string& name) {
  tp::bus::BusOptions o;
  o.domain_id = test_domain();
  o.profile_file = tp::systest::source_dir() + "/deploy/dds/trackpilot.xml";
  o.vehicle_id = "tp1";
  o.name = name;
  return o;
}

bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return pred();
}

/// A station web server on its own participant, with the wall clock as its clock.
struct Station {
  tp::bus::Bus bus;
  tp::time::SystemClock clock;
  std::atomic<bool> stop{false};
  tp::bus::ServiceContext ctx;
  tp::station::WebServer web;
  int port = 0;

  explicit Station(const tp::station::WebParams& wp = {},
                   const tp::station::StationParams& sp = short_answers())
      : bus(bus_options("web_hardening_station")),
        ctx{"station", bus, clock, stop},
        web(ctx, sp, wp) {}
  static tp::station::StationParams short_answers() {
    tp::station::StationParams sp;
    sp.answer_timeout_s = 3.0;
    return sp;
  }
  void start(const std::string& bind = "127.0.0.1") { port = web.start(bind, 0); }
  std::string host() const { return "127.0.0.1:" + std::to_string(port); }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_connection_timeout(2);
    c.set_read_timeout(5);
    return c;
  }
};

/// The other side of the bus: forges samples and plays guidance.
struct Vehicle {
  tp::bus::Bus bus{bus_options("web_hardening_vehicle")};
  tp::time::SystemClock clock;
  std::unique_ptr<tp::bus::Writer<msg::GuidanceReference>> ref_w =
      bus.writer<msg::GuidanceReference>(topic::kGuidanceReference, qos::kState);
  std::unique_ptr<tp::bus::Writer<msg::NavState>> nav_w =
      bus.writer<msg::NavState>(topic::kNavState, qos::kState);
  std::unique_ptr<tp::bus::Writer<msg::PathStatus>> status_w =
      bus.writer<msg::PathStatus>(topic::kPathStatus, qos::kState);
  std::unique_ptr<tp::bus::Writer<msg::Health>> health_w =
      bus.writer<msg::Health>(topic::kHealth, qos::kDiagnostics);
  std::unique_ptr<tp::bus::Reader<msg::MissionCommand>> cmd_r =
      bus.reader<msg::MissionCommand>(topic::kMissionCommand, qos::kCommands);

  /// The rest of what the web waits for before it sends arm, start or resume: motor_io's command
  /// reader and odometry, guidance's mission reader, and Health of every vehicle service.
  std::unique_ptr<tp::bus::Reader<msg::MissionCommand>> motor_io_cmd_r;
  std::unique_ptr<tp::bus::Reader<msg::Mission>> mission_r;
  std::unique_ptr<tp::bus::Writer<msg::TrackOdometry>> odo_w;
  void announce_vehicle() {
    motor_io_cmd_r = bus.reader<msg::MissionCommand>(topic::kMissionCommand, qos::kCommands);
    mission_r = bus.reader<msg::Mission>(topic::kMission, qos::kMission);
    odo_w = bus.writer<msg::TrackOdometry>(topic::kTrackOdometry, qos::kSensors);
    for (const char* s : {"motor_io", "fusion", "guidance", "control"}) health(s, "");
  }

  bool matched(std::chrono::milliseconds t) {
    return ref_w->wait_matched(1, t) && nav_w->wait_matched(1, t) && status_w->wait_matched(1, t) &&
           health_w->wait_matched(1, t) && cmd_r->wait_matched(1, t);
  }
  void ref(double heading, bool active = true) {
    msg::GuidanceReference r;
    r.speed_m_s(0.1);
    r.heading_rad(heading);
    r.active(active);
    ref_w->publish(r, clock.now());
  }
  void nav(double x, double y, double yaw) {
    msg::NavState n;
    n.pose().x_m(x);
    n.pose().y_m(y);
    n.pose().yaw_rad(yaw);
    n.valid(true);
    nav_w->publish(n, clock.now());
  }
  void status(std::uint8_t state, const std::string& mission_id, const std::string& reason,
              std::uint32_t command_id = 0, bool accepted = true) {
    msg::PathStatus s;
    s.mission_id(mission_id);
    s.state(state);
    s.progress(0.25);
    s.remaining_m(3.0);
    s.reason(reason);
    s.last_command_id(command_id);
    s.last_command_accepted(accepted);
    status_w->publish(s, clock.now());
  }
  void health(const std::string& service, const std::string& error) {
    msg::Health h;
    h.service(service);
    h.state(msg::HEALTH_WARN);
    h.last_error(error);
    health_w->publish(h, clock.now());
  }
  /// Commands other than heartbeats received so far.
  std::vector<msg::MissionCommand> commands() {
    std::vector<msg::MissionCommand> out;
    for (auto& c : cmd_r->take())
      if (c.command() != msg::CMD_HEARTBEAT) out.push_back(c);
    return out;
  }
};

/// GET /api/state: the status, the body parsed, the round trip and the server's own timing
/// (Server-Timing: the handler's wall and CPU time).
struct Timed {
  int status = -1;
  double ms = 0;          ///< round trip [ms]
  double server_ms = -1;  ///< lock, copy and JSON in the server [ms]
  double cpu_ms = -1;     ///< of which the handler thread's CPU [ms]
  json body;
};
Timed get_state(httplib::Client& c) {
  Timed t;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = c.Get("/api/state");
  t.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (r) {
    t.status = r->status;
    t.body = json::parse(r->body, nullptr, false);
    std::sscanf(r->get_header_value("Server-Timing").c_str(), "state;dur=%lf, cpu;dur=%lf",
                &t.server_ms, &t.cpu_ms);
  }
  return t;
}

/// The figures of a series of /api/state requests.
struct Latency {
  int ok = 0, n = 0;
  double worst_ms = 0, worst_server_ms = 0, worst_cpu_ms = 0;
  std::vector<double> server_ms;
  void add(const Timed& t) {
    ++n;
    if (t.status == 200 && !t.body.is_discarded() && t.server_ms >= 0) ++ok;
    worst_ms = std::max(worst_ms, t.ms);
    worst_server_ms = std::max(worst_server_ms, t.server_ms);
    worst_cpu_ms = std::max(worst_cpu_ms, t.cpu_ms);
    server_ms.push_back(t.server_ms);
  }
  double median_server_ms() {
    std::sort(server_ms.begin(), server_ms.end());
    return server_ms.empty() ? -1 : server_ms[server_ms.size() / 2];
  }
  std::string figures() {
    std::ostringstream o;
    o << ok << "/" << n << " answered; round trip worst " << worst_ms << " ms; in the server "
      << "median " << median_server_ms() << " ms, worst " << worst_server_ms << " ms (CPU worst "
      << worst_cpu_ms << " ms)";
    return o.str();
  }
  /// Every request answered 200; the server's work within 100 ms (CPU every time, its wall
  /// time in the median: a loaded machine may take a core away mid-answer); and no round trip
  /// near the client's timeout (a held lock or a loop on a value never answers).
  void expect_fast() {
    EXPECT_EQ(ok, n) << figures();
    EXPECT_LT(worst_cpu_ms, 100.0) << figures();
    EXPECT_LT(median_server_ms(), 100.0) << figures();
    EXPECT_LT(worst_ms, 2000.0) << figures();
    std::cout << "/api/state: " << figures() << "\n";
  }
};

std::string session_token(httplib::Client& c) {
  auto r = c.Get("/api/session");
  if (!r || r->status != 200) return "";
  return json::parse(r->body).at("token").get<std::string>();
}

}  // namespace

// heading = inf (the endless wrap() loop of the issue), a NaN pose and invalid UTF-8 in every
// string: rejected or sanitised, and /api/state answers 200 within 100 ms throughout.
TEST(WebHardening, BadSamplesAreRejectedAndTheStateStaysFast) {
  Station st;
  st.start();
  Vehicle v;
  ASSERT_TRUE(v.matched(10s));
  auto cli = st.client();

  // What the old server needed to spin: a valid pose, a running status and an active reference.
  v.nav(1.0, 2.0, 0.1);
  v.status(msg::MS_RUNNING, "m\xFF\xFEid", "bad \xC3\x28 utf8 \x01 and \x1B[2J");
  v.health("guidance", "last error \xF0\x28\x8C\x28 \x07");
  v.health("bad\xFFsvc", "ok");
  v.ref(kInf);
  v.ref(std::nan(""));
  v.nav(std::nan(""), 2.0, 0.1);

  json s;
  ASSERT_TRUE(eventually(
      [&] {
        const Timed t = get_state(cli);
        if (t.status != 200 || t.body.is_discarded()) return false;
        s = t.body;
        return s["rejected"][topic::kGuidanceReference]["count"].get<int>() >= 2 &&
               s["rejected"][topic::kNavState]["count"].get<int>() >= 1 &&
               s["health"].size() >= 2 && !s["status"].is_null();
      },
      10s))
      << s.dump(2);
  EXPECT_NE(
      s["rejected"][topic::kGuidanceReference]["reason"].get<std::string>().find("heading_rad"),
      std::string::npos)
      << s["rejected"].dump();
  EXPECT_NE(s["rejected"][topic::kNavState]["reason"].get<std::string>().find("pose.x_m"),
            std::string::npos)
      << s["rejected"].dump();
  // The good pose stayed; the NaN one did not replace it.
  EXPECT_EQ(s["nav"]["x_m"].get<double>(), 1.0);
  // Strings: invalid sequences are U+FFFD, control characters gone.
  const std::string reason = s["status"]["reason"].get<std::string>();
  EXPECT_NE(reason.find(kFffd), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\x01'), std::string::npos);
  EXPECT_EQ(reason.find('\x1B'), std::string::npos);
  EXPECT_EQ(s["status"]["mission_id"].get<std::string>(), "m" + kFffd + kFffd + "id");
  bool saw_bad_service = false, saw_guidance = false;
  for (const auto& h : s["health"]) {
    const std::string name = h["service"].get<std::string>();
    if (name == "bad" + kFffd + "svc") saw_bad_service = true;
    if (name == "guidance") {
      saw_guidance = true;
      const std::string e = h["error"].get<std::string>();
      EXPECT_NE(e.find(kFffd), std::string::npos) << e;
      EXPECT_EQ(e.find('\x07'), std::string::npos) << e;
    }
  }
  EXPECT_TRUE(saw_bad_service) << s["health"].dump();
  EXPECT_TRUE(saw_guidance) << s["health"].dump();
  EXPECT_TRUE(s["status"]["heading_error_rad"].is_null());  // no valid reference yet

  // A flood of non-finite references while the page polls: every answer 200 and fast.
  std::atomic<bool> flooding{true};
  std::thread flood([&] {
    while (flooding) {
      v.ref(kInf);
      v.ref(-kInf);
      v.nav(kInf, 0, 0);
      std::this_thread::sleep_for(1ms);
    }
  });
  Latency during_flood;
  for (int i = 0; i < 30; ++i) {
    during_flood.add(get_state(cli));
    std::this_thread::sleep_for(20ms);
  }
  flooding = false;
  flood.join();
  during_flood.expect_fast();

  // A valid reference afterwards is taken: the state was not poisoned.
  v.ref(0.3);
  v.status(msg::MS_RUNNING, "m", "");
  json after;
  EXPECT_TRUE(eventually(
      [&] {
        const Timed t = get_state(cli);
        after = t.body;
        return t.status == 200 && after["status"]["heading_error_rad"].is_number() &&
               std::abs(after["status"]["heading_error_rad"].get<double>() - 0.2) < 1e-9;
      },
      5s))
      << after.dump(2);
  EXPECT_GT(after["rejected"][topic::kGuidanceReference]["count"].get<int>(), 10);
  st.web.stop();
}

// Cross-site, token-less and wrongly typed POSTs are refused (403 / 415 with the reason) and no
// MissionCommand reaches the bus; the page's own kind of request is accepted and answered.
TEST(WebHardening, ForeignPostsDoNotArm) {
  Station st;
  st.start();
  Vehicle v;
  ASSERT_TRUE(v.matched(10s));
  auto cli = st.client();
  const std::string token = session_token(cli);
  ASSERT_EQ(token.size(), 32u);

  struct Probe {
    const char* what;
    httplib::Headers headers;
    const char* content_type;
    int want_status;
    const char* want_reason;
  };
  const std::string host = st.host();
  const std::string evil = "evil.example:" + std::to_string(st.port);
  const std::vector<Probe> probes = {
      // The request of the issue: a page on another site, text/plain, no token.
      {"foreign Host and Origin",
       {{"Host", evil}, {"Origin", "http://" + evil}},
       "text/plain",
       403,
       "host"},
      {"foreign Origin", {{"Origin", "http://evil.example"}}, "text/plain", 403, "origin"},
      {"foreign Origin with the token",
       {{"Origin", "http://evil.example"}, {"X-TP-Token", token}},
       "application/json",
       403,
       "origin"},
      {"cross-site fetch",
       {{"Sec-Fetch-Site", "cross-site"}, {"X-TP-Token", token}},
       "application/json",
       403,
       "cross_site"},
      {"no token", {{"Origin", "http://" + host}}, "application/json", 403, "token"},
      {"no token, text/plain", {}, "text/plain", 403, "token"},
      {"wrong token", {{"X-TP-Token", std::string(32, 'a')}}, "application/json", 403, "token"},
      {"text/plain with the token", {{"X-TP-Token", token}}, "text/plain", 415, "content_type"},
      {"form with the token",
       {{"X-TP-Token", token}},
       "application/x-www-form-urlencoded",
       415,
       "content_type"},
  };
  for (const auto& p : probes) {
    auto r = cli.Post("/api/command/arm", p.headers, "{}", p.content_type);
    ASSERT_TRUE(r) << p.what;
    EXPECT_EQ(r->status, p.want_status) << p.what << ": " << r->body;
    const json b = json::parse(r->body, nullptr, false);
    ASSERT_FALSE(b.is_discarded()) << p.what << ": " << r->body;
    EXPECT_EQ(b.value("reason", ""), p.want_reason) << p.what << ": " << r->body;
    EXPECT_FALSE(b.value("error", "").empty()) << p.what;
  }
  // An upload the same way is refused too.
  auto up = cli.Post("/api/upload", {{"Origin", "http://evil.example"}}, "x", "text/plain");
  ASSERT_TRUE(up);
  EXPECT_EQ(up->status, 403);
  // Heartbeats come every second: wait for two, so that a command sent would have arrived too.
  int heartbeats = 0;
  std::vector<msg::MissionCommand> got;
  eventually(
      [&] {
        for (auto& c : v.cmd_r->take()) {
          if (c.command() == msg::CMD_HEARTBEAT)
            ++heartbeats;
          else
            got.push_back(c);
        }
        return heartbeats >= 2;
      },
      5s);
  EXPECT_GE(heartbeats, 2);
  EXPECT_TRUE(got.empty()) << got.size() << " command(s) reached the bus, the first "
                           << int(got.front().command());
  // The refusals are counted.
  const Timed t = get_state(cli);
  ASSERT_EQ(t.status, 200);
  EXPECT_GE(t.body["refused_requests"].value("token", 0), 3) << t.body["refused_requests"];
  EXPECT_GE(t.body["refused_requests"].value("origin", 0), 2) << t.body["refused_requests"];

  // The page's request while the vehicle is not all there: refused, naming what is missing.
  auto early = cli.Post("/api/command/arm", {{"Origin", "http://" + host}, {"X-TP-Token", token}},
                        "{}", "application/json");
  ASSERT_TRUE(early);
  EXPECT_EQ(early->status, 503) << early->body;
  for (const char* want : {"MissionCommand readers 1 of 2", "Mission reader (guidance)",
                           "TrackOdometry writer (motor_io)", "Health of motor_io, fusion"})
    EXPECT_NE(early->body.find(want), std::string::npos) << want << " in " << early->body;
  v.announce_vehicle();
  ASSERT_TRUE(eventually(
      [&] {
        const Timed s = get_state(cli);
        return s.body["health"].size() >= 4;
      },
      10s))
      << "the web never heard the vehicle's Health";
  ASSERT_TRUE(v.motor_io_cmd_r->wait_matched(1, 10s) && v.mission_r->wait_matched(1, 10s) &&
              v.odo_w->wait_matched(1, 10s));

  // The page's request: same Origin, the token, JSON. Accepted, sent, answered by "guidance".
  std::atomic<bool> playing{true};
  std::atomic<std::uint32_t> armed_id{0};
  std::thread guidance([&] {
    while (playing) {
      for (auto& c : v.commands()) {
        if (c.command() == msg::CMD_ARM) {
          armed_id = c.command_id();
          v.status(msg::MS_ARMED, "m", "", c.command_id(), true);
        }
      }
      std::this_thread::sleep_for(10ms);
    }
  });
  auto ok = cli.Post("/api/command/arm", {{"Origin", "http://" + host}, {"X-TP-Token", token}},
                     "{}", "application/json");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 202) << ok->body;
  const json sent = json::parse(ok->body);
  const auto seq = sent.at("seq").get<std::uint64_t>();
  json answer;
  EXPECT_TRUE(eventually(
      [&] {
        const Timed s = get_state(cli);
        for (const auto& a : s.body["answers"])
          if (a["seq"].get<std::uint64_t>() == seq) answer = a;
        return !answer.is_null();
      },
      5s));
  playing = false;
  guidance.join();
  EXPECT_EQ(armed_id.load(), sent.at("id").get<std::uint32_t>());
  EXPECT_TRUE(answer.value("accepted", false)) << answer.dump();
  EXPECT_EQ(answer.value("state", ""), "armed") << answer.dump();

  // Nobody answers a second command: an error after station.answer_timeout_s (3 s), not a
  // worker held meanwhile.
  const auto t0 = std::chrono::steady_clock::now();
  auto lone = cli.Post("/api/command/start", {{"X-TP-Token", token}}, "", "application/json");
  ASSERT_TRUE(lone);
  EXPECT_EQ(lone->status, 202);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  const auto lone_seq = json::parse(lone->body).at("seq").get<std::uint64_t>();
  json timeout;
  EXPECT_TRUE(eventually(
      [&] {
        const Timed s = get_state(cli);
        for (const auto& a : s.body["answers"])
          if (a["seq"].get<std::uint64_t>() == lone_seq) timeout = a;
        return !timeout.is_null();
      },
      8s));
  EXPECT_NE(timeout.value("error", "").find("no answer to 'start'"), std::string::npos)
      << timeout.dump();
  st.web.stop();
}

// Bodies over station.web.max_request_kib are refused (413); a mission of 10,000 way points on
// the page keeps /api/state within 100 ms.
TEST(WebHardening, RequestSizeLimitAndALargeMission) {
  tp::station::WebParams wp;
  wp.max_request_kib = 64;
  Station st(wp);
  tp::guidance::Mission m;
  m.id = "big";
  for (int i = 0; i < 10000; ++i) m.waypoints.push_back({i * 1e-3, (i % 2) * 0.01, 0.1});
  st.web.set_mission_file(m);
  st.start();
  auto cli = st.client();
  const std::string token = session_token(cli);
  auto big = cli.Post("/api/upload", {{"X-TP-Token", token}}, std::string(65 * 1024 + 1, ' '),
                      "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  Latency big_mission;
  for (int i = 0; i < 10; ++i) {
    const Timed t = get_state(cli);
    ASSERT_EQ(t.status, 200);
    EXPECT_EQ(t.body["mission"]["waypoints"].size(), 10000u);
    big_mission.add(t);
  }
  big_mission.expect_fast();
  st.web.stop();
}

class WebAuth : public ::testing::Test {
 protected:
  std::string dir = std::filesystem::temp_directory_path().string() + "/tp-web-hardening-" +
                    std::to_string(getpid());
  std::string file = dir + "/auth";
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  void write_auth(const std::string& body, mode_t mode) {
    std::ofstream(file) << body;
    ::chmod(file.c_str(), mode);
  }
};

// Bound to anything but loopback, the server needs an auth file; a world-readable one is refused;
// with one, every request needs the credentials.
TEST_F(WebAuth, RequiredOffLoopback) {
  {
    Station st;
    EXPECT_THROW(st.web.start("0.0.0.0", 0), tp::station::WebConfigError);
    st.stop = true;  // serve() would return at once if it started
    EXPECT_EQ(st.web.serve("0.0.0.0", 0), 2);
  }
  write_auth("op:correct-horse\n", 0644);
  tp::station::WebParams wp;
  wp.auth_file = file;
  try {
    wp.validate();
    FAIL() << "a world-readable auth file was accepted";
  } catch (const tp::params::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
  }
  write_auth("op:correct-horse\n", 0600);
  EXPECT_NO_THROW(wp.validate());
  Station st(wp);
  st.start("0.0.0.0");
  auto cli = st.client();
  auto anon = cli.Get("/api/state");
  ASSERT_TRUE(anon);
  EXPECT_EQ(anon->status, 401);
  EXPECT_NE(anon->get_header_value("WWW-Authenticate").find("Basic"), std::string::npos);
  auto page = cli.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 401);
  cli.set_basic_auth("op", "wrong-horse");
  auto wrong = cli.Get("/api/state");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  cli.set_basic_auth("op", "correct-horse");
  auto good = cli.Get("/api/state");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 200);
  // Credentials alone do not make a POST: the session token is still needed.
  auto post = cli.Post("/api/command/arm", "{}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 403);
  EXPECT_NE(post->body.find("token"), std::string::npos) << post->body;
  st.web.stop();
}

// The same through tp-station's command line: exit code 2 and the reason.
TEST_F(WebAuth, TheBinaryRefusesToStart) {
  const std::string exe = tp::systest::bin_dir() + "/tp-station";
  const std::vector<std::string> common = {
      "--domain", std::to_string(test_domain()), "--profile",
      tp::systest::source_dir() + "/deploy/dds/trackpilot.xml"};
  auto run = [&](const std::string& name, std::vector<std::string> args) {
    std::vector<std::string> argv{exe};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), args.begin(), args.end());
    tp::systest::Process p(name, argv, dir + "/" + name + ".log");
    const auto rc = p.wait(20s);
    std::ifstream f(dir + "/" + name + ".log");
    const std::string log((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return std::make_pair(rc.value_or(-1), log);
  };
  const auto [rc1, log1] = run("open", {"serve", "--port", "0", "--bind", "0.0.0.0"});
  EXPECT_EQ(rc1, 2) << log1;
  EXPECT_NE(log1.find("not a loopback address"), std::string::npos) << log1;
  write_auth("op:correct-horse\n", 0644);
  const auto [rc2, log2] = run("readable", {"serve", "--port", "0", "--bind", "0.0.0.0", "--set",
                                            "station.web.auth_file=" + file});
  EXPECT_EQ(rc2, 2) << log2;
  EXPECT_NE(log2.find("chmod 600"), std::string::npos) << log2;
}
