// Fuzzes the parameter loader (tp::params) with every process's declarations (tp::config): the
// input is a host parameter file (YAML), loaded into each process's registry the way
// load_config_files does (sections of other processes skipped, any other unknown key an error)
// and then checked with that process's validate(). A bad file may only be refused with an
// exception, which the services report before exiting 2.
//
// Each registry is declared once per process and bound to a live config that is reset from a
// pristine copy before every input (the registry keeps pointers to the members, which an
// assignment leaves in place): declaring hundreds of parameters per input would be most of the
// run.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "config/process_config.hpp"
#include "params/params.hpp"

namespace {

template <class Config>
class Process {
 public:
  Process() {
    live_.declare(registry_);
    pristine_ = live_;
    const auto names = registry_.names();
    for (const auto& sec : tp::config::known_sections()) {
      if (std::none_of(names.begin(), names.end(),
                       [&](const std::string& n) { return n.rfind(sec, 0) == 0; })) {
        skip_.push_back(sec);  // as load_config_files: another process's section
      }
    }
  }

  /// Loads `root` and validates it; refusals are the expected outcome for most inputs.
  template <class Validate>
  void load(const YAML::Node& root, Validate validate) {
    live_ = pristine_;
    try {
      registry_.load_yaml(root, skip_);
      validate(live_);
    } catch (const std::exception&) {
    }
  }

 private:
  Config live_;
  Config pristine_;
  tp::params::Registry registry_;
  std::vector<std::string> skip_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Process<tp::config::ControlConfig> control;
  static Process<tp::config::GuidanceConfig> guidance;
  static Process<tp::config::FusionConfig> fusion;
  static Process<tp::config::MotorIoConfig> motor_io;

  YAML::Node root;
  try {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const YAML::Exception&) {
    return 0;  // load_yaml_file turns this into a ParamError naming the file
  }
  control.load(root, [](tp::config::ControlConfig& c) {
    // The slip curve is read relative to the config folder; a fuzzed name must not reach out to
    // other files (a device or a pipe would only measure the machine).
    if (c.slip_curve_file.find('/') != std::string::npos || c.slip_curve_file.find("..") == 0) {
      return;
    }
    c.validate(TP_FUZZ_CONFIG_DIR);
  });
  guidance.load(root, [](const tp::config::GuidanceConfig& c) { c.validate(); });
  fusion.load(root, [](const tp::config::FusionConfig& c) { c.validate(); });
  motor_io.load(root, [](const tp::config::MotorIoConfig& c) {
    c.validate();
    (void)c.fence();
  });
  return 0;
}
