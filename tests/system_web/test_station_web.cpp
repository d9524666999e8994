// The station's web page (tp-station serve) against the simulated stack over Fast DDS: headless
// Chromium driven through chromedriver (W3C WebDriver over HTTP, from C++), every check read from
// the DOM the page fills in and cross-checked with what the test itself reads on the bus.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "guidance/mission.hpp"
#include "stack.hpp"
#include "stack_bus.hpp"

using namespace std::chrono_literals;
using json = nlohmann::json;
using tp::systest::Process;
using tp::systest::Stack;

namespace {

const char* kChromedriver = "/usr/bin/chromedriver";
const char* kChromium = "/usr/bin/chromium";

std::string mission_file(const std::string& name) {
  return tp::systest::source_dir() + "/deploy/missions/" + name + ".yaml";
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

/// A TCP port free at the time of asking (the kernel's pick for port 0).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/// Polls `pred` every 100 ms until it holds or `limit` passes.
bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return pred();
}

/// The port tp-station serve printed ("serving http://127.0.0.1:PORT/"), once it did.
std::optional<int> serving_port(Process& p, std::chrono::seconds limit) {
  std::optional<int> port;
  const std::regex re(R"(serving http://[0-9.]+:([0-9]+)/)");
  eventually(
      [&] {
        std::smatch m;
        const std::string log = read_file(p.log());
        if (std::regex_search(log, m, re)) port = std::stoi(m[1]);
        return port.has_value() || !p.alive();
      },
      limit);
  return port;
}

/// The number shown in a text field, NaN for "-" or anything else that is not one.
double number(const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    return used > 0 ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

std::string base64_decode(const std::string& in) {
  std::string out;
  int val = 0, bits = -8;
  for (unsigned char c : in) {
    int d;
    if (c >= 'A' && c <= 'Z')
      d = c - 'A';
    else if (c >= 'a' && c <= 'z')
      d = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      d = c - '0' + 52;
    else if (c == '+')
      d = 62;
    else if (c == '/')
      d = 63;
    else
      continue;  // padding, line breaks
    val = (val << 6) + d;
    bits += 6;
    if (bits >= 0) {
      out.push_back(static_cast<char>((val >> bits) & 0xff));
      bits -= 8;
    }
  }
  return out;
}

/// A W3C WebDriver session on chromedriver, headless Chromium.
class WebDriver {
 public:
  WebDriver(int port, const std::string& profile_dir) : cli_("127.0.0.1", port) {
    cli_.set_connection_timeout(5);
    cli_.set_read_timeout(60);
    const json caps = {{"capabilities",
                        {{"alwaysMatch",
                          {{"browserName", "chrome"},
                           {"goog:chromeOptions",
                            {{"binary", kChromium},
                             {"args",
                              {"--headless=new", "--no-sandbox", "--disable-gpu",
                               "--disable-dev-shm-usage", "--disable-background-networking",
                               "--window-size=1400,1250", "--user-data-dir=" + profile_dir}}}}}}}}};
    const json r = call("POST", "/session", caps);
    session_ = r.at("value").at("sessionId").get<std::string>();
  }
  ~WebDriver() {
    try {
      if (!session_.empty()) call("DELETE", "/session/" + session_, nullptr);
    } catch (const std::exception&) {
    }
  }
  WebDriver(const WebDriver&) = delete;
  WebDriver& operator=(const WebDriver&) = delete;

  void go(const std::string& url) { call("POST", path("/url"), {{"url", url}}); }
  /// The id of the first element matching the CSS selector, empty when there is none.
  std::string find(const std::string& css) {
    json r;
    if (!try_call("POST", path("/element"), {{"using", "css selector"}, {"value", css}}, r))
      return "";
    return r.at("value").begin().value().get<std::string>();
  }
  int count(const std::string& css) {
    return static_cast<int>(
        call("POST", path("/elements"), {{"using", "css selector"}, {"value", css}})
            .at("value")
            .size());
  }
  /// The rendered text of the first element matching `css` ("" when absent).
  std::string text(const std::string& css) {
    const std::string e = find(css);
    if (e.empty()) return "";
    json r;
    if (!try_call("GET", path("/element/" + e + "/text"), nullptr, r)) return "";
    return r.at("value").get<std::string>();
  }
  void click(const std::string& css) {
    const std::string e = find(css);
    if (e.empty()) throw std::runtime_error("no element " + css + " to click");
    call("POST", path("/element/" + e + "/click"), json::object());
  }
  std::string screenshot_png() {
    return base64_decode(call("GET", path("/screenshot"), nullptr).at("value").get<std::string>());
  }

 private:
  std::string path(const std::string& p) const { return "/session/" + session_ + p; }
  bool try_call(const std::string& method, const std::string& p, const json& body, json& out) {
    httplib::Result r = method == "GET" ? cli_.Get(p.c_str())
                        : method == "DELETE"
                            ? cli_.Delete(p.c_str())
                            : cli_.Post(p.c_str(), body.dump(), "application/json");
    if (!r) throw std::runtime_error("webdriver: no answer to " + method + " " + p);
    out = json::parse(r->body, nullptr, false);
    last_error_ = r->status == 200 ? "" : r->body.substr(0, 400);
    return r->status == 200;
  }
  json call(const std::string& method, const std::string& p, const json& body) {
    json out;
    if (!try_call(method, p, body, out))
      throw std::runtime_error("webdriver: " + method + " " + p + ": " + last_error_);
    return out;
  }
  httplib::Client cli_;
  std::string session_, last_error_;
};

std::vector<std::string> serve_argv(const std::vector<std::string>& common) {
  std::vector<std::string> a{tp::systest::bin_dir() + "/tp-station", "serve", "--port", "0"};
  a.insert(a.end(), common.begin(), common.end());
  return a;
}

}  // namespace

// Without a vehicle: the page is the embedded copy of services/station/web/, a POST without the
// session token is a 403, an unknown command a 400 with the reason, and a command with no
// guidance on the bus a 503 with the reason.
TEST(StationWeb, ServesTheEmbeddedPageAndRejectsBadCommands) {
  const int domain = 20 + (getpid() * 11 + 101) % 200;
  const std::string dir = std::filesystem::temp_directory_path().string() + "/tp-systest-web-api-" +
                          std::to_string(getpid());
  std::filesystem::create_directories(dir);
  Process serve("serve",
                serve_argv({"--domain", std::to_string(domain), "--profile",
                            tp::systest::source_dir() + "/deploy/dds/trackpilot.xml"}),
                dir + "/serve.log");
  const auto port = serving_port(serve, 20s);
  ASSERT_TRUE(port) << Stack::tail(serve.log());
  httplib::Client cli("127.0.0.1", *port);
  cli.set_read_timeout(30);
  const std::string web = tp::systest::source_dir() + "/services/station/web/";
  for (const auto& [url, file] : std::vector<std::pair<std::string, std::string>>{
           {"/", "index.html"}, {"/app.js", "app.js"}, {"/style.css", "style.css"}}) {
    auto r = cli.Get(url.c_str());
    ASSERT_TRUE(r) << url;
    EXPECT_EQ(r->status, 200) << url;
    EXPECT_EQ(r->body, read_file(web + file)) << url << " differs from " << file;
  }
  // Every POST carries the session token the page reads from /api/session; without it, 403.
  auto session = cli.Get("/api/session");
  ASSERT_TRUE(session);
  ASSERT_EQ(session->status, 200) << session->body;
  const httplib::Headers tok{
      {"X-TP-Token", json::parse(session->body)["token"].get<std::string>()}};
  auto no_token = cli.Post("/api/command/arm", "", "application/json");
  ASSERT_TRUE(no_token);
  EXPECT_EQ(no_token->status, 403) << no_token->body;
  auto bogus = cli.Post("/api/command/bogus", tok, "", "application/json");
  ASSERT_TRUE(bogus);
  EXPECT_EQ(bogus->status, 400);
  const json b = json::parse(bogus->body);
  EXPECT_FALSE(b["accepted"].get<bool>());
  EXPECT_NE(b["error"].get<std::string>().find("unknown command 'bogus'"), std::string::npos)
      << bogus->body;
  EXPECT_NE(b["error"].get<std::string>().find("arm"), std::string::npos) << bogus->body;
  auto arm = cli.Post("/api/command/arm", tok, "", "application/json");
  ASSERT_TRUE(arm);
  EXPECT_EQ(arm->status, 503) << arm->body;
  EXPECT_NE(arm->body.find("no guidance"), std::string::npos) << arm->body;
  auto upload = cli.Post("/api/upload", tok, "", "application/json");
  ASSERT_TRUE(upload);
  EXPECT_EQ(upload->status, 404) << upload->body;
  EXPECT_NE(upload->body.find("no mission file"), std::string::npos) << upload->body;
  auto state = cli.Get("/api/state");
  ASSERT_TRUE(state);
  const json st = json::parse(state->body);
  EXPECT_TRUE(st["status"].is_null());
  EXPECT_EQ(st["bed"]["length_m"].get<double>(), 6.0);
  EXPECT_EQ(st["bed"]["width_m"].get<double>(), 3.7);
  EXPECT_EQ(st["domain"].get<int>(), domain);
  serve.terminate();
  EXPECT_EQ(serve.wait(0ms).value_or(-1), 0) << Stack::tail(serve.log());
}

// The whole page in headless Chromium: the uploaded mission's way points, the live pose, the
// services' health, and real clicks on arm, start, pause, resume, abort that make the vehicle
// answer (read from the page, cross-checked on the bus); a screenshot is kept.
TEST(StationWeb, PageShowsTheVehicleAndDrivesTheMission) {
  if (!std::filesystem::exists(kChromedriver) || !std::filesystem::exists(kChromium))
    GTEST_SKIP() << "needs " << kChromedriver << " and " << kChromium;
  const std::string m = mission_file("lane_change_0p1");
  const auto mission = tp::guidance::load_mission_file(m);
  // 2x real time: the browser shares the 2 cores with six processes.
  Stack s("web", m, 2.0);
  std::string logs_dir = s.dir();
  auto logs = [&] {
    std::string out;
    for (const char* n : {"serve", "station", "guidance", "chromedriver", "plant"})
      out += std::string(n) + ":\n" + Stack::tail(logs_dir + "/" + n + ".log", 8);
    return out;
  };
  // --mission: the page shows the path even when the server joins after an upload (an upload
  // by another station may come and go before the two discover each other), and can upload it.
  auto argv = serve_argv(s.common_args());
  argv.insert(argv.end(), {"--mission", m});
  Process serve("serve", argv, s.dir() + "/serve.log");
  const auto port = serving_port(serve, 20s);
  ASSERT_TRUE(port) << logs();
  const std::string url = "http://127.0.0.1:" + std::to_string(*port) + "/";

  tp::bus::Bus bus(tp::systest::bus_options(s, "systest_web"));
  auto nav_r = bus.reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState);
  auto status_r =
      bus.reader<tp::msg::PathStatus>(tp::bus::topic::kPathStatus, tp::bus::qos::kState);
  auto health_r = bus.reader<tp::msg::Health>(tp::bus::topic::kHealth, tp::bus::qos::kDiagnostics);
  auto bus_status = [&]() -> std::optional<tp::msg::PathStatus> {
    status_r->take();
    return status_r->last();
  };
  auto bus_nav = [&]() -> std::optional<tp::msg::NavState> {
    nav_r->take();
    return nav_r->last();
  };

