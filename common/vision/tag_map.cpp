#include "vision/tag_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "vision/tag_family.hpp"

namespace tp::vision {

std::array<cv::Point2d, 4> tag_corners_local(double size_m) {
  const double h = 0.5 * size_m;
  return {cv::Point2d(-h, -h), cv::Point2d(h, -h), cv::Point2d(h, h), cv::Point2d(-h, h)};
}

std::array<cv::Point3d, 4> FixedTag::corners_world() const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  std::array<cv::Point3d, 4> out;
  const auto local = tag_corners_local(size_m);
  for (int i = 0; i < 4; ++i) {
    out[i] = {x_m + c * local[i].x - s * local[i].y, y_m + s * local[i].x + c * local[i].y, 0.0};
  }
  return out;
}

Pose2 tag_pose_from_vehicle(const VehicleTag& tag, const Pose2& v) {
  const double c = std::cos(v.yaw_rad), s = std::sin(v.yaw_rad);
  return {v.x_m + c * tag.offset_x_m - s * tag.offset_y_m,
          v.y_m + s * tag.offset_x_m + c * tag.offset_y_m,
          wrap_angle_rad(v.yaw_rad + tag.yaw_offset_rad)};
}

Pose2 vehicle_pose_from_tag(const VehicleTag& tag, const Pose2& t) {
  const double yaw = wrap_angle_rad(t.yaw_rad - tag.yaw_offset_rad);
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {t.x_m - (c * tag.offset_x_m - s * tag.offset_y_m),
          t.y_m - (s * tag.offset_x_m + c * tag.offset_y_m), yaw};
}

const FixedTag* TagMap::find_fixed(int id) const {
  for (const auto& t : fixed_tags) {
    if (t.id == id) {
      return &t;
    }
  }
  return nullptr;
}

void TagMap::validate() const {
  const auto fail = [](const std::string& why) { throw VisionError("tag map: " + why); };
  int ncodes = 0;
  try {
    ncodes = family_size(family);
  } catch (const VisionError& e) {
    fail(e.what());
  }
  const TagLayout layout = tag_layout(family, 0);
  // Half-diagonal of the printed square (with its white margin) per metre of size_m.
  const double half_diag_per_size =
      std::sqrt(0.5) * double(layout.total_width) / double(layout.width_at_border);
  if (!(std::isfinite(bed_length_m) && bed_length_m > 0 && std::isfinite(bed_width_m) &&
        bed_width_m > 0)) {
    fail("bed length_m and width_m must be positive");
  }
  if (fixed_tags.empty()) {
    fail("no fixed tags: they define the world frame");
  }
  const double margin_m = 1.0;  // fixed tags may sit on the bin's rim, not farther
  std::set<int> ids;
  const auto check_id = [&](int id) {
    if (id < 0 || id >= ncodes) {
      fail("tag id " + std::to_string(id) + " is not in " + family + " (0.." +
           std::to_string(ncodes - 1) + ")");
    }
    if (!ids.insert(id).second) {
      fail("tag id " + std::to_string(id) + " is used twice");
    }
  };
  for (const auto& t : fixed_tags) {
    check_id(t.id);
    const std::string name = "fixed tag " + std::to_string(t.id);
    if (!(std::isfinite(t.size_m) && t.size_m > 0.0 && t.size_m < 5.0)) {
      fail(name + ": size_m must be in (0, 5)");
    }
    if (!(std::isfinite(t.x_m) && std::isfinite(t.y_m) && std::isfinite(t.yaw_rad))) {
      fail(name + ": x_m, y_m and yaw_rad must be finite");
    }
    if (t.x_m < -margin_m || t.x_m > bed_length_m + margin_m || t.y_m < -margin_m ||
        t.y_m > bed_width_m + margin_m) {
      fail(name + " lies more than 1 m outside the bed");
    }
  }
  for (std::size_t i = 0; i < fixed_tags.size(); ++i) {
    for (std::size_t j = i + 1; j < fixed_tags.size(); ++j) {
      const auto& a = fixed_tags[i];
      const auto& b = fixed_tags[j];
      const double d = std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
      // Discs round each printed square: disjoint discs surely do not overlap; closer than the
      // inscribed discs surely do. Between the two, accept (a conservative check).
      const double inscribed = 0.5 * half_diag_per_size / std::sqrt(0.5) * (a.size_m + b.size_m);
      if (d < inscribed) {
        fail("fixed tags " + std::to_string(a.id) + " and " + std::to_string(b.id) + " overlap");
      }
    }
  }
  const VehicleTag& v = vehicle_tag;
  check_id(v.id);
  if (!(std::isfinite(v.size_m) && v.size_m > 0.0 && v.size_m < 5.0)) {
    fail("vehicle tag: size_m must be in (0, 5)");
  }
  if (!(std::isfinite(v.z_m) && v.z_m >= 0.0 && v.z_m < 10.0)) {
    fail("vehicle tag: z_m must be in [0, 10)");
  }
  if (!(std::isfinite(v.offset_x_m) && std::isfinite(v.offset_y_m) &&
        std::isfinite(v.yaw_offset_rad) && std::hypot(v.offset_x_m, v.offset_y_m) < 5.0)) {
    fail("vehicle tag: offsets must be finite and within 5 m of the mass centre");
  }
}

