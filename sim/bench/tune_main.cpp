// tp-tune: batch gain tuning in the in-process simulation (sim/bench/tuner.hpp): coordinate
// descent of the trackpilot gains and the LOS constant (or a baseline's parameters) over the
// paper's manoeuvres, on two threads, then the sensitivity at +-20 % of each parameter.
// Writes tune_log.csv, best.sets (for tp-compare --tuned), best.yaml (baselines: for
// tp-compare --baselines) and tune_report.md into the output folder.
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "control/track_speed_controller.hpp"
#include "sim/bench/bench_setup.hpp"
#include "sim/bench/parallel.hpp"
#include "sim/bench/report.hpp"
#include "sim/bench/tuner.hpp"

namespace {

using namespace tp::bench;

std::string num(double v, int digits = 4) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

/// Per-mission "RMS / max" of an evaluation (first scenario of each mission: nominal).
Table missions_table(const Tuner& t, const Evaluation& start, const Evaluation& best) {
  Table tab({"mission", "start RMS/max [m]", "best RMS/max [m]"});
  const std::size_t seeds = t.runs_per_evaluation() / t.missions().size();
  for (std::size_t m = 0; m < t.missions().size(); ++m) {
    auto cell = [&](const Evaluation& e) {
      if (e.summaries.size() <= m * seeds) return std::string("-");
      const auto& s = e.summaries[m * seeds];
      return fixed(s.rms_cross_track_m, 4) + " / " + fixed(s.max_cross_track_m, 4) +
             (s.outcome == "completed" ? "" : " (" + s.outcome + ")");
    };
    tab.add({t.missions()[m].id, cell(start), cell(best)});
  }
  return tab;
}

}  // namespace

