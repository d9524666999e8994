#include "station/web/guard.hpp"

#include <arpa/inet.h>
#include <sys/random.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tp::station::web {

namespace {

constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
    return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Length of the UTF-8 sequence led by `b` (0: not a lead byte) and the allowed range of its
/// second byte (RFC 3629 table 3-7: no overlongs, no surrogates, nothing above U+10FFFF).
int lead_length(unsigned char b, unsigned char& lo, unsigned char& hi) {
  lo = 0x80;
  hi = 0xBF;
  if (b >= 0xC2 && b <= 0xDF) return 2;
  if (b == 0xE0) {
    lo = 0xA0;
    return 3;
  }
  if ((b >= 0xE1 && b <= 0xEC) || b == 0xEE || b == 0xEF) return 3;
  if (b == 0xED) {
    hi = 0x9F;
    return 3;
  }
  if (b == 0xF0) {
    lo = 0x90;
    return 4;
  }
  if (b >= 0xF1 && b <= 0xF3) return 4;
  if (b == 0xF4) {
    hi = 0x8F;
    return 4;
  }
  return 0;
}

/// Characters that change how the rest of a line is shown (bidirectional overrides and
/// isolates): a forged reason could otherwise print backwards.
bool is_format_control(std::uint32_t cp) {
  return (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

}  // namespace

std::string sanitize_text(std::string_view in, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(in.size(), max_bytes));
  auto put = [&](std::string_view piece) {
    if (out.size() + piece.size() > max_bytes) return false;
    out.append(piece);
    return true;
  };
  std::size_t i = 0;
  while (i < in.size()) {
    const auto b = static_cast<unsigned char>(in[i]);
    if (b < 0x80) {
      ++i;
      if (b == '\t' || b == '\n' || b == '\r') {
        if (!put(" ")) break;
      } else if (b >= 0x20 && b != 0x7F) {
        const char c = static_cast<char>(b);
        if (!put(std::string_view(&c, 1))) break;
      }
      continue;
    }
    unsigned char lo = 0, hi = 0;
    const int len = lead_length(b, lo, hi);
    if (len == 0) {  // a stray continuation byte or a byte never valid in UTF-8
      ++i;
      if (!put(kReplacement)) break;
      continue;
    }
    // The maximal valid prefix of the sequence; a broken one is replaced as one U+FFFD.
    int got = 1;
    std::uint32_t cp = b & (0xFF >> (len + 1));
    while (got < len && i + got < in.size()) {
      const auto c = static_cast<unsigned char>(in[i + got]);
      const unsigned char l = got == 1 ? lo : 0x80, h = got == 1 ? hi : 0xBF;
      if (c < l || c > h) break;
      cp = (cp << 6) | (c & 0x3F);
      ++got;
    }
    if (got < len) {
      i += got;
      if (!put(kReplacement)) break;
      continue;
    }
    const std::string_view seq = in.substr(i, len);
    i += len;
    if ((cp >= 0x80 && cp <= 0x9F) || is_format_control(cp)) continue;  // C1 controls
    if (!put(seq)) break;
  }
  return out;
}

FieldCheck& FieldCheck::finite(const char* field, double v, double abs_max) {
  if (!why_.empty()) return *this;
  if (!std::isfinite(v)) {
    why_ = std::string(field) + " is " + number(v);
  } else if (std::abs(v) > abs_max) {
    why_ = std::string(field) + " " + number(v) + " beyond +-" + number(abs_max);
  }
  return *this;
}

FieldCheck& FieldCheck::within(const char* field, double v, double lo, double hi) {
  if (!why_.empty()) return *this;
  if (!std::isfinite(v)) {
    why_ = std::string(field) + " is " + number(v);
  } else if (v < lo || v > hi) {
    why_ =
        std::string(field) + " " + number(v) + " outside [" + number(lo) + ", " + number(hi) + "]";
  }
  return *this;
}

FieldCheck& FieldCheck::angle(const char* field, double v_rad) {
  const double lim = M_PI + FieldLimits::kAngleSlack_rad;
  return within(field, v_rad, -lim, lim);
}

FieldCheck& FieldCheck::stamp(std::int64_t stamp_ns, std::int64_t now_ns, double future_s) {
  if (!why_.empty()) return *this;
  if (stamp_ns < 0) {
    why_ = "stamp " + std::to_string(stamp_ns) + " ns is negative";
  } else if (now_ns >= 0 && static_cast<double>(stamp_ns - now_ns) > future_s * 1e9) {
    why_ = "stamp " + number(static_cast<double>(stamp_ns - now_ns) * 1e-9) +
           " s in the future (more than " + number(future_s) + " s)";
  }
  return *this;
}

FieldCheck& FieldCheck::require(bool ok, const std::string& why) {
  if (why_.empty() && !ok) why_ = why;
  return *this;
}

bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i]);
  return diff == 0;
}

