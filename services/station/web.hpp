// The station's web page: a small HTTP server (cpp-httplib) that shows the bed map with the
// planned path, the live vehicle pose and its trail (and the simulation truth when the plant
// publishes it), tracking errors over time, every service's health and the path status, and
// sends the operator's mission commands as `tp-station command` does.
//
// HTTP API (JSON from nlohmann-json):
//   GET  /                     the page (assets embedded at build time, see web/embed.cmake)
//   GET  /api/session          {"token": ...}: the session token every POST carries
//   GET  /api/state            everything the page draws (see state_json in web.cpp), with
//                              "rejected": per topic, the samples refused (count, last reason)
//   POST /api/command/<name>   arm|disarm|start|pause|resume|abort: sends a MissionCommand and
//                              answers 202 {"seq", "id", "pending": true} at once; the vehicle's
//                              answer (accepted, state, reason, or an error after
//                              station.answer_timeout_s) appears in /api/state "answers" and
//                              "last_answer" with that seq. 400 for an unknown name, 503
//                              without guidance, 429 while too many commands wait
//   POST /api/upload           uploads the mission given with --mission (404 without one);
//                              answered like a command
//
// Every request must name this server in Host (DNS rebinding); with an auth file
// (station.web.auth_file, required unless bound to loopback) every request carries HTTP Basic or
// Bearer credentials (401 otherwise). A POST must also carry the session token in X-TP-Token,
// an Origin (when sent) of this server and Content-Type: application/json (403 / 415 with
// {"error", "reason"} otherwise). The rules are in web/guard.hpp.
//
// Threads: the HTTP server runs on its own thread (and cpp-httplib's worker pool), the bus is
// polled on another; what they share is under one mutex, held only to copy (no handler waits
// for the vehicle, none builds JSON under it, no DDS write happens under it). The bus side also
// sends the station's heartbeat (the vehicle's link-loss policy).
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bus/service.hpp"
#include "guidance/mission.hpp"
#include "station/station.hpp"

namespace CLI {
class App;
}

namespace tp::station {

struct WebParams {
  double bed_length_m = 6.0;      ///< bed extent along world x (the paper's bin: 6.0 m); 0: mission
  double bed_width_m = 3.7;       ///< bed extent along world y (3.7 m); 0: fit the mission
  int trail_points = 2000;        ///< poses kept in the trail (oldest dropped)
  double trail_spacing_m = 0.01;  ///< a trail point every this much travel ...
  double trail_period_s = 1.0;    ///< ... or this much bus time, whichever comes first
  double history_s = 300.0;       ///< bus time of error history kept for the chart
  double history_period_s = 0.2;  ///< bus time between error history samples
  double page_poll_hz = 5.0;      ///< how often the page asks for /api/state
  double stale_s = 3.0;           ///< wall time without a sample after which data shows as stale
  /// Credentials file (format in web/guard.hpp: `user:password` or token lines, mode 600);
  /// empty: none, allowed only when bound to a loopback address.
  std::string auth_file;
  std::string allowed_hosts;        ///< further Host names the page is reached by (comma list)
  double future_tolerance_s = 5.0;  ///< bus time a sample's stamp may be ahead of the station's
  int max_request_kib = 4096;       ///< largest request body [KiB] (a 10,000-point mission)
  double io_timeout_s = 5.0;        ///< socket read and write timeout [s]

  void declare(tp::params::Registry& r, const std::string& prefix = "station.web.");
  void validate() const;
};

/// Adds the web options to a subcommand (serve, run): --auth-file sets WebParams::auth_file.
void add_web_options(CLI::App& sub, WebParams& p);

/// A web configuration that cannot be served (exit code 2): e.g. a non-loopback --bind without
/// an auth file.
struct WebConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A page asset compiled into the binary.
struct WebAsset {
  std::string path;  ///< URL path, e.g. "/app.js"
  std::string content_type;
  std::string body;
};
/// The embedded assets (generated at build time from services/station/web/).
const std::vector<WebAsset>& web_assets();

class WebServer {
 public:
  WebServer(bus::ServiceContext& ctx, const StationParams& station, const WebParams& web);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// A mission file to show before one is on the bus, and to upload with POST /api/upload.
  void set_mission_file(const tp::guidance::Mission& m);
  /// Binds `bind`:`port` (0: any free port) and starts the HTTP and bus threads. Returns the
  /// port bound; throws WebConfigError when `bind` is not a loopback address and no auth file is
  /// set, std::runtime_error with the reason when it cannot bind.
  int start(const std::string& bind, int port);
  /// Stops both threads (idempotent; the destructor calls it).
  void stop();
  /// start(), print the URL, run until ctx.stop (SIGINT/SIGTERM), stop(). Returns an exit code:
  /// 0, 2 for a WebConfigError, 1 when it cannot bind.
  int serve(const std::string& bind, int port);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tp::station
