#include "sim/bench/bench_setup.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tp::bench {
namespace {

std::string assign(const std::string& name, double value) {
  std::ostringstream o;
  o.precision(10);
  o << name << "=" << value;
  return o.str();
}

bool same_path(const tp::guidance::Mission& a, const tp::guidance::Mission& b) {
  if (a.waypoints.size() != b.waypoints.size()) return false;
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    const auto &p = a.waypoints[i], &q = b.waypoints[i];
    if (p.x_m != q.x_m || p.y_m != q.y_m || p.speed_m_s != q.speed_m_s) return false;
  }
  return true;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::vector<std::string> paper_mission_files(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (e.is_regular_file() && e.path().extension() == ".yaml" &&
        name.rfind("open_loop_", 0) != 0) {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

MissionSet load_missions(const std::vector<std::string>& files) {
  MissionSet set;
  for (const auto& f : files) {
    auto m = tp::guidance::load_mission_file(f);
    const auto dup = std::find_if(set.missions.begin(), set.missions.end(),
                                  [&](const auto& k) { return same_path(k, m); });
    if (dup != set.missions.end()) {
      set.notes.push_back(m.id + ": same path as " + dup->id +
                          " (only the law differs; each controller sets its own), not run twice");
      continue;
    }
    set.missions.push_back(std::move(m));
  }
  return set;
}

std::vector<Variant> standard_variants(const tp::sil::StackConfig& nominal) {
  const auto& soil = nominal.plant.plant.soil;
  const auto& s = nominal.plant.sensors;
  std::vector<Variant> v;
  v.push_back({"nominal", {}, "plant and sensors as configured"});
  const struct {
    const char* label;
    const char* key;
    double value;
  } soil_keys[] = {{"c", "soil.cohesion_pa", soil.cohesion_pa},
                   {"K", "soil.shear_deformation_modulus_m", soil.shear_deformation_modulus_m},
                   {"R", "soil.motion_resistance_n", soil.motion_resistance_n}};
  for (const auto& k : soil_keys) {
    for (double f : {0.5, 1.5}) {
      v.push_back({std::string("soil ") + k.label + (f < 1 ? " -50%" : " +50%"),
                   {assign(k.key, k.value * f)},
                   std::string("plant ") + k.key + " x" + (f < 1 ? "0.5" : "1.5") +
                       "; controllers keep their slip curves"});
    }
  }
  for (double force : {50.0, 100.0, 150.0}) {
    std::ostringstream name;
    name << "hose " << force << " N sway";
    v.push_back({name.str(),
                 {assign("hose.force_n", force), assign("hose.sway_amplitude_rad", 1.5707963),
                  "hose.sway_period_s=40"},
                 "hose pull, direction +y swaying +-90 deg, period 40 s"});
  }
  v.push_back({"noise x3",
               {assign("sensors.gyro.noise_std_rad_s", 3 * s.gyro_noise_std_rad_s),
                assign("sensors.gyro.bias_walk_rad_s_sqrt_s", 3 * s.gyro_bias_walk_rad_s_sqrt_s),
                assign("sensors.fix.position_std_m", 3 * s.fix_position_std_m),
                assign("sensors.fix.yaw_std_rad", 3 * s.fix_yaw_std_rad)},
               "gyro noise and bias walk, fix position and yaw noise x3 (fusion not retuned)"});
  v.push_back({"fix dropouts",
               {"sensors.fix.dropout_probability=0.5", "sensors.fix.dropout_start_s=20",
                "sensors.fix.dropout_duration_s=15"},
               "half of the fixes lost at random, and none for 15 s from t = 20 s"});
  return v;
}

TunedSet read_tuned_set(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  TunedSet t;
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::string why = path;
      why += ":" + std::to_string(n) + ": not name=value: ";
      throw std::runtime_error(why + line);
    }
    if (trim(line.substr(0, eq)) == "law") {
      t.law = trim(line.substr(eq + 1));
    } else if (trim(line.substr(0, eq)) == "los_k") {
      try {
        t.los_k = std::stod(line.substr(eq + 1));
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(n) + ": los_k is not a number");
      }
      if (!(t.los_k > 0)) throw std::runtime_error(path + ": los_k must be > 0");
    } else {
      t.sets.push_back(line);
    }
  }
  return t;
}

}  // namespace tp::bench