std::string random_hex(std::size_t n_bytes) {
  std::string raw(n_bytes, '\0');
  std::size_t got = 0;
  while (got < n_bytes) {
    const ssize_t r = ::getrandom(raw.data() + got, n_bytes - got, 0);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("getrandom: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(r);
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : raw) {
    out.push_back(hex[c >> 4]);
    out.push_back(hex[c & 15]);
  }
  return out;
}

std::optional<std::string> base64_decode(std::string_view in) {
  while (!in.empty() && in.back() == '=') in.remove_suffix(1);
  std::string out;
  std::uint32_t val = 0;
  int bits = 0;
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
      return std::nullopt;
    val = (val << 6) | static_cast<std::uint32_t>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((val >> bits) & 0xFF));
    }
  }
  return out;
}

bool AuthConfig::accepts(std::string_view authorization) const {
  const auto sp = authorization.find(' ');
  if (sp == std::string_view::npos) return false;
  const std::string scheme = lower(std::string(authorization.substr(0, sp)));
  std::string_view cred = authorization.substr(sp + 1);
  while (!cred.empty() && cred.front() == ' ') cred.remove_prefix(1);
  bool ok = false;  // every credential is compared, so the time says nothing about which matched
  if (scheme == "bearer") {
    for (const auto& t : tokens) ok |= same_secret(cred, t);
    return ok;
  }
  if (scheme != "basic") return false;
  const auto decoded = base64_decode(cred);
  if (!decoded) return false;
  const auto colon = decoded->find(':');
  if (colon == std::string::npos) return false;
  const std::string user = decoded->substr(0, colon), password = decoded->substr(colon + 1);
  for (const auto& l : logins) {
    const bool user_ok = same_secret(user, l.user);
    const bool password_ok = same_secret(password, l.password);  // compared even if not user_ok
    ok |= user_ok && password_ok;
  }
  for (const auto& t : tokens) ok |= same_secret(password, t);
  return ok;
}

AuthConfig load_auth_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error("auth file " + path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("auth file " + path + ": not a regular file");
  if (st.st_mode & (S_IROTH | S_IWOTH)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error("auth file " + path + " is readable or writable by others (mode " +
                             mode + "): chmod 600 " + path);
  }
  std::ifstream f(path);
  if (!f) throw std::runtime_error("auth file " + path + ": cannot be read");
  AuthConfig a;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = "auth file " + path + " line " + std::to_string(n) + ": ";
    for (unsigned char c : line)
      if (c < 0x20 || c == 0x7F) throw std::runtime_error(where + "control character");
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      if (t.find_first_of(" \t") != std::string::npos)
        throw std::runtime_error(where + "a token has no spaces");
      if (t.size() < 8) throw std::runtime_error(where + "token shorter than 8 characters");
      a.tokens.push_back(t);
    } else {
      AuthConfig::Login l{line.substr(0, colon), line.substr(colon + 1)};
      if (l.user.empty()) throw std::runtime_error(where + "empty user name before ':'");
      if (l.password.size() < 8)
        throw std::runtime_error(where + "password shorter than 8 characters");
      a.logins.push_back(std::move(l));
    }
  }
  if (!a.enabled())
    throw std::runtime_error("auth file " + path +
                             ": no credential (lines 'user:password' or a token)");
  return a;
}

namespace {

std::string unbracket(const std::string& a) {
  if (a.size() >= 2 && a.front() == '[' && a.back() == ']') return a.substr(1, a.size() - 2);
  return a;
}

bool is_ipv4(const std::string& a) {
  in_addr x{};
  return ::inet_pton(AF_INET, a.c_str(), &x) == 1;
}

bool is_ipv6(const std::string& a) {
  in6_addr x{};
  return ::inet_pton(AF_INET6, a.c_str(), &x) == 1;
}

/// Splits "host:port" / "[v6]:port" / "host"; port -1 when absent, -2 when malformed.
std::pair<std::string, int> split_host(const std::string& h) {
  std::string name = h, port;
  if (!h.empty() && h.front() == '[') {
    const auto e = h.find(']');
    if (e == std::string::npos) return {h, -2};
    name = h.substr(0, e + 1);
    if (e + 1 < h.size()) {
      if (h[e + 1] != ':') return {h, -2};
      port = h.substr(e + 2);
    } else {
      return {name, -1};
    }
  } else {
    const auto c = h.rfind(':');
    if (c == std::string::npos) return {h, -1};
    if (h.find(':') != c) return {h, -2};  // an IPv6 literal must be bracketed in Host
    name = h.substr(0, c);
    port = h.substr(c + 1);
  }
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos)
    return {name, -2};
  return {name, std::stoi(port)};
}

}  // namespace

