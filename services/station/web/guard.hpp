// The station web server's input rules, free of DDS and of the HTTP library so that each one is
// unit-tested (tests/unit/station_web):
//  * text from the bus made safe for JSON and for people (sanitize_text),
//  * the numeric checks applied to every field the server reads from a topic (FieldCheck),
//  * the cross-site request checks of every request (RequestGuard: Host, Origin, the session
//    token, the content type, optional credentials),
//  * the credentials file (load_auth_file).
//
// Cross-site requests: a page on any other site can make the operator's browser POST to the
// station (a form or fetch with Content-Type text/plain needs no CORS preflight), and a DNS name
// an attacker controls can be re-pointed at 127.0.0.1 (DNS rebinding) so that even reads look
// same-origin to the browser. The defences here are the ones OWASP's CSRF prevention cheat sheet
// lists: the Host header must name this server (defeats rebinding, which carries the attacker's
// name), an Origin, when sent, must be this server's, every POST carries a per-server token the
// page can only read from a same-origin, Host-checked GET, and its body is application/json
// (which a cross-site page cannot send without a preflight the server never allows).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tp::station::web {

/// `in` as valid UTF-8 of at most `max_bytes` bytes: every invalid sequence (a stray
/// continuation byte, an overlong form, a UTF-16 surrogate, a code point above U+10FFFF, a
/// truncated sequence) becomes U+FFFD; tab, CR and LF become a space; every other control
/// character (C0, DEL, C1) is dropped. Cut at a character boundary.
std::string sanitize_text(std::string_view in, std::size_t max_bytes = 1024);

/// Plausibility bounds of the fields the web server reads: beyond them a value is garbage (a bug
/// or a forged sample), whatever its unit. World points are on a bed or a sea-floor site.
struct FieldLimits {
  static constexpr double kCoord_m = 1e5;          ///< |x|, |y| of any world point [m]
  static constexpr double kLength_m = 1e7;         ///< path lengths and distances [m]
  static constexpr double kSpeed_m_s = 100.0;      ///< |speed| [m/s]
  static constexpr double kRate_rad_s = 100.0;     ///< |yaw rate| [rad/s]
  static constexpr double kSlip = 1e3;             ///< |track slip| [-]
  static constexpr double kAge_s = 1e10;           ///< |ages| such as NavState.since_fix_s [s]
  static constexpr double kAngleSlack_rad = 1e-6;  ///< wrapped angles: (-pi, pi] + this
};

/// The first failed check of a sample's fields, as a reason for people ("heading_rad is inf").
/// A sample with any failure is rejected whole: one bad field means the producer is broken.
class FieldCheck {
 public:
  /// `v` finite and |v| <= abs_max.
  FieldCheck& finite(const char* field, double v, double abs_max);
  /// `v` finite and lo <= v <= hi.
  FieldCheck& within(const char* field, double v, double lo, double hi);
  /// A yaw or heading: finite and within [-pi, pi] (+ FieldLimits::kAngleSlack_rad).
  FieldCheck& angle(const char* field, double v_rad);
  /// A bus stamp [ns]: not negative and, once the clock has started (now_ns >= 0), at most
  /// `future_s` ahead of it.
  FieldCheck& stamp(std::int64_t stamp_ns, std::int64_t now_ns, double future_s);
  /// Fails with `why` unless `ok`.
  FieldCheck& require(bool ok, const std::string& why);
  bool ok() const { return why_.empty(); }
  const std::string& why() const { return why_; }

 private:
  std::string why_;
};

/// Constant-time equality (a credential's length may leak, its content does not).
bool same_secret(std::string_view a, std::string_view b);

/// `n` random bytes as lower-case hex (getrandom(2)); throws std::runtime_error when the kernel
/// has none to give.
std::string random_hex(std::size_t n_bytes);

/// Standard base64 (RFC 4648), padding optional; std::nullopt on any other character.
std::optional<std::string> base64_decode(std::string_view in);

/// Credentials from --auth-file. File format: one credential per line; blank lines and lines
/// starting with '#' are ignored; `user:password` is an HTTP Basic login; a line without ':' is
/// a token, sent as `Authorization: Bearer TOKEN` (a browser may give it as the Basic password
/// with any user name). Passwords and tokens have at least 8 characters.
struct AuthConfig {
  struct Login {
    std::string user, password;
  };
  std::vector<Login> logins;
  std::vector<std::string> tokens;
  bool enabled() const { return !logins.empty() || !tokens.empty(); }
  /// True when the Authorization header value grants access.
  bool accepts(std::string_view authorization) const;
};

/// Reads and checks the credentials file; throws std::runtime_error naming the file and the
/// reason: missing, not a regular file, readable or writable by others (chmod 600 it), a bad line,
/// no credential at all.
AuthConfig load_auth_file(const std::string& path);

/// True for an address only this host can reach: 127.0.0.0/8, ::1, ::ffff:127.x, "localhost".
bool is_loopback_address(const std::string& bind);
/// True for an address that binds every interface: 0.0.0.0, ::, "" .
bool is_wildcard_address(const std::string& bind);

/// Why a request was refused; `reason` is a stable code for programs and the once-per-reason log.
struct Refusal {
  int status = 403;     ///< 401, 403 or 415
  std::string reason;   ///< "host", "origin", "cross_site", "auth", "token", "content_type"
  std::string message;  ///< for people, names what was wrong
};

/// What the guard needs of a request (the HTTP library's request is not used here).
struct RequestView {
  std::string method;  ///< "GET", "POST", ...
  std::optional<std::string> host, origin, sec_fetch_site, authorization, token, content_type;
};

/// Decides whether a request may be served. Every request must name this server in Host and
/// pass the credentials when an auth file is set; a POST also needs a matching Origin (when sent),
/// the session token and Content-Type application/json.
class RequestGuard {
 public:
  /// `bind`/`port`: where the server listens. `extra_hosts`: further names the server may be
  /// reached by ("name" or "name:port", comma- or space-separated; station.web.allowed_hosts).
  RequestGuard(std::string bind, int port, const std::string& extra_hosts, AuthConfig auth,
               std::string token);
  /// std::nullopt: serve it.
  std::optional<Refusal> check(const RequestView& r) const;
  /// Only the Host and credential checks (every GET).
  std::optional<Refusal> check_host_and_auth(const RequestView& r) const;
  bool host_allowed(const std::string& host) const;
  const std::string& token() const { return token_; }
  bool auth_enabled() const { return auth_.enabled(); }
  /// The Host values accepted besides IP literals (for messages and /api/session).
  const std::vector<std::string>& hosts() const { return hosts_; }

 private:
  std::string bind_;
  int port_;
  bool any_ip_literal_;  ///< bound to every interface: any IP literal with the port is this host
  std::vector<std::string> hosts_;  ///< lower case, with the port
  AuthConfig auth_;
  std::string token_;
};

}  // namespace tp::station::web