namespace {

void check_keys(const YAML::Node& n, const std::set<std::string>& allowed,
                const std::string& where) {
  if (!n.IsMap()) {
    throw VisionError(where + ": expected a mapping");
  }
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string msg = where;
      msg += ": unknown key '" + key + "'";
      throw VisionError(msg);
    }
  }
}

template <typename T>
void read(const YAML::Node& n, const char* key, T* out, const std::string& where,
          bool required = true) {
  const YAML::Node v = n[key];
  if (!v) {
    if (required) {
      throw VisionError(where + ": missing key '" + key + "'");
    }
    return;
  }
  try {
    *out = v.as<T>();
  } catch (const YAML::Exception&) {
    throw VisionError(where + ": '" + key + "' has the wrong type");
  }
}

}  // namespace

TagMap parse_tag_map(const YAML::Node& root, const std::string& where) {
  TagMap m;
  check_keys(root, {"family", "bed", "fixed_tags", "vehicle_tag"}, where);
  read(root, "family", &m.family, where, false);
  if (const YAML::Node bed = root["bed"]) {
    check_keys(bed, {"length_m", "width_m"}, where + ": bed");
    read(bed, "length_m", &m.bed_length_m, where + ": bed");
    read(bed, "width_m", &m.bed_width_m, where + ": bed");
  }
  const YAML::Node fixed = root["fixed_tags"];
  if (!fixed || !fixed.IsSequence()) {
    throw VisionError(where + ": fixed_tags must be a list");
  }
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    const std::string w = where + ": fixed_tags[" + std::to_string(i) + "]";
    check_keys(fixed[i], {"id", "size_m", "x_m", "y_m", "yaw_rad"}, w);
    FixedTag t;
    read(fixed[i], "id", &t.id, w);
    read(fixed[i], "size_m", &t.size_m, w);
    read(fixed[i], "x_m", &t.x_m, w);
    read(fixed[i], "y_m", &t.y_m, w);
    read(fixed[i], "yaw_rad", &t.yaw_rad, w, false);
    m.fixed_tags.push_back(t);
  }
  const YAML::Node v = root["vehicle_tag"];
  if (!v) {
    throw VisionError(where + ": missing key 'vehicle_tag'");
  }
  const std::string w = where + ": vehicle_tag";
  check_keys(v, {"id", "size_m", "z_m", "offset_x_m", "offset_y_m", "yaw_offset_rad"}, w);
  read(v, "id", &m.vehicle_tag.id, w);
  read(v, "size_m", &m.vehicle_tag.size_m, w);
  read(v, "z_m", &m.vehicle_tag.z_m, w);
  read(v, "offset_x_m", &m.vehicle_tag.offset_x_m, w, false);
  read(v, "offset_y_m", &m.vehicle_tag.offset_y_m, w, false);
  read(v, "yaw_offset_rad", &m.vehicle_tag.yaw_offset_rad, w, false);
  try {
    m.validate();
  } catch (const VisionError& e) {
    throw VisionError(where + ": " + e.what());
  }
  return m;
}

TagMap load_tag_map(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw VisionError(path + ": cannot read tag map (" + e.what() + ")");
  }
  return parse_tag_map(root, path);
}

}  // namespace tp::vision
