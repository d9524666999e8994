// The mission YAML reader and writer (format in mission.hpp).
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "guidance/mission.hpp"

namespace tp::guidance {
namespace {

// Index of the first byte of `s` that does not belong to well-formed UTF-8 (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos. yaml-cpp reads such bytes
// as they are but writes U+FFFD in their place, so a mission that kept them would not read back
// the same from to_yaml.
std::size_t invalid_utf8_at(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + n >= s.size()) return i;  // cut short
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return i;
    }
    i += n + 1;
  }
  return std::string::npos;
}

class Reader {
 public:
  Reader(std::string source, bool validate) : source_(std::move(source)), validate_(validate) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& why) const {
    const auto mark = at.Mark();
    std::string where = source_;
    if (mark.line >= 0) {
      where += ":" + std::to_string(mark.line + 1);
    }
    throw MissionError(where + ": " + why);
  }

  /// Rejects keys not in `allowed` and repeated keys (yaml-cpp silently keeps one of them).
  void check_keys(const YAML::Node& map, const std::string& what,
                  const std::set<std::string>& allowed) const {
    if (!map.IsMap()) {
      fail(map, what + " must be a mapping");
    }
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const auto key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::ostringstream why;
        why << "unknown key '" << key << "' in " << what << " (allowed:";
        for (const auto& a : allowed) {
          why << (a == *allowed.begin() ? " " : ", ") << a;
        }
        fail(kv.first, why.str() + ")");
      }
      if (!seen.insert(key).second) {
        std::ostringstream why;
        why << "key '" << key << "' repeated in " << what;
        fail(kv.first, why.str());
      }
    }
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) {
      fail(n, what + " must be a number");
    }
    try {
      return n.as<double>();  // ".nan" and ".inf" parse; validate_mission rejects them
    } catch (const YAML::Exception&) {
      fail(n, what + ": '" + n.Scalar() + "' is not a number");
    }
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) {
      fail(n, what + " must be a string");
    }
    const auto bad = invalid_utf8_at(n.Scalar());
    if (bad != std::string::npos) {
      fail(n, what + " is not UTF-8 text (byte " + std::to_string(bad) + ")");
    }
    return n.Scalar();
  }

  Mission mission(const YAML::Node& root) const {
    check_keys(root, "the mission",
               {"id", "description", "law", "los_k", "vehicle_length_m", "accept_radius_m",
                "link_loss", "start", "tolerance", "waypoints"});
    for (const char* key : {"id", "los_k", "vehicle_length_m", "waypoints"}) {
      if (!root[key]) {
        fail(root, std::string("missing required key '") + key + "'");
      }
    }
    Mission m;
    m.id = text(root["id"], "id");
    if (root["description"]) {
      m.description = text(root["description"], "description");
    }
    if (root["law"]) {
      try {
        m.law = parse_law(text(root["law"], "law"));
      } catch (const MissionError& e) {
        fail(root["law"], e.what());
      }
    }
    m.los_k = number(root["los_k"], "los_k");
    m.vehicle_length_m = number(root["vehicle_length_m"], "vehicle_length_m");
    if (root["accept_radius_m"]) {
      m.accept_radius_m = number(root["accept_radius_m"], "accept_radius_m");
    }
    if (const auto ll = root["link_loss"]) {
      check_keys(ll, "link_loss", {"policy", "timeout_s"});
      if (ll["policy"]) {
        const auto p = text(ll["policy"], "link_loss.policy");
        if (p == "stop") {
          m.link_loss = LinkLossPolicy::Stop;
        } else if (p == "continue") {
          m.link_loss = LinkLossPolicy::Continue;
        } else {
          fail(ll["policy"], "link_loss.policy '" + p + "' is not stop or continue");
        }
      }
      if (ll["timeout_s"]) {
        m.link_loss_timeout_s = number(ll["timeout_s"], "link_loss.timeout_s");
      }
    }
    if (const auto tol = root["tolerance"]) {
      check_keys(tol, "tolerance", {"cross_track_m", "nav_error_m"});
      const auto limit = [&](const char* key) -> std::optional<double> {
        if (!tol[key]) return std::nullopt;
        const std::string what = std::string("tolerance.") + key;
        const double v = number(tol[key], what);
        if (!(v > 0 && v <= 100)) fail(tol[key], what + " must be in (0, 100] m");
        return v;
      };
      m.tolerance.cross_track_m = limit("cross_track_m");
      m.tolerance.nav_error_m = limit("nav_error_m");
    }
    if (const auto st = root["start"]) {
      check_keys(st, "start", {"x_m", "y_m", "yaw_rad"});
      for (const char* key : {"x_m", "y_m", "yaw_rad"}) {
        if (!st[key]) {
          fail(st, std::string("start: missing '") + key + "'");
        }
      }
      m.start = Pose2{number(st["x_m"], "start.x_m"), number(st["y_m"], "start.y_m"),
                      number(st["yaw_rad"], "start.yaw_rad")};
    }
    const auto wps = root["waypoints"];
    if (!wps.IsSequence()) {
      fail(wps, "waypoints must be a list of [x_m, y_m, speed_m_s]");
    }
    if (wps.size() > kMaxMissionWaypoints) {
      fail(wps, "waypoints: " + std::to_string(wps.size()) +
                    " way points, more than the limit of " + std::to_string(kMaxMissionWaypoints));
    }
    m.waypoints.reserve(wps.size());
    for (std::size_t i = 0; i < wps.size(); ++i) {
      const auto w = wps[i];
      const std::string what = "waypoint " + std::to_string(i);
      if (!w.IsSequence() || w.size() != 3) {
        fail(w, what + ": expected [x_m, y_m, speed_m_s]");
      }
      m.waypoints.push_back({number(w[0], what + " x_m"), number(w[1], what + " y_m"),
                             number(w[2], what + " speed_m_s")});
    }
    try {
      if (validate_) validate_mission(m);
    } catch (const MissionError& e) {
      throw MissionError(source_ + ": " + e.what());
    }
    return m;
  }

 private:
  std::string source_;
  bool validate_ = true;
};