  // The upload path the other system tests use; the server sees the Mission on the bus.
  ASSERT_EQ(s.station({"upload", m}, 60s), 0) << logs();

  const int cd_port = free_port();
  // Niced (the browser inherits it): the vehicle's processes come first on a loaded machine.
  Process chromedriver(
      "chromedriver",
      {"/usr/bin/nice", "-n", "10", kChromedriver, "--port=" + std::to_string(cd_port)},
      s.dir() + "/chromedriver.log");
  httplib::Client cd("127.0.0.1", cd_port);
  ASSERT_TRUE(eventually(
      [&] {
        auto r = cd.Get("/status");
        return r && r->status == 200 && json::parse(r->body)["value"]["ready"] == true;
      },
      15s))
      << logs();
  auto wd = std::make_unique<WebDriver>(cd_port, s.dir() + "/chrome-profile");
  wd->go(url);

  // The mission's way points, as uploaded.
  ASSERT_TRUE(eventually(
      [&] {
        const std::string t = wd->text("#wp-count");
        return t.rfind("lane_change_0p1: 4 (", 0) == 0 && t.find("loaded)") != std::string::npos;
      },
      20s))
      << wd->text("#wp-count") << "\n"
      << logs();
  ASSERT_EQ(wd->count("#waypoints li.wp"), static_cast<int>(mission.waypoints.size()));
  for (size_t i = 0; i < mission.waypoints.size(); ++i) {
    const auto& w = mission.waypoints[i];
    char want[64];
    std::snprintf(want, sizeof want, "%.2f, %.2f @ %.2f m/s", w.x_m, w.y_m, w.speed_m_s);
    EXPECT_EQ(wd->text("#waypoints li.wp:nth-child(" + std::to_string(i + 1) + ")"), want);
  }
  EXPECT_EQ(wd->text("#state"), "LOADED");
  EXPECT_EQ(wd->text("#mission-id"), "lane_change_0p1");
  EXPECT_EQ(wd->text("#bed-size"), "6 m x 3.7 m");

