#include "sim/bench/tuner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/bench/bench_runner.hpp"
#include "sim/bench/parallel.hpp"

namespace tp::bench {
namespace {

using Getter = double (*)(const tp::sil::StackConfig&, const BaselineParams&);

struct Known {
  const char* name;
  std::vector<LawKind> laws;
  double lo, hi, probe;
  Getter get;
};

const std::vector<Known>& known() {
  using L = LawKind;
  static const std::vector<Known> k = {
      {"control.k_v_p",
       {L::Trackpilot},
       0.1,
       1e3,
       0,
       [](const auto& c, const auto&) { return c.control.controller.gains.k_v_p; }},
      {"control.k_v_i",
       {L::Trackpilot},
       0.01,
       1e3,
       0,
       [](const auto& c, const auto&) { return c.control.controller.gains.k_v_i; }},
      {"control.k_psi_d",
       {L::Trackpilot},
       0.01,
       1e3,
       0,
       [](const auto& c, const auto&) { return c.control.controller.gains.k_psi_d; }},
      {"control.k_psi_p",
       {L::Trackpilot},
       0.01,
       1e4,
       0,
       [](const auto& c, const auto&) { return c.control.controller.gains.k_psi_p; }},
      {"control.k_psi",
       {L::Trackpilot},
       0.01,
       50,
       0,
       [](const auto& c, const auto&) { return c.control.controller.gains.k_psi; }},
      {"los_k",
       {L::Trackpilot, L::LosKinematic},
       0.1,
       5,
       0,
       [](const auto&, const auto&) { return 1.0; }},
      {"guidance.ilos_gain",
       {L::Trackpilot, L::LosKinematic},
       0,
       5,
       0.1,
       [](const auto& c, const auto&) { return c.guidance.guidance.ilos_gain; }},
      {"guidance.tangent_blend_m",
       {L::Trackpilot, L::LosKinematic},
       0.01,
       3,
       0,
       [](const auto& c, const auto&) { return c.guidance.guidance.tangent_blend_m; }},
      {"guidance.curvature_preview_s",
       {L::Trackpilot, L::LosKinematic},
       0,
       3,
       0.1,
       [](const auto& c, const auto&) { return c.guidance.guidance.curvature_preview_s; }},
      {"los_kinematic.k_heading_1_s",
       {L::LosKinematic},
       0.01,
       50,
       0,
       [](const auto&, const auto& b) { return b.los_kinematic.k_heading_1_s; }},
      {"rpp.min_lookahead_m",
       {L::PurePursuit},
       0.05,
       3,
       0,
       [](const auto&, const auto& b) { return b.rpp.min_lookahead_m; }},
      {"rpp.max_lookahead_m",
       {L::PurePursuit},
       0.05,
       3,
       0,
       [](const auto&, const auto& b) { return b.rpp.max_lookahead_m; }},
      {"rpp.lookahead_time_s",
       {L::PurePursuit},
       0,
       30,
       0.5,
       [](const auto&, const auto& b) { return b.rpp.lookahead_time_s; }},
      {"stanley.k_cross_track_1_s",
       {L::Stanley},
       0.01,
       50,
       0,
       [](const auto&, const auto& b) { return b.stanley.k_cross_track_1_s; }},
      {"stanley.k_delta_1_s",
       {L::Stanley},
       0.01,
       50,
       0,
       [](const auto&, const auto& b) { return b.stanley.k_delta_1_s; }},
      {"stanley.k_soft_m_s",
       {L::Stanley},
       0,
       1,
       0.01,
       [](const auto&, const auto& b) { return b.stanley.k_soft_m_s; }},
  };
  return k;
}

std::vector<std::string> default_names(LawKind law) {
  switch (law) {
    case LawKind::Trackpilot:
      return {"control.k_v_p",   "control.k_v_i", "control.k_psi_d",
              "control.k_psi_p", "control.k_psi", "los_k"};
    case LawKind::PurePursuit:
      return {"rpp.min_lookahead_m", "rpp.lookahead_time_s"};
    case LawKind::Stanley:
      return {"stanley.k_cross_track_1_s", "stanley.k_delta_1_s"};
    case LawKind::LosKinematic:
      return {"los_kinematic.k_heading_1_s", "los_k"};
  }
  return {};
}

std::string assign(const std::string& name, double v) {
  std::ostringstream o;
  o.precision(8);
  o << name << "=" << v;
  return o.str();
}

}  // namespace

std::vector<std::string> tunable_names(LawKind law) {
  std::vector<std::string> out;
  for (const auto& k : known()) {
    if (std::find(k.laws.begin(), k.laws.end(), law) != k.laws.end()) out.push_back(k.name);
  }
  return out;
}

std::vector<Tunable> make_tunables(LawKind law, const tp::sil::StackConfig& nominal,
                                   const BaselineParams& baselines,
                                   const std::vector<std::string>& names) {
  std::vector<Tunable> out;
  for (const auto& n : names.empty() ? default_names(law) : names) {
    const auto it = std::find_if(known().begin(), known().end(), [&](const Known& k) {
      return k.name == n && std::find(k.laws.begin(), k.laws.end(), law) != k.laws.end();
    });
    if (it == known().end()) {
      std::string list;
      for (const auto& k : tunable_names(law)) {
        if (!list.empty()) list += ", ";
        list += k;
      }
      std::string why = "'" + n + "' is not tunable for law ";
      why += to_string(law);
      why += "; tunable: ";
      throw tp::params::ParamError(why + list);
    }
    out.push_back({it->name, it->get(nominal, baselines), it->lo, it->hi, it->probe});
  }
  return out;
}

Tuner::Tuner(std::vector<std::string> configs, std::vector<std::string> sets,
             std::vector<std::string> baseline_files, LawKind law,
             std::vector<tp::guidance::Mission> missions, std::vector<Tunable> tunables,
             TuneWeights weights, std::vector<std::vector<std::string>> scenarios, int threads)
    : configs_(std::move(configs)),
      sets_(std::move(sets)),
      baseline_files_(std::move(baseline_files)),
      law_(law),
      missions_(std::move(missions)),
      tunables_(std::move(tunables)),
      weights_(weights),
      scenarios_(std::move(scenarios)),
      threads_(threads) {
  if (scenarios_.empty()) scenarios_.emplace_back();
}

std::vector<double> Tuner::start() const {
  std::vector<double> x;
  for (const auto& t : tunables_) x.push_back(t.value);
  return x;
}

std::vector<std::string> Tuner::sets_of(const std::vector<double>& x, double* los_k) const {
  std::vector<std::string> out;
  if (los_k) *los_k = 0.0;
  for (std::size_t i = 0; i < tunables_.size(); ++i) {
    if (tunables_[i].name == "los_k") {
      if (los_k) *los_k = x[i];
    } else {
      out.push_back(assign(tunables_[i].name, x[i]));
    }
  }
  return out;
}

std::vector<Evaluation> Tuner::evaluate(const std::vector<std::vector<double>>& xs) {
  struct Candidate {
    Contender contender;
    BaselineParams baselines;
    std::vector<std::string> stack_sets;
  };
  std::vector<Candidate> cands;
  std::vector<Evaluation> evals(xs.size());
  for (std::size_t c = 0; c < xs.size(); ++c) {
    evals[c].x = xs[c];
    Candidate k;
    k.contender.name = "candidate";
    k.contender.kind = law_;
    std::vector<std::string> own = sets_of(xs[c], &k.contender.los_k);
    std::vector<std::string> all = sets_;
    all.insert(all.end(), own.begin(), own.end());
    try {
      k.baselines = BaselineParams::load(baseline_files_, all);
      BaselineParams::load(baseline_files_, sets_, &k.stack_sets);
      if (law_ == LawKind::Trackpilot) {
        // Custom gains: start from the configured ones, the tuned ones override.
        const auto nominal = tp::sil::StackConfig::load(configs_, k.stack_sets);
        const auto& g = nominal.control.controller;
        k.contender.sets = law_stack_sets(law_);
        k.contender.sets.insert(
            k.contender.sets.end(),
            {"control.preset=custom", assign("control.k_v_p", g.gains.k_v_p),
             assign("control.k_v_i", g.gains.k_v_i), assign("control.k_psi_d", g.gains.k_psi_d),
             assign("control.k_psi_p", g.gains.k_psi_p), assign("control.k_psi", g.gains.k_psi),
             assign("control.model_inertia_kg_m2", g.model_inertia_kg_m2)});
      } else {
        k.contender.sets = law_stack_sets(law_);
      }
      for (const auto& s : own) {
        if (!is_baseline_key(s)) k.contender.sets.push_back(s);
      }
    } catch (const std::exception& e) {
      evals[c].error = e.what();
    }
    cands.push_back(std::move(k));
  }

  const std::size_t per = runs_per_evaluation();
  std::vector<tp::eval::RunSummary> runs(xs.size() * per);
  std::vector<std::string> errors(runs.size());
  parallel_for(runs.size(), threads_, [&](std::size_t j) {
    const std::size_t c = j / per, m = (j % per) / scenarios_.size(), s = j % scenarios_.size();
    if (!evals[c].error.empty()) return;
    std::vector<std::string> base = cands[c].stack_sets;  // the contender's sets come later
    base.insert(base.end(), scenarios_[s].begin(), scenarios_[s].end());
    try {
      runs[j] = run_contender(configs_, base, cands[c].contender, cands[c].baselines, missions_[m])
                    .run.summary;
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  });

  for (std::size_t c = 0; c < xs.size(); ++c) {
    auto& e = evals[c];
    e.objective = 0;
    for (std::size_t k = 0; k < per && e.error.empty(); ++k) {
      const auto& r = runs[c * per + k];
      if (!errors[c * per + k].empty()) {
        e.error = errors[c * per + k];
        break;
      }
      e.summaries.push_back(r);
      e.objective += r.rms_cross_track_m + weights_.w_max * r.max_cross_track_m;
      if (r.outcome != "completed") e.objective += weights_.incomplete_penalty_m;
    }
    if (!e.error.empty()) e.objective = std::numeric_limits<double>::infinity();
    log_.push_back(e);
  }
  return evals;
}

Evaluation Tuner::coordinate_descent(int max_evals, double step, double min_step,
                                     const std::function<void(int, const Evaluation&)>& progress) {
  Evaluation best = evaluate({start()}).front();
  int evals = 1;
  if (progress) progress(evals, best);
  while (evals < max_evals && step >= min_step) {
    bool improved = false;
    for (std::size_t i = 0; i < tunables_.size() && evals < max_evals; ++i) {
      const Tunable& t = tunables_[i];
      std::vector<std::vector<double>> cands;
      const double v = best.x[i];
      const double up = v > 0 ? std::min(v * (1 + step), t.hi) : std::max(t.probe, t.lo);
      const double down = v > 0 ? std::max(v / (1 + step), t.lo) : v;
      for (double nv : {up, down}) {
        if (nv == v) continue;
        auto x = best.x;
        x[i] = nv;
        cands.push_back(x);
      }
      if (cands.empty()) continue;
      const auto res = evaluate(cands);
      evals += static_cast<int>(res.size());
      for (const auto& r : res) {
        if (r.objective < best.objective - 1e-9) {
          best = r;
          improved = true;
        }
      }
      if (progress) progress(evals, best);
    }
    if (!improved) step /= 2;
  }
  for (std::size_t i = 0; i < tunables_.size(); ++i) tunables_[i].value = best.x[i];
  return best;
}

std::vector<std::pair<Evaluation, Evaluation>> Tuner::sensitivity(const Evaluation& best,
                                                                  double rel) {
  std::vector<std::vector<double>> xs;
  for (std::size_t i = 0; i < tunables_.size(); ++i) {
    const double v = best.x[i];
    auto lo = best.x, hi = best.x;
    lo[i] = v * (1 - rel);
    hi[i] = v > 0 ? v * (1 + rel) : tunables_[i].probe;
    xs.push_back(lo);
    xs.push_back(hi);
  }
  const auto res = evaluate(xs);
  std::vector<std::pair<Evaluation, Evaluation>> out;
  for (std::size_t i = 0; i + 1 < res.size(); i += 2) out.emplace_back(res[i], res[i + 1]);
  return out;
}

}  // namespace tp::bench
