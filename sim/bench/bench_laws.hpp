// tp::bench — the controllers the comparison and tuning tools run, behind one interface, and the
// named contenders of the comparison (the paper's controller as published, trackpilot's default,
// and the baselines of common/baselines).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "baselines/los_kinematic.hpp"
#include "baselines/pure_pursuit.hpp"
#include "baselines/stanley.hpp"
#include "baselines/track_command.hpp"
#include "guidance/mission.hpp"
#include "params/params.hpp"
#include "sim/bench/bench_setup.hpp"
#include "sim/sil/sil_runner.hpp"

namespace tp::bench {

/// Parameters of the three baselines (keys rpp.*, stanley.*, los_kinematic.*).
struct BaselineParams {
  tp::baselines::RppParams rpp;
  tp::baselines::StanleyParams stanley;
  tp::baselines::LosKinematicParams los_kinematic;

  void declare(tp::params::Registry& r);
  void validate() const;
  /// Library defaults, then each file (unknown keys are errors), then the "name=value" sets
  /// that name a baseline key (others are left for the stack; returned in `rest`).
  static BaselineParams load(const std::vector<std::string>& files,
                             const std::vector<std::string>& sets,
                             std::vector<std::string>* rest = nullptr);
  /// A copy with the "name=value" sets applied (each must name a baseline key) and validated.
  BaselineParams with(const std::vector<std::string>& sets) const;
};

/// True when `assignment` ("rpp.x=1" or "rpp.x") names a key of BaselineParams.
bool is_baseline_key(const std::string& assignment);

enum class LawKind { Trackpilot, PurePursuit, Stanley, LosKinematic };

/// "trackpilot", "rpp", "stanley", "los_kinematic".
const char* to_string(LawKind k);
/// Inverse of to_string; throws tp::params::ParamError listing the names.
LawKind parse_law_kind(const std::string& text);

/// One controller as the bench runner steps it: sprocket speeds from the shared inputs.
class TrackLaw {
 public:
  virtual ~TrackLaw() = default;
  /// dt_s [s] since the previous step. Invalid output (valid = false) is not sent to the drives:
  /// the stack sends an inactive (zero) command instead, as tp-control does.
  virtual tp::baselines::TrackCommand update(const tp::baselines::PathTrackingInputs& in,
                                             double dt_s) = 0;
  /// Called whenever guidance is not active (stopped, paused): clears any integral.
  virtual void reset() = 0;
};

/// The law of `kind` for `mission`, built from the stack's control parameters (trackpilot: the
/// preset, slip curve and gains; baselines: the control process's vehicle geometry) and
/// `baselines`. Throws tp::params::ParamError on bad parameters.
std::unique_ptr<TrackLaw> make_law(LawKind kind, const tp::sil::StackConfig& cfg,
                                   const BaselineParams& baselines,
                                   const tp::guidance::Mission& mission);

/// A named entry of the comparison: which law, and how the stack is set up for it.
struct Contender {
  std::string name;
  LawKind kind = LawKind::Trackpilot;
  std::vector<std::string> sets;           ///< stack overrides ("control.preset=paper_exp", ...)
  std::vector<std::string> baseline_sets;  ///< baseline overrides ("stanley.k_delta_1_s=4")
  double los_k = 0.0;                      ///< > 0: replaces the mission's LOS constant K
  std::string doc;                         ///< one line for the report
};

/// The stack overrides every contender of `kind` starts from: trackpilot flies the tangent LOS
/// (with its default fillet corners); los_kinematic the same law with the plain "blend" corners
/// and the differentiated psi_d rate, i.e. Fossen's tangent LOS as a user would take it, so the
/// fillet, curvature feed-forward and ILOS integral of trackpilot's guidance are not credited to
/// the baseline.
/// The other baselines do not use guidance's law.
std::vector<std::string> law_stack_sets(LawKind kind);

/// The "<law>_tuned" contender of a tp-tune best.sets (`file` names it in the report).
/// Throws tp::params::ParamError for an unknown law.
Contender tuned_contender(const TunedSet& tuned, const std::string& file);

/// paper_sim, paper_exp (Tables 2 and 3 with Eq. 11 and the paper's linear slip curve, each
/// with its table's LOS constant), trackpilot (default preset, tangent LOS, plant curve), rpp,
/// stanley, los_kinematic (tangent LOS + kinematic law).
std::vector<Contender> default_contenders();

/// The mission with `contender`'s LOS constant (if it sets one).
tp::guidance::Mission mission_for(const Contender& contender, const tp::guidance::Mission& m);

}  // namespace tp::bench
