// The web server's parameters (station.web.*) and options.
#include <CLI/CLI.hpp>

#include "station/web.hpp"
#include "station/web/guard.hpp"

namespace tp::station {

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
           "wall time without a sample after which the web page shows data as stale")
      .add(p + "auth_file", &auth_file,
           "credentials for the web page, one per line: 'user:password' (HTTP Basic) or a token "
           "(Authorization: Bearer TOKEN, or the Basic password with any user); '#' comments; "
           "mode 600; required when --bind is not a loopback address; empty: none")
      .add(p + "allowed_hosts", &allowed_hosts,
           "further names the web page is reached by (Host header, 'name' or 'name:port', "
           "comma-separated); the bound address, localhost and 127.0.0.1 always are")
      .add(p + "future_tolerance_s", &future_tolerance_s, "s", 0.1, 3600,
           "a sample stamped further ahead of the station's clock is rejected and counted")
      .add(p + "max_request_kib", &max_request_kib, "KiB", 1, 65536,
           "largest HTTP request body (413 beyond it)")
      .add(p + "io_timeout_s", &io_timeout_s, "s", 0.5, 60, "HTTP socket read and write timeout");
}

void WebParams::validate() const {
  tp::params::require((bed_length_m == 0) == (bed_width_m == 0),
                      "station.web: bed_length_m and bed_width_m are both set or both 0 (fit the "
                      "mission)");
  if (!auth_file.empty()) {
    try {
      web::load_auth_file(auth_file);
    } catch (const std::exception& e) {
      throw tp::params::ParamError(std::string("station.web.auth_file: ") + e.what());
    }
  }
}

void add_web_options(CLI::App& sub, WebParams& p) {
  sub.add_option("--auth-file", p.auth_file,
                 "credentials for the web page (station.web.auth_file): lines 'user:password' "
                 "(HTTP Basic) or a token (Bearer); mode 600; required off loopback");
}

}  // namespace tp::station