namespace {

int run(int argc, char** argv) {
  CLI::App app{"trackpilot batch gain tuning in the in-process simulation"};
  std::vector<std::string> configs, sets, missions, baseline_files, params, robust,
      scenario_names{"nominal"};
  std::string out, mission_dir, start_file, law_name = "trackpilot";
  int threads = 2, max_evals = 120, seeds = 0;
  double step = 0.5, min_step = 0.06, w_max = 0.5, rel = 0.2;
  app.add_option("--config", configs, "parameter files (layered)")
      ->required()
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--set", sets, "override a parameter: name=value")->allow_extra_args(false);
  app.add_option("--baselines", baseline_files, "baseline parameter files")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--law", law_name, "trackpilot, rpp, stanley or los_kinematic");
  app.add_option("--params", params, "parameters to tune (default: the law's standard set)")
      ->delimiter(',');
  app.add_option("--start", start_file, "start from a best.sets (continue a search)")
      ->check(CLI::ExistingFile);
  app.add_option("--missions", missions, "mission files (default: every paper manoeuvre)")
      ->check(CLI::ExistingFile);
  app.add_option("--mission-dir", mission_dir, "default: ../missions of the first config");
  app.add_option("--seeds", seeds, "run each mission with sensor seeds 1..N (0: configured seed)")
      ->check(CLI::Range(0, 100));
  app.add_option("--robust", robust,
                 "also run these tp-compare variants in the objective, e.g. \"noise x3\"")
      ->allow_extra_args(false);
  app.add_option("--max-evals", max_evals, "evaluation budget of the search")
      ->check(CLI::Range(1, 100000));
  app.add_option("--step", step, "initial relative step")->check(CLI::Range(0.01, 10.0));
  app.add_option("--min-step", min_step, "stop below this step")->check(CLI::Range(1e-4, 10.0));
  app.add_option("--w-max", w_max, "weight of the max error in the objective")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--sensitivity", rel, "relative change of the sensitivity study")
      ->check(CLI::Range(0.01, 0.9));
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 64));
  app.add_option("--out", out, "output folder")->required();
  TP_CLI_PARSE(app, argc, argv);

  std::unique_ptr<Tuner> tuner;
  LawKind law = LawKind::Trackpilot;
  try {
    law = parse_law_kind(law_name);
    double start_los_k = 0;
    if (!start_file.empty()) {
      const auto st = read_tuned_set(start_file);
      if (st.law != law_name) {
        throw tp::params::ParamError(start_file + " is for law " + st.law + ", not " + law_name);
      }
      sets.insert(sets.end(), st.sets.begin(), st.sets.end());
      start_los_k = st.los_k;
    }
    std::vector<std::string> stack_sets;
    const auto baselines = BaselineParams::load(baseline_files, sets, &stack_sets);
    const auto nominal = tp::sil::StackConfig::load(configs, stack_sets);
    if (missions.empty()) {
      if (mission_dir.empty()) {
        mission_dir = (std::filesystem::path(configs.front()).parent_path() / ".." / "missions")
                          .lexically_normal()
                          .string();
      }
      missions = paper_mission_files(mission_dir);
    }
    auto mset = load_missions(missions);
    for (const auto& n : mset.notes) std::cout << "note: " << n << "\n";
    // Scenarios: seeds x (nominal, or nominal + the robustness variants named).
    std::vector<std::vector<std::string>> variant_sets{{}};
    if (!robust.empty()) {
      variant_sets.clear();
      scenario_names.clear();
      for (const auto& v : standard_variants(nominal)) {
        if (v.name == "nominal" ||
            std::find(robust.begin(), robust.end(), v.name) != robust.end()) {
          variant_sets.push_back(v.sets);
          scenario_names.push_back(v.name);
        }
      }
      if (variant_sets.size() != robust.size() + 1) {
        std::string known;
        for (const auto& v : standard_variants(nominal)) known += " '" + v.name + "'";
        throw tp::params::ParamError("--robust: unknown variant; known:" + known);
      }
    }
    std::vector<std::vector<std::string>> scenarios;
    for (const auto& v : variant_sets) {
      if (seeds == 0) scenarios.push_back(v);
      for (int s = 1; s <= seeds; ++s) {
        scenarios.push_back(v);
        scenarios.back().push_back("sensors.seed=" + std::to_string(s));
      }
    }
    auto tunables = make_tunables(law, nominal, baselines, params);
    for (auto& t : tunables) {
      if (t.name == "los_k" && start_los_k > 0) t.value = start_los_k;
    }
    tuner = std::make_unique<Tuner>(configs, sets, baseline_files, law, mset.missions, tunables,
                                    TuneWeights{w_max, 1.0}, scenarios, threads);
  } catch (const std::exception& e) {
    std::cerr << "tp-tune: " << e.what() << "\n";
    return 2;
  }

  std::cout << "tp-tune: law " << to_string(law) << ", " << tuner->missions().size()
            << " missions x " << tuner->runs_per_evaluation() / tuner->missions().size()
            << " scenario(s) per evaluation, budget " << max_evals << " evaluations, " << threads
            << " threads\nobjective J = sum(RMS + " << w_max
            << " max) cross-track error [m] + 1 m per incomplete run\n";
  const auto start_x = [&] {
    std::vector<double> x;
    for (const auto& t : tuner->tunables()) x.push_back(t.value);
    return x;
  }();
  const auto names = [&] {
    std::vector<std::string> n;
    for (const auto& t : tuner->tunables()) n.push_back(t.name);
    return n;
  }();

  ProgressLine progress("tp-tune", static_cast<std::size_t>(max_evals));
  int shown = 0;
  Evaluation best;
  try {
    best =
        tuner->coordinate_descent(max_evals, step, min_step, [&](int evals, const Evaluation& b) {
          std::string label = "J=" + num(b.objective, 5);
          for (std::size_t i = 0; i < b.x.size(); ++i) label += " " + num(b.x[i], 3);
          for (; shown < evals; ++shown) progress.tick(label);
        });
  } catch (const std::exception& e) {
    progress.finish();
    std::cerr << "tp-tune: " << e.what() << "\n";
    return 2;
  }
  progress.finish();
  const Evaluation start = tuner->log().front();
  std::cout << "search: " << tuner->log().size() << " evaluations in "
            << fixed(progress.elapsed_s(), 1) << " s; J " << num(start.objective, 5) << " -> "
            << num(best.objective, 5) << "\n";

  std::cout << "sensitivity at +-" << rel * 100 << " % ...\n";
  const auto sens = tuner->sensitivity(best, rel);

  Table best_tab({"parameter", "start", "best"});
  for (std::size_t i = 0; i < names.size(); ++i) {
    best_tab.add({names[i], num(start_x[i], 5), num(best.x[i], 5)});
  }
  Table sens_tab({"parameter", "value", "J at -" + num(rel * 100, 3) + "%", "J at best",
                  "J at +" + num(rel * 100, 3) + "%", "max change [%]"});
  std::string converged_note;
  for (std::size_t i = 0; i < sens.size(); ++i) {
    const double lo = sens[i].first.objective, hi = sens[i].second.objective;
    const double change = 100.0 * (std::max(lo, hi) - best.objective) / best.objective;
    const bool better = std::min(lo, hi) < best.objective;
    if (better) converged_note += " " + names[i];
    sens_tab.add({names[i] + (better ? " *" : ""), num(best.x[i], 5), num(lo, 5),
                  num(best.objective, 5), num(hi, 5), fixed(change, 1)});
  }
  if (!converged_note.empty()) {
    converged_note =
        "* a +-" + num(rel * 100, 3) + " % neighbour is better than the best set for" +
        converged_note +
        ": the search stopped (budget or step) before a local minimum at that scale; J is flat "
        "there, or run again with a larger --max-evals.\n";
  }
  const auto mis_tab = missions_table(*tuner, start, best);
  std::cout << "\nbest set\n"
            << best_tab.text() << "\nper mission\n"
            << mis_tab.text() << "\nsensitivity\n"
            << sens_tab.text() << converged_note;

  try {
    std::filesystem::create_directories(out);
    std::ofstream log(out + "/tune_log.csv");
    log << "eval";
    for (const auto& n : names) log << "," << n;
    log << ",objective_m,sum_rms_m,sum_max_m,incomplete,error\n";
    for (std::size_t k = 0; k < tuner->log().size(); ++k) {
      const auto& e = tuner->log()[k];
      double rms = 0, mx = 0;
      int bad = 0;
      for (const auto& s : e.summaries) {
        rms += s.rms_cross_track_m;
        mx += s.max_cross_track_m;
        bad += s.outcome == "completed" ? 0 : 1;
      }
      log << k;
      for (double v : e.x) log << "," << num(v, 8);
      log << "," << num(e.objective, 8) << "," << num(rms, 8) << "," << num(mx, 8) << "," << bad
          << ",\"" << e.error << "\"\n";
    }
    double los_k = 0;
    const auto best_sets = tuner->sets_of(best.x, &los_k);
    std::ofstream sets_file(out + "/best.sets");
    sets_file << "# tp-tune best set (law " << to_string(law) << ", J = " << num(best.objective, 6)
              << " m); for tp-compare --tuned\nlaw=" << to_string(law) << "\n";
    if (law == LawKind::Trackpilot) {
      // Every gain, so the set does not depend on the preset of the file it is layered on.
      std::vector<std::string> stack_sets;
      BaselineParams::load(baseline_files, sets, &stack_sets);
      const auto loaded = tp::sil::StackConfig::load(configs, stack_sets);
      const auto& c = loaded.control.controller;
      sets_file << "control.preset=custom\n";
      const std::pair<const char*, double> all[] = {
          {"control.model_inertia_kg_m2", c.model_inertia_kg_m2},
          {"control.k_v_p", c.gains.k_v_p},
          {"control.k_v_i", c.gains.k_v_i},
          {"control.k_psi_d", c.gains.k_psi_d},
          {"control.k_psi_p", c.gains.k_psi_p},
          {"control.k_psi", c.gains.k_psi}};
      for (const auto& gain : all) {
        const std::string prefix = std::string(gain.first) + "=";
        const bool tuned = std::any_of(best_sets.begin(), best_sets.end(),
                                       [&](const auto& s) { return s.rfind(prefix, 0) == 0; });
        if (!tuned) sets_file << prefix << num(gain.second, 8) << "\n";
      }
    }
    for (const auto& s : best_sets) sets_file << s << "\n";
    if (los_k > 0) sets_file << "los_k=" << num(los_k, 8) << "\n";
    if (law != LawKind::Trackpilot) {
      std::ofstream yaml(out + "/best.yaml");
      yaml << "# tp-tune best set for " << to_string(law) << "; for tp-compare --baselines\n";
      for (const auto& s : best_sets) {
        const auto eq = s.find('=');
        if (s.rfind(std::string(to_string(law)) + ".", 0) == 0 ||
            (law == LawKind::PurePursuit && s.rfind("rpp.", 0) == 0)) {
          yaml << s.substr(0, eq) << ": " << s.substr(eq + 1) << "\n";
        }
      }
    }
    std::ofstream md(out + "/tune_report.md");
    md << "# tp-tune: " << to_string(law) << "\n\nCoordinate descent in log space (initial step "
       << step << ", stopped below " << min_step << " or after " << max_evals
       << " evaluations) over " << tuner->missions().size() << " manoeuvres x "
       << tuner->runs_per_evaluation() / tuner->missions().size() << " scenarios (variants:";
    for (const auto& n : scenario_names) md << " " << n << ";";
    md << " seeds: " << (seeds ? std::to_string(seeds) : std::string("configured"))
       << "); objective J = "
       << "sum over runs of (RMS + " << w_max << " x max) cross-track error [m], +1 m per "
       << "incomplete run. " << tuner->log().size() << " evaluations, J " << num(start.objective, 5)
       << " -> " << num(best.objective, 5) << " m.\n\n## Best set\n\n"
       << best_tab.markdown() << "\n## Per manoeuvre\n\n"
       << mis_tab.markdown() << "\n## Sensitivity (others held at the best set)\n\n"
       << sens_tab.markdown() << (converged_note.empty() ? "" : "\n" + converged_note);
  } catch (const std::exception& e) {
    std::cerr << "tp-tune: " << e.what() << "\n";
    return 2;
  }
  std::cout << "\nwrote " << out << "/{tune_log.csv,best.sets,tune_report.md}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "tp-tune: " << e.what() << "\n";
    return 2;
  }
}
