// tp::bench — batch gain tuning over a set of manoeuvres in the in-process simulation (Hong et
// al. tuned their gains "by a series of numerical simulations"; this makes that repeatable).
//
// Objective, smaller is better, summed over the manoeuvres (and sensor seeds):
//   J = sum (RMS cross-track error + w_max * max cross-track error)  [m]
//       + incomplete_penalty_m for each run that does not complete.
// Search: coordinate descent in log space (each parameter in turn multiplied and divided by
// 1 + step, the better accepted; the step halves after a sweep without improvement), both
// neighbours of a parameter evaluated in parallel. Then the sensitivity: J at 0.8x and 1.2x of
// each parameter of the best set, the others held.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eval/run_eval.hpp"
#include "guidance/mission.hpp"
#include "sim/bench/bench_laws.hpp"
#include "sim/sil/sil_runner.hpp"

namespace tp::bench {

/// One parameter the tuner may change: a stack parameter ("control.k_psi", "guidance.ilos_gain"),
/// a baseline parameter ("stanley.k_delta_1_s") or "los_k" (the LOS constant K of every mission).
struct Tunable {
  std::string name;
  double value = 0.0;  ///< start (and, after tuning, best) value
  double lo = 0.0;     ///< search bounds, lo >= 0
  double hi = 0.0;
  double probe = 0.0;  ///< the first value tried upwards when value is 0 (log steps cannot)
};

/// The names tp-tune knows, for `law`.
std::vector<std::string> tunable_names(LawKind law);

/// The default tunables of `law` (trackpilot: k_v_p, k_v_i, k_psi_d, k_psi_p, k_psi, los_k), or
/// those in `names`, starting from the values in `nominal` / `baselines` (los_k starts at 1).
/// Throws tp::params::ParamError on a name that is not tunable for the law.
std::vector<Tunable> make_tunables(LawKind law, const tp::sil::StackConfig& nominal,
                                   const BaselineParams& baselines,
                                   const std::vector<std::string>& names = {});

struct TuneWeights {
  double w_max = 0.5;                 ///< weight of the max error against the RMS [-]
  double incomplete_penalty_m = 1.0;  ///< added per run that does not complete [m]
};

struct Evaluation {
  std::vector<double> x;                        ///< one value per tunable
  double objective = 0.0;                       ///< J [m]
  std::vector<tp::eval::RunSummary> summaries;  ///< per (mission, scenario), in mission order
  std::string error;                            ///< a run threw: J is +inf
};

class Tuner {
 public:
  /// `configs` and `sets` as for tp::sil::StackConfig::load (baseline keys among the sets go to
  /// the baselines). Each mission is run once per scenario, a list of extra stack sets (a sensor
  /// seed, a robustness variant); no scenarios: once as configured.
  Tuner(std::vector<std::string> configs, std::vector<std::string> sets,
        std::vector<std::string> baseline_files, LawKind law,
        std::vector<tp::guidance::Mission> missions, std::vector<Tunable> tunables,
        TuneWeights weights, std::vector<std::vector<std::string>> scenarios, int threads);

  /// Evaluates every candidate (all runs in one parallel batch). Each evaluation is logged.
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& xs);

  /// Coordinate descent from the tunables' values; at most max_evals evaluations; stops when the
  /// step falls below min_step. `progress(evals, best)` after each batch.
  Evaluation coordinate_descent(int max_evals, double step, double min_step,
                                const std::function<void(int, const Evaluation&)>& progress = {});

  /// J at (1 - rel) and (1 + rel) times each parameter of `best` (at the probe if it is 0):
  /// rows of {lower, upper} evaluations, one per tunable.
  std::vector<std::pair<Evaluation, Evaluation>> sensitivity(const Evaluation& best, double rel);

  /// The parameter assignments of a candidate: stack/baseline sets and the LOS constant.
  std::vector<std::string> sets_of(const std::vector<double>& x, double* los_k) const;

  const std::vector<Tunable>& tunables() const { return tunables_; }
  const std::vector<Evaluation>& log() const { return log_; }
  const std::vector<tp::guidance::Mission>& missions() const { return missions_; }
  std::size_t runs_per_evaluation() const { return missions_.size() * scenarios_.size(); }

 private:
  std::vector<double> start() const;

  std::vector<std::string> configs_, sets_, baseline_files_;
  LawKind law_;
  std::vector<tp::guidance::Mission> missions_;
  std::vector<Tunable> tunables_;
  TuneWeights weights_;
  std::vector<std::vector<std::string>> scenarios_;
  int threads_;
  std::vector<Evaluation> log_;
};

}  // namespace tp::bench
