// tp::bench — the in-process vehicle stack of sim/sil (tp::sil::run_stack: plant + sensors ->
// fusion -> guidance -> control -> motor I/O -> plant, each stepped at its service's rate through
// the services' cores) with the controller replaced by any TrackLaw, so the paper's controller,
// trackpilot's and the baselines run in the same plant with the same sensors, fusion, guidance
// and drive rules. With the trackpilot law it reproduces tp::sil::run_mission exactly
// (tests/sil_compare checks it).
#pragma once

#include <string>
#include <vector>

#include "guidance/mission.hpp"
#include "sim/bench/bench_laws.hpp"
#include "sim/sil/sil_runner.hpp"

namespace tp::bench {

struct BenchResult {
  tp::sil::SilResult run;     ///< summary, samples, final state, gate failsafe steps
  long control_steps = 0;     ///< control steps with an active reference
  long invalid_commands = 0;  ///< of those, commands the law refused (valid = false: sent inactive)
  long limited_commands = 0;  ///< of those, commands cut by a rate or sprocket limit
  double wall_s = 0;          ///< wall-clock time of the run [s]
};

/// Runs `mission` with `law` in place of the control process. Throws std::invalid_argument when
/// the mission is refused, std::runtime_error when Start is refused.
BenchResult run_law(const tp::sil::StackConfig& cfg, const tp::guidance::Mission& mission,
                    TrackLaw& law, const tp::sil::SilOptions& opt = {});

/// Loads the stack from `files`, then `sets` + contender.sets (later wins),
/// builds the contender's law and runs the mission with the contender's LOS constant. Throws
/// tp::params::ParamError on bad parameters.
BenchResult run_contender(const std::vector<std::string>& files,
                          const std::vector<std::string>& sets, const Contender& contender,
                          const BaselineParams& baselines, const tp::guidance::Mission& mission,
                          const tp::sil::SilOptions& opt = {});

}  // namespace tp::bench