bool is_loopback_address(const std::string& bind) {
  const std::string a = unbracket(lower(bind));
  if (a == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, a.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, a.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;
}

bool is_wildcard_address(const std::string& bind) {
  const std::string a = unbracket(bind);
  if (a.empty() || a == "*") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, a.c_str(), &v4) == 1) return v4.s_addr == INADDR_ANY;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, a.c_str(), &v6) == 1) return IN6_IS_ADDR_UNSPECIFIED(&v6);
  return false;
}

RequestGuard::RequestGuard(std::string bind, int port, const std::string& extra_hosts,
                           AuthConfig auth, std::string token)
    : bind_(std::move(bind)),
      port_(port),
      any_ip_literal_(is_wildcard_address(bind_)),
      auth_(std::move(auth)),
      token_(std::move(token)) {
  const std::string p = ":" + std::to_string(port_);
  std::vector<std::string> no_port;
  auto add = [&](std::string h) {
    h = lower(h);
    if (std::find(hosts_.begin(), hosts_.end(), h) == hosts_.end()) hosts_.push_back(h);
    // Port 80 may be left out of Host.
    if (port_ == 80 && h.size() > 3 && h.compare(h.size() - 3, 3, ":80") == 0)
      no_port.push_back(h.substr(0, h.size() - 3));
  };
  if (!any_ip_literal_) {
    const std::string b = unbracket(bind_);
    add((is_ipv6(b) ? "[" + b + "]" : b) + p);
  }
  add("localhost" + p);
  add("127.0.0.1" + p);
  add("[::1]" + p);
  std::string list = extra_hosts;
  std::replace(list.begin(), list.end(), ',', ' ');
  std::istringstream in(list);
  for (std::string h; in >> h;) {
    const auto [name, hp] = split_host(h);
    add(hp >= 0 ? h : name + p);
  }
  for (const auto& h : no_port) hosts_.push_back(h);
}

bool RequestGuard::host_allowed(const std::string& host_header) const {
  const std::string h = lower(trim(host_header));
  if (h.empty()) return false;
  if (std::find(hosts_.begin(), hosts_.end(), h) != hosts_.end()) return true;
  if (!any_ip_literal_) return false;
  // Bound to every interface: an IP literal names this host whatever its address (a rebinding
  // attack needs a DNS name), so any literal with the server's port is accepted.
  const auto [name, port] = split_host(h);
  if (port == -2 || (port == -1 && port_ != 80) || (port >= 0 && port != port_)) return false;
  if (!name.empty() && name.front() == '[') return is_ipv6(unbracket(name));
  return is_ipv4(name);
}

std::optional<Refusal> RequestGuard::check_host_and_auth(const RequestView& r) const {
  if (!r.host || r.host->empty())
    return Refusal{403, "host", "no Host header: the request must name this station"};
  if (!host_allowed(*r.host)) {
    return Refusal{403, "host",
                   "Host '" + sanitize_text(*r.host, 100) + "' is not this station (" +
                       hosts_.front() +
                       ", ...; station.web.allowed_hosts adds a name the station is reached by)"};
  }
  if (auth_.enabled() && !(r.authorization && auth_.accepts(*r.authorization))) {
    return Refusal{401, "auth",
                   r.authorization ? "the credentials are not in the station's auth file"
                                   : "authentication required (HTTP Basic or a Bearer token)"};
  }
  return std::nullopt;
}

std::optional<Refusal> RequestGuard::check(const RequestView& r) const {
  if (auto no = check_host_and_auth(r)) return no;
  if (r.method == "GET" || r.method == "HEAD") return std::nullopt;
  if (r.sec_fetch_site && lower(trim(*r.sec_fetch_site)) != "same-origin") {
    return Refusal{403, "cross_site",
                   "cross-site request refused (Sec-Fetch-Site: " +
                       sanitize_text(*r.sec_fetch_site, 40) + ")"};
  }
  if (r.origin && lower(trim(*r.origin)) != "http://" + lower(trim(*r.host))) {
    return Refusal{403, "origin",
                   "Origin '" + sanitize_text(*r.origin, 100) + "' is not this station (http://" +
                       sanitize_text(*r.host, 100) + ")"};
  }
  if (!r.token || r.token->empty()) {
    return Refusal{403, "token",
                   "no X-TP-Token header: every POST carries the session token of GET "
                   "/api/session"};
  }
  if (!same_secret(trim(*r.token), token_)) {
    return Refusal{403, "token",
                   "X-TP-Token is not this station's session token (reload the page)"};
  }
  std::string type = r.content_type ? lower(*r.content_type) : "";
  type = trim(type.substr(0, type.find(';')));
  if (type != "application/json") {
    return Refusal{415, "content_type",
                   "Content-Type must be application/json (got '" +
                       sanitize_text(r.content_type.value_or(""), 60) + "')"};
  }
  return std::nullopt;
}

}  // namespace tp::station::web
