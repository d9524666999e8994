#include "control/slip_curve.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "params/params.hpp"

namespace tp::control {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Strict: the whole field must be a finite number ("0.1x", "", "nan" are errors).
bool parse_number(const std::string& text, double* out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (*end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::vector<SlipForcePoint> read_yaml(const std::string& path, std::string* source,
                                      std::string* fit) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw tp::params::ParamError(path + ": " + e.what());
  }
  if (!root.IsMap()) throw tp::params::ParamError(path + ": expected a mapping with 'points'");
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key != "points" && key != "source" && key != "fit") {
      throw tp::params::ParamError(path + ": unknown key '" + key +
                                   "' (allowed: points, source, fit)");
    }
  }
  if (root["source"]) *source = root["source"].as<std::string>();
  if (root["fit"]) *fit = root["fit"].as<std::string>();
  const YAML::Node pts = root["points"];
  if (!pts || !pts.IsSequence()) {
    throw tp::params::ParamError(path + ": 'points' must be a list of [slip, force_n] pairs");
  }
  std::vector<SlipForcePoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node p = pts[i];
    SlipForcePoint sp;
    if (!p.IsSequence() || p.size() != 2 || !p[0].IsScalar() || !p[1].IsScalar() ||
        !parse_number(p[0].Scalar(), &sp.slip) ||
        !parse_number(p[1].Scalar(), &sp.total_net_force_n)) {
      throw tp::params::ParamError(path + ": points[" + std::to_string(i) +
                                   "] is not a pair of finite numbers [slip, force_n]");
    }
    out.push_back(sp);
  }
  return out;
}

std::vector<SlipForcePoint> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw tp::params::ParamError(path + ": cannot open");
  std::vector<SlipForcePoint> out;
  std::string line;
  bool header_seen = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    const auto comma = t.find(',');
    if (comma == std::string::npos || t.find(',', comma + 1) != std::string::npos) {
      throw tp::params::ParamError(where + "expected two comma-separated fields");
    }
    const std::string a = trim(t.substr(0, comma));
    const std::string b = trim(t.substr(comma + 1));
    if (!header_seen) {
      if (a != "slip" || b != "total_net_force_n") {
        throw tp::params::ParamError(where + "expected the header 'slip,total_net_force_n'");
      }
      header_seen = true;
      continue;
    }
    SlipForcePoint sp;
    if (!parse_number(a, &sp.slip) || !parse_number(b, &sp.total_net_force_n)) {
      throw tp::params::ParamError(where + "'" + t + "' is not two finite numbers");
    }
    out.push_back(sp);
  }
  if (!header_seen) throw tp::params::ParamError(path + ": no 'slip,total_net_force_n' header");
  return out;
}

}  // namespace

std::string SlipCurve::check_points(const std::vector<SlipForcePoint>& points) {
  if (points.size() < 2) {
    return "slip curve needs at least 2 points, got " + std::to_string(points.size());
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].slip) || !std::isfinite(points[i].total_net_force_n)) {
      return "slip curve point " + std::to_string(i) + " is not finite";
    }
  }
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!(points[i].slip > points[i - 1].slip)) {
      return "slip curve slip is not strictly increasing at point " + std::to_string(i) + " (" +
             num(points[i - 1].slip) + " then " + num(points[i].slip) + ")";
    }
    if (!(points[i].total_net_force_n > points[i - 1].total_net_force_n)) {
      return "slip curve force is not strictly increasing at point " + std::to_string(i) + " (" +
             num(points[i - 1].total_net_force_n) + " N then " + num(points[i].total_net_force_n) +
             " N); the inverse would not be a function";
    }
  }
  return "";
}

SlipCurve SlipCurve::from_points(std::vector<SlipForcePoint> points, std::string source,
                                 std::string fit) {
  const std::string why = check_points(points);
  if (!why.empty()) throw tp::params::ParamError(why);
  SlipCurve c;
  c.points_ = std::move(points);
  c.source_ = std::move(source);
  c.fit_ = std::move(fit);
  return c;
}

SlipCurve SlipCurve::load(const std::string& path) {
  std::string source, fit;
  std::vector<SlipForcePoint> pts;
  if (ends_with(path, ".yaml") || ends_with(path, ".yml")) {
    pts = read_yaml(path, &source, &fit);
  } else if (ends_with(path, ".csv")) {
    pts = read_csv(path);
    source = path;
  } else {
    throw tp::params::ParamError(path + ": slip curve file must end in .yaml, .yml or .csv");
  }
  try {
    return from_points(std::move(pts), std::move(source), std::move(fit));
  } catch (const tp::params::ParamError& e) {
    throw tp::params::ParamError(path + ": " + e.what());
  }
}

double SlipCurve::total_net_force_n(double slip) const {
  if (!std::isfinite(slip)) throw std::invalid_argument("SlipCurve: slip is not finite");
  if (slip <= points_.front().slip) return points_.front().total_net_force_n;
  if (slip >= points_.back().slip) return points_.back().total_net_force_n;
  const auto hi = std::upper_bound(points_.begin(), points_.end(), slip,
                                   [](double s, const SlipForcePoint& p) { return s < p.slip; });
  const auto lo = hi - 1;
  const double t = (slip - lo->slip) / (hi->slip - lo->slip);
  return lo->total_net_force_n + t * (hi->total_net_force_n - lo->total_net_force_n);
}

SlipLookup SlipCurve::slip_for_total_force(double force_n) const {
  if (!std::isfinite(force_n)) throw std::invalid_argument("SlipCurve: force is not finite");
  if (force_n < points_.front().total_net_force_n) return {points_.front().slip, true};
  if (force_n > points_.back().total_net_force_n) return {points_.back().slip, true};
  if (force_n == points_.back().total_net_force_n) return {points_.back().slip, false};
  const auto hi =
      std::upper_bound(points_.begin(), points_.end(), force_n,
                       [](double f, const SlipForcePoint& p) { return f < p.total_net_force_n; });
  const auto lo = hi - 1;
  const double t =
      (force_n - lo->total_net_force_n) / (hi->total_net_force_n - lo->total_net_force_n);
  return {lo->slip + t * (hi->slip - lo->slip), false};
}

}  // namespace tp::control
