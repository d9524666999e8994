#include "params/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace tp::params {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

double parse_double(const std::string& name, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw ParamError(name + ": '" + text + "' is not a finite number");
  }
  return v;
}

long parse_long(const std::string& name, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || errno == ERANGE) {
    throw ParamError(name + ": '" + text + "' is not an integer");
  }
  return v;
}

void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, YAML::Node>>& out) {
  for (const auto& kv : node) {
    const std::string key =
        prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      flatten(kv.second, key, out);
    } else {
      out.emplace_back(key, kv.second);
    }
  }
}

}  // namespace

Registry& Registry::insert(const std::string& name, Entry e) {
  if (entries_.count(name)) throw ParamError(name + ": declared twice");
  e.default_text = e.get();
  entries_.emplace(name, std::move(e));
  order_.push_back(name);
  return *this;
}

Registry& Registry::add(const std::string& name, double* value, const std::string& unit, double min,
                        double max, const std::string& doc) {
  if (!(*value >= min && *value <= max)) {
    throw ParamError(name + ": default " + fmt(*value) + " outside [" + fmt(min) + ", " + fmt(max) +
                     "]");
  }
  Entry e;
  e.unit = unit;
  e.bounds = "[" + fmt(min) + ", " + fmt(max) + "]";
  e.doc = doc;
  e.get = [value] { return fmt(*value); };
  e.set = [name, value, min, max](const std::string& t) {
    const double v = parse_double(name, t);
    if (v < min || v > max) {
      throw ParamError(name + ": " + t + " is outside [" + fmt(min) + ", " + fmt(max) + "]");
    }
    *value = v;
  };
  return insert(name, std::move(e));
}

Registry& Registry::add(const std::string& name, int* value, const std::string& unit, int min,
                        int max, const std::string& doc) {
  if (*value < min || *value > max) throw ParamError(name + ": default outside its bounds");
  Entry e;
  e.unit = unit;
  e.bounds = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  e.doc = doc;
  e.get = [value] { return std::to_string(*value); };
  e.set = [name, value, min, max](const std::string& t) {
    const long v = parse_long(name, t);
    if (v < min || v > max) {
      throw ParamError(name + ": " + t + " is outside [" + std::to_string(min) + ", " +
                       std::to_string(max) + "]");
    }
    *value = static_cast<int>(v);
  };
  return insert(name, std::move(e));
}

Registry& Registry::add(const std::string& name, bool* value, const std::string& doc) {
  Entry e;
  e.unit = "-";
  e.bounds = "true|false";
  e.doc = doc;
  e.get = [value] { return std::string(*value ? "true" : "false"); };
  e.set = [name, value](const std::string& text) {
    std::string t = text;
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    if (t == "true" || t == "1" || t == "yes" || t == "on") {
      *value = true;
    } else if (t == "false" || t == "0" || t == "no" || t == "off") {
      *value = false;
    } else {
      throw ParamError(name + ": '" + text + "' is not a boolean");
    }
  };
  return insert(name, std::move(e));
}

Registry& Registry::add(const std::string& name, std::string* value, const std::string& doc,
                        std::vector<std::string> choices) {
  std::string bounds;
  for (const auto& c : choices) bounds += (bounds.empty() ? "" : "|") + c;
  if (!choices.empty() && std::find(choices.begin(), choices.end(), *value) == choices.end()) {
    throw ParamError(name + ": default '" + *value + "' is not one of " + bounds);
  }
  Entry e;
  e.unit = "-";
  e.bounds = bounds.empty() ? "text" : bounds;
  e.doc = doc;
  e.get = [value] { return *value; };
  e.set = [name, value, choices, bounds](const std::string& t) {
    if (!choices.empty() && std::find(choices.begin(), choices.end(), t) == choices.end()) {
      throw ParamError(name + ": '" + t + "' is not one of " + bounds);
    }
    *value = t;
  };
  return insert(name, std::move(e));
}

void Registry::set(const std::string& name, const std::string& text) {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw ParamError(name + ": unknown parameter");
  it->second.set(text);
}

void Registry::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ParamError("'" + assignment + "': expected name=value");
  }
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void Registry::load_yaml(const YAML::Node& root, const std::vector<std::string>& ignore_prefixes) {
  if (!root || root.IsNull()) return;
  if (!root.IsMap()) throw ParamError("parameter file must be a mapping of name: value");
  std::vector<std::pair<std::string, YAML::Node>> flat;
  flatten(root, "", flat);
  for (const auto& [key, node] : flat) {
    if (!has(key)) {
      bool ignored = false;
      for (const auto& p : ignore_prefixes) {
        if (key.rfind(p, 0) == 0) ignored = true;
      }
      if (ignored) continue;
      throw ParamError(key + ": unknown parameter");
    }
    if (!node.IsScalar()) throw ParamError(key + ": expected a single value");
    set(key, node.Scalar());
  }
}

void Registry::load_yaml_file(const std::string& path,
                              const std::vector<std::string>& ignore_prefixes) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParamError(path + ": " + e.what());
  }
  try {
    load_yaml(root, ignore_prefixes);
  } catch (const ParamError& e) {
    throw ParamError(path + ": " + e.what());
  }
}

std::vector<std::string> Registry::names() const {
  return order_;
}

std::string Registry::table() const {
  std::ostringstream s;
  s << std::left << std::setw(40) << "name" << ' ' << std::setw(12) << "value" << ' '
    << std::setw(12) << "default" << ' ' << std::setw(14) << "unit" << ' ' << std::setw(22)
    << "bounds" << ' ' << "doc\n";
  for (const auto& name : order_) {
    const Entry& e = entries_.at(name);
    s << std::left << std::setw(40) << name << ' ' << std::setw(12) << e.get() << ' '
      << std::setw(12) << e.default_text << ' ' << std::setw(14) << e.unit << ' ' << std::setw(22)
      << e.bounds << ' ' << e.doc << "\n";
  }
  return s.str();
}

void load_config_files(Registry& r, const std::vector<std::string>& files,
                       const std::vector<std::string>& known_sections) {
  std::vector<std::string> skip;
  const auto names = r.names();
  for (const auto& sec : known_sections) {
    const bool declared = std::any_of(names.begin(), names.end(),
                                      [&](const std::string& n) { return n.rfind(sec, 0) == 0; });
    if (!declared) skip.push_back(sec);
  }
  for (const auto& f : files) r.load_yaml_file(f, skip);
}

std::string check_bounded_inputs(const std::string& who, std::initializer_list<BoundedInput> in) {
  for (const auto& f : in) {
    if (!std::isfinite(f.value)) return who + ": input " + f.name + " is not finite";
    if (std::abs(f.value) > f.bound) {
      std::ostringstream s;
      s << who << ": input " << f.name << " = " << f.value << " is beyond +-" << f.bound;
      return s.str();
    }
  }
  return "";
}

}  // namespace tp::params