  // The pose on the page is the bus's NavState (the vehicle stands still at the start), and the
  // plant's truth is shown beside it.
  auto pose_matches = [&](double tol) {
    const double px = number(wd->text("#nav-x")), py = number(wd->text("#nav-y"));
    const auto n = bus_nav();
    return n && std::abs(px - n->pose().x_m()) < tol && std::abs(py - n->pose().y_m()) < tol;
  };
  EXPECT_TRUE(eventually([&] { return pose_matches(0.02); }, 10s))
      << "page " << wd->text("#nav-x") << ", " << wd->text("#nav-y") << "; bus "
      << (bus_nav() ? bus_nav()->pose().x_m() : NAN) << "\n"
      << logs();
  EXPECT_NEAR(number(wd->text("#nav-x")), mission.start->x_m, 0.1);
  EXPECT_NEAR(number(wd->text("#nav-y")), mission.start->y_m, 0.1);
  EXPECT_NEAR(number(wd->text("#truth-x")), mission.start->x_m, 0.05);
  EXPECT_NEAR(number(wd->text("#truth-y")), mission.start->y_m, 0.05);
  EXPECT_EQ(wd->text("#link"), "link: ok");

  // Every running service's health, as the bus has it.
  std::set<std::string> on_bus;
  eventually(
      [&] {
        for (const auto& h : health_r->take()) on_bus.insert(h.service().to_string());
        return on_bus.size() >= 5;
      },
      10s);
  for (const char* svc : {"plant", "motor_io", "fusion", "guidance", "control"}) {
    EXPECT_TRUE(on_bus.count(svc)) << svc << " has no health on the bus";
    EXPECT_TRUE(
        eventually([&] { return wd->text(std::string("#health-") + svc).rfind(svc, 0) == 0; }, 10s))
        << svc << " missing from the page's health list: " << wd->text("#health");
  }
  for (const auto& svc : on_bus) {
    EXPECT_TRUE(eventually([&] { return !wd->find("#health-" + svc).empty(); }, 5s))
        << svc << " is on the bus but not on the page: " << wd->text("#health");
  }

