#include "sim/model/open_loop.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tp::sim {
namespace {

constexpr double kMaxSpeedRadS = 1000.0;

double number(const YAML::Node& n, const std::string& key, const std::string& at) {
  const YAML::Node v = n[key];
  if (!v) throw ScheduleError(at + ": missing " + key);
  if (!v.IsScalar()) throw ScheduleError(at + ": " + key + " must be a number");
  double x = 0;
  try {
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    throw ScheduleError(at + ": " + key + " '" + v.Scalar() + "' is not a number");
  }
  if (!std::isfinite(x)) throw ScheduleError(at + ": " + key + " is not finite");
  return x;
}

}  // namespace

OpenLoopSchedule::OpenLoopSchedule(std::vector<DrivePoint> points, std::string description)
    : points_(std::move(points)), description_(std::move(description)) {
  if (points_.empty()) throw ScheduleError("open-loop schedule: no points");
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const auto& p = points_[k];
    const std::string at = "open-loop schedule: point " + std::to_string(k);
    if (!std::isfinite(p.t_s) || !std::isfinite(p.left_rad_s) || !std::isfinite(p.right_rad_s)) {
      throw ScheduleError(at + ": not finite");
    }
    if (p.t_s < 0) throw ScheduleError(at + ": t_s < 0");
    if (std::abs(p.left_rad_s) > kMaxSpeedRadS || std::abs(p.right_rad_s) > kMaxSpeedRadS) {
      throw ScheduleError(at + ": |speed| above 1000 rad/s (a unit mistake?)");
    }
    if (k > 0 && !(p.t_s > points_[k - 1].t_s)) {
      throw ScheduleError(at + ": t_s does not increase (" + std::to_string(p.t_s) + " after " +
                          std::to_string(points_[k - 1].t_s) + ")");
    }
  }
}

OpenLoopSchedule OpenLoopSchedule::from_yaml(const YAML::Node& root, const std::string& where) {
  if (!root || !root.IsMap()) throw ScheduleError(where + ": expected a mapping with 'points'");
  std::string description;
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key == "description") {
      if (!kv.second.IsScalar()) throw ScheduleError(where + ": description must be text");
      description = kv.second.Scalar();
    } else if (key != "points") {
      throw ScheduleError(where + ": unknown key '" + key + "'");
    }
  }
  const YAML::Node pts = root["points"];
  if (!pts || !pts.IsSequence()) throw ScheduleError(where + ": 'points' must be a list");
  std::vector<DrivePoint> out;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const std::string at = where + ": point " + std::to_string(k);
    const YAML::Node p = pts[k];
    if (!p.IsMap()) throw ScheduleError(at + ": expected {t_s, left_rad_s, right_rad_s}");
    for (const auto& kv : p) {
      const auto key = kv.first.as<std::string>();
      if (key != "t_s" && key != "left_rad_s" && key != "right_rad_s") {
        throw ScheduleError(at + ": unknown key '" + key + "'");
      }
    }
    out.push_back(
        {number(p, "t_s", at), number(p, "left_rad_s", at), number(p, "right_rad_s", at)});
  }
  try {
    return OpenLoopSchedule(std::move(out), description);
  } catch (const ScheduleError& e) {
    throw ScheduleError(where + ": " + e.what());
  }
}

OpenLoopSchedule OpenLoopSchedule::load_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ScheduleError(path + ": " + e.what());
  }
  return from_yaml(root, path);
}

DrivePoint OpenLoopSchedule::at(double t_s) const {
  if (!std::isfinite(t_s)) throw std::invalid_argument("OpenLoopSchedule::at: t_s not finite");
  if (t_s <= points_.front().t_s)
    return {t_s, points_.front().left_rad_s, points_.front().right_rad_s};
  if (t_s >= points_.back().t_s)
    return {t_s, points_.back().left_rad_s, points_.back().right_rad_s};
  const auto hi = std::upper_bound(points_.begin(), points_.end(), t_s,
                                   [](double t, const DrivePoint& p) { return t < p.t_s; });
  const auto lo = hi - 1;
  const double u = (t_s - lo->t_s) / (hi->t_s - lo->t_s);
  return {t_s, lo->left_rad_s + u * (hi->left_rad_s - lo->left_rad_s),
          lo->right_rad_s + u * (hi->right_rad_s - lo->right_rad_s)};
}

}  // namespace tp::sim