Mission parse_yaml(const std::string& text, const std::string& source_name, bool validate) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw MissionError(source_name + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) {
    throw MissionError(source_name + ": a mission must be a YAML mapping");
  }
  try {
    return Reader(source_name, validate).mission(root);
  } catch (const YAML::Exception& e) {  // e.g. a key that is not a scalar
    throw MissionError(source_name + ": " + e.what());
  }
}

bool is_csv(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && slash > dot)) return false;
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "csv";
}

// The mission id of a CSV file: its name without folder and extension, made id-safe.
std::string id_from_path(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  for (auto& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  }
  if (name.size() > kMaxMissionIdLength) name.resize(kMaxMissionIdLength);
  return name.empty() ? "csv_mission" : name;
}

Mission load(const std::string& path, bool validate) {
  std::ifstream in(path);
  if (!in) {
    throw MissionError(path + ": cannot open the mission file");
  }
  std::ostringstream s;
  s << in.rdbuf();
  if (is_csv(path)) {
    return parse_mission_csv(s.str(), path, id_from_path(path), validate);
  }
  return parse_yaml(s.str(), path, validate);
}

}  // namespace

Mission parse_mission_yaml(const std::string& text, const std::string& source_name) {
  return parse_yaml(text, source_name, true);
}

Mission load_mission_file(const std::string& path) {
  return load(path, true);
}

Mission read_mission_file(const std::string& path) {
  return load(path, false);
}

std::string to_yaml(const Mission& m) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);  // exact round trip of every double
  e << YAML::BeginMap;
  e << YAML::Key << "id" << YAML::Value << m.id;
  if (!m.description.empty()) {
    e << YAML::Key << "description" << YAML::Value << m.description;
  }
  e << YAML::Key << "law" << YAML::Value << to_string(m.law);
  e << YAML::Key << "los_k" << YAML::Value << m.los_k;
  e << YAML::Key << "vehicle_length_m" << YAML::Value << m.vehicle_length_m;
  e << YAML::Key << "accept_radius_m" << YAML::Value << m.accept_radius_m;
  e << YAML::Key << "link_loss" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "policy" << YAML::Value
    << (m.link_loss == LinkLossPolicy::Stop ? "stop" : "continue");
  e << YAML::Key << "timeout_s" << YAML::Value << m.link_loss_timeout_s << YAML::EndMap;
  if (m.start) {
    e << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "x_m" << YAML::Value << m.start->x_m;
    e << YAML::Key << "y_m" << YAML::Value << m.start->y_m;
    e << YAML::Key << "yaw_rad" << YAML::Value << m.start->yaw_rad << YAML::EndMap;
  }
  if (m.tolerance.cross_track_m || m.tolerance.nav_error_m) {
    e << YAML::Key << "tolerance" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (m.tolerance.cross_track_m)
      e << YAML::Key << "cross_track_m" << YAML::Value << *m.tolerance.cross_track_m;
    if (m.tolerance.nav_error_m)
      e << YAML::Key << "nav_error_m" << YAML::Value << *m.tolerance.nav_error_m;
    e << YAML::EndMap;
  }
  e << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : m.waypoints) {
    e << YAML::Flow << YAML::BeginSeq << w.x_m << w.y_m << w.speed_m_s << YAML::EndSeq;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace tp::guidance