  // What the page, the server and the bus say, for failure messages.
  auto diag = [&] {
    std::ostringstream o;
    o << "page: state " << wd->text("#state") << ", progress " << wd->text("#progress")
      << ", reason " << wd->text("#reason") << ", bus time " << wd->text("#bus-time") << ", conn "
      << wd->text("#conn");
    if (const auto st = bus_status())
      o << "\nbus: state " << int(st->state()) << ", progress " << st->progress() << ", reason "
        << st->reason() << ", stamp " << st->hdr().stamp_ns() * 1e-9;
    httplib::Client c("127.0.0.1", *port);
    if (auto r = c.Get("/api/state")) o << "\nserver: " << r->body.substr(0, 700);
    return o.str() + "\n" + logs();
  };
  auto click_and_answer = [&](const std::string& cmd) {
    wd->click("#btn-" + cmd);
    std::string a;
    eventually(
        [&] {
          a = wd->text("#answer");
          return a.rfind(cmd + ": ", 0) == 0 && a.find("waiting") == std::string::npos;
        },
        25s);
    return a;
  };
  auto page_state_is = [&](const std::string& st) {
    return eventually([&] { return wd->text("#state") == st; }, 10s);
  };

  // arm, then start: the vehicle runs.
  EXPECT_EQ(click_and_answer("arm"), "arm: accepted (ARMED)") << logs();
  EXPECT_TRUE(page_state_is("ARMED"));
  EXPECT_EQ(bus_status()->state(), tp::msg::MS_ARMED);
  EXPECT_EQ(click_and_answer("start"), "start: accepted (RUNNING)") << logs();
  ASSERT_TRUE(page_state_is("RUNNING")) << logs();
  std::string self_paused;
  ASSERT_TRUE(eventually(
      [&] {
        if (wd->text("#state") == "PAUSED") {
          self_paused = wd->text("#reason");
          return true;
        }
        return number(wd->text("#progress")) > 15.0 && wd->text("#state") == "RUNNING";
      },
      40s))
      << diag();
  ASSERT_TRUE(self_paused.empty()) << "the vehicle paused itself: " << self_paused << "\n"
                                   << diag();
  {
    const auto st = bus_status();
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state(), tp::msg::MS_RUNNING) << st->reason() << "\n" << logs();
    EXPECT_GT(st->progress(), 0.15);
  }
  EXPECT_LT(std::abs(number(wd->text("#xte"))), 0.1);
  EXPECT_TRUE(std::isfinite(number(wd->text("#heading-err")))) << wd->text("#heading-err");
  EXPECT_TRUE(std::isfinite(number(wd->text("#eta")))) << wd->text("#eta");
  EXPECT_GT(number(wd->text("#nav-x")), mission.start->x_m + 0.3);  // it moved along x

  // A screenshot of the running mission, kept in the test's folder.
  const std::string png = wd->screenshot_png();
  const std::string shot = s.dir() + "/station_web.png";
  std::ofstream(shot, std::ios::binary) << png;
  std::cout << "screenshot: " << shot << " (" << png.size() << " bytes)\n";
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(png.size(), 20000u);

  // pause: it stops where it is.
  EXPECT_EQ(click_and_answer("pause"), "pause: accepted (PAUSED)") << logs();
  EXPECT_TRUE(page_state_is("PAUSED"));
  // The page shows the reason the bus gives ("paused by operator").
  EXPECT_TRUE(
      eventually([&] { return wd->text("#reason") == bus_status()->reason().to_string(); }, 5s))
      << wd->text("#reason") << " vs " << bus_status()->reason();
  EXPECT_NE(wd->text("#reason"), "-");
  std::this_thread::sleep_for(1s);  // 2 s of bus time: the tracks have stopped
  const double p1 = bus_status()->progress();
  std::this_thread::sleep_for(1s);
  const auto paused = bus_status();
  EXPECT_EQ(paused->state(), tp::msg::MS_PAUSED);
  EXPECT_LT(paused->progress() - p1, 0.005);
  EXPECT_TRUE(eventually([&] { return pose_matches(0.02); }, 5s)) << logs();

  // resume: it goes on.
  EXPECT_EQ(click_and_answer("resume"), "resume: accepted (RUNNING)") << logs();
  EXPECT_TRUE(eventually(
      [&] {
        const auto st = bus_status();
        return st && st->state() == tp::msg::MS_RUNNING && st->progress() > p1 + 0.03;
      },
      20s))
      << logs();

  // abort; a start then is refused, and the page shows the vehicle's reason.
  EXPECT_EQ(click_and_answer("abort"), "abort: accepted (ABORTED)") << logs();
  EXPECT_TRUE(page_state_is("ABORTED"));
  EXPECT_EQ(bus_status()->state(), tp::msg::MS_ABORTED);
  const std::string refused = click_and_answer("start");
  EXPECT_EQ(refused, "start: refused: " + bus_status()->reason().to_string() + " (ABORTED)");
  EXPECT_NE(refused.find("not armed"), std::string::npos) << refused;
  EXPECT_EQ(click_and_answer("disarm"), "disarm: accepted (LOADED)") << logs();

  // The page's own upload: the mission then comes from the bus.
  EXPECT_EQ(click_and_answer("upload"), "upload: accepted (LOADED)") << logs();
  EXPECT_TRUE(
      eventually([&] { return wd->text("#wp-count") == "lane_change_0p1: 4 (bus, loaded)"; }, 10s))
      << wd->text("#wp-count");

  wd.reset();  // ends the browser session before chromedriver stops
  chromedriver.terminate();
  EXPECT_TRUE(serve.alive()) << logs();
  serve.terminate();
  EXPECT_EQ(serve.wait(0ms).value_or(-1), 0) << logs();
  EXPECT_TRUE(s.dead().empty()) << logs();
}
