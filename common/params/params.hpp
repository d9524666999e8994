// tp::params — declare-once parameters with unit, bounds, default and doc.
//
// Each library's parameter struct binds its members into a Registry once (name, unit, bounds,
// one-line doc); the default is the member's value at the time of declaration. A YAML file then
// sets them: an unknown key, a wrong type or a value out of bounds is an error that names the key
// and the reason (the pattern of DUNE's param().units().minimumValue() and PX4's module.yaml).
#pragma once

#include <functional>
#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace tp::params {

/// Thrown for any bad parameter: unknown key, wrong type, out of bounds, contradiction.
struct ParamError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Registry {
 public:
  /// Declare a real-valued parameter bound to `*value`; [min, max] inclusive.
  Registry& add(const std::string& name, double* value, const std::string& unit, double min,
                double max, const std::string& doc);
  /// Declare an integer parameter bound to `*value`; [min, max] inclusive.
  Registry& add(const std::string& name, int* value, const std::string& unit, int min, int max,
                const std::string& doc);
  /// Declare a boolean parameter.
  Registry& add(const std::string& name, bool* value, const std::string& doc);
  /// Declare a string parameter; when `choices` is not empty the value must be one of them.
  Registry& add(const std::string& name, std::string* value, const std::string& doc,
                std::vector<std::string> choices = {});

  /// Set parameters from a YAML mapping; nested mappings give dotted names ("a: {b: 1}" -> a.b).
  /// Keys not declared are errors unless they start with a prefix in `ignore_prefixes`
  /// (a shared file may carry sections for other services).
  void load_yaml(const YAML::Node& root, const std::vector<std::string>& ignore_prefixes = {});
  /// Same, from a file. Errors name the file.
  void load_yaml_file(const std::string& path,
                      const std::vector<std::string>& ignore_prefixes = {});
  /// Set one parameter from text, e.g. from a command-line "--set control.k_psi=0.1".
  void set(const std::string& name, const std::string& text);
  /// Parse "name=value" and set it.
  void set_assignment(const std::string& assignment);

  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  /// A human-readable table: name, value, default, unit, bounds, doc.
  std::string table() const;
  std::vector<std::string> names() const;

 private:
  struct Entry {
    std::string unit, bounds, doc, default_text;
    std::function<void(const std::string&)> set;
    std::function<std::string()> get;
  };
  Registry& insert(const std::string& name, Entry e);
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

/// Loads layered parameter files into `r` (later files win). Keys under a section of
/// `known_sections` (e.g. "control.") that `r` declares nothing under are skipped: a shared
/// host file carries sections for every process. Any other unknown key is an error.
void load_config_files(Registry& r, const std::vector<std::string>& files,
                       const std::vector<std::string>& known_sections);

/// Throws ParamError("<what>: <why>") when `ok` is false; for cross-parameter checks.
inline void require(bool ok, const std::string& why) {
  if (!ok) {
    throw ParamError(why);
  }
}

/// One run-time input checked by check_bounded_inputs().
struct BoundedInput {
  const char* name;
  double value;
  double bound;  ///< |value| must not exceed it
};

/// Empty when every input is finite and within +-bound; else the reason for the first that is
/// not: "<who>: input <name> is not finite" or "<who>: input <name> = <v> is beyond +-<bound>".
std::string check_bounded_inputs(const std::string& who, std::initializer_list<BoundedInput> in);

}  // namespace tp::params
