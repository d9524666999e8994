// tp-compare: the paper's controller as published, trackpilot's and the baselines, side by side in
// the same in-process plant, on every paper manoeuvre; then the same under robustness variants
// (soil off by +-50 %, a swaying hose, sensor noise x3, fix dropouts); and, with --seeds N, the
// headline circle again with sensor seeds 1..N, since on it every tuned law is within a few mm
// and one seed's noise can reorder them. Prints the tables and writes them as Markdown and CSV.
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "sim/bench/bench_runner.hpp"
#include "sim/bench/bench_setup.hpp"
#include "sim/bench/parallel.hpp"
#include "sim/bench/report.hpp"

namespace {

using namespace tp::bench;

struct Job {
  const Variant* variant;
  const tp::guidance::Mission* mission;
  const Contender* contender;
};

std::vector<Row> select(const std::vector<Row>& rows, const std::string& variant,
                        const std::string& mission = "") {
  std::vector<Row> out;
  for (const auto& r : rows) {
    if (r.variant == variant && (mission.empty() || r.mission == mission)) out.push_back(r);
  }
  return out;
}

/// Rows: contenders; columns: missions; cells "max / RMS" cross-track error [m].
Table grid(const std::vector<Row>& rows, const std::vector<Contender>& contenders,
           const std::vector<std::string>& missions) {
  std::vector<std::string> header{"controller"};
  for (const auto& m : missions) header.push_back(m + " max/RMS [m]");
  Table t(header);
  for (const auto& c : contenders) {
    std::vector<std::string> cells{c.name};
    for (const auto& m : missions) {
      std::string cell = "";
      for (const auto& r : rows) {
        if (r.contender != c.name || r.mission != m) continue;
        cell = !r.error.empty() ? "error"
                                : fixed(r.summary.max_cross_track_m, 3) + " / " +
                                      fixed(r.summary.rms_cross_track_m, 3) +
                                      (r.completed() ? "" : " (" + r.summary.outcome + ")");
      }
      cells.push_back(cell);
    }
    t.add(cells);
  }
  return t;
}

/// The aim on the 1.0 m circle: max error vs the paper's 0.1 m, RMS ratios.
std::string headline(const std::vector<Row>& nominal, const std::string& mission,
                     const std::string& ours) {
  const Row* tp = nullptr;
  for (const auto& r : nominal) {
    if (r.mission == mission && r.contender == ours && r.error.empty()) tp = &r;
  }
  if (!tp) return "";
  std::ostringstream o;
  o << mission << ": " << ours << " max " << fixed(tp->summary.max_cross_track_m, 3)
    << " m (paper: 0.1 m), RMS " << fixed(tp->summary.rms_cross_track_m, 4) << " m\n";
  Table t({"controller", "RMS xte [m]", "RMS / " + ours});
  for (const auto& r : nominal) {
    if (r.mission != mission || r.contender == ours || !r.error.empty()) continue;
    t.add({r.contender, fixed(r.summary.rms_cross_track_m, 4),
           fixed(r.summary.rms_cross_track_m / std::max(tp->summary.rms_cross_track_m, 1e-9), 2) +
               "x"});
  }
  return o.str() + "\n" + t.markdown();
}

/// The circle over the seed variants: per contender the mean, min and max RMS and the ratio of
/// each seed's RMS to `ours` on the same seed (min / mean / max).
std::string seed_table(const std::vector<Row>& rows, const std::vector<Contender>& contenders,
                       const std::vector<Variant>& seeds, const std::string& mission,
                       const std::string& ours) {
  std::map<std::string, std::map<std::string, double>> rms;  // contender -> variant -> RMS
  for (const auto& r : rows) {
    if (r.mission == mission && r.error.empty() && r.completed()) {
      rms[r.contender][r.variant] = r.summary.rms_cross_track_m;
    }
  }
  if (!rms.count(ours)) return "";
  Table t({"controller", "seeds", "RMS mean [m]", "RMS min..max [m]",
           "RMS / " + ours + " min / mean / max"});
  for (const auto& c : contenders) {
    double sum = 0, lo = 1e9, hi = 0, rsum = 0, rlo = 1e9, rhi = 0;
    int n = 0;
    for (const auto& v : seeds) {
      const auto it = rms[c.name].find(v.name);
      const auto mine = rms[ours].find(v.name);
      if (it == rms[c.name].end() || mine == rms[ours].end()) continue;
      const double ratio = it->second / std::max(mine->second, 1e-9);
      sum += it->second;
      lo = std::min(lo, it->second);
      hi = std::max(hi, it->second);
      rsum += ratio;
      rlo = std::min(rlo, ratio);
      rhi = std::max(rhi, ratio);
      ++n;
    }
    if (n == 0) continue;
    t.add(
        {c.name, std::to_string(n), fixed(sum / n, 4), fixed(lo, 4) + ".." + fixed(hi, 4),
         c.name == ours ? "" : fixed(rlo, 2) + " / " + fixed(rsum / n, 2) + " / " + fixed(rhi, 2)});
  }
  return t.markdown();
}

}  // namespace

namespace {

int run(int argc, char** argv) {
  CLI::App app{"trackpilot comparison: paper controller, trackpilot and baselines in one plant"};
  std::vector<std::string> configs, sets, missions, baseline_files, robust_ids;
  std::string out, mission_dir;
  std::vector<std::string> tuned_files;
  int threads = 2;
  bool no_robustness = false;
  int seeds = 0;
  app.add_option("--config", configs, "parameter files (layered)")
      ->required()
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--set", sets, "override a parameter: name=value (stack or rpp./stanley./...)")
      ->allow_extra_args(false);
  app.add_option("--baselines", baseline_files, "baseline parameter files (rpp., stanley., ...)")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--missions", missions, "mission files (default: every paper manoeuvre)")
      ->check(CLI::ExistingFile);
  app.add_option("--mission-dir", mission_dir,
                 "where the paper manoeuvres are (default: ../missions of the first config)");
  app.add_option("--robustness-missions", robust_ids, "mission ids for the variants (default all)")
      ->allow_extra_args(false);
  app.add_flag("--no-robustness", no_robustness, "nominal runs only");
  app.add_option("--seeds", seeds,
                 "also fly circle_r1_0p1 with sensor seeds 1..N (variants \"seed k\")")
      ->check(CLI::Range(0, 100));
  app.add_option("--tuned", tuned_files, "tp-tune best.sets files: adds <law>_tuned rows")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 64));
  app.add_option("--out", out, "folder for comparison.md and comparison.csv")->required();
  TP_CLI_PARSE(app, argc, argv);

  std::vector<std::string> stack_sets;
  BaselineParams baselines;
  tp::sil::StackConfig nominal;
  MissionSet mset;
  std::vector<Contender> contenders = default_contenders();
  try {
    baselines = BaselineParams::load(baseline_files, sets, &stack_sets);
    nominal = tp::sil::StackConfig::load(configs, stack_sets);
    if (missions.empty()) {
      if (mission_dir.empty()) {
        mission_dir = (std::filesystem::path(configs.front()).parent_path() / ".." / "missions")
                          .lexically_normal()
                          .string();
      }
      missions = paper_mission_files(mission_dir);
    }
    mset = load_missions(missions);
    for (const auto& file : tuned_files) {
      const Contender c = tuned_contender(read_tuned_set(file), file);
      // Fail early on a bad file.
      tp::sil::StackConfig::load(configs, c.sets);
      baselines.with(c.baseline_sets);
      const auto after = std::find_if(contenders.begin(), contenders.end(),
                                      [&](const auto& k) { return k.name == to_string(c.kind); });
      contenders.insert(after == contenders.end() ? after : after + 1, c);
    }
  } catch (const std::exception& e) {
    std::cerr << "tp-compare: " << e.what() << "\n";
    return 2;
  }
  if (mset.missions.empty()) {
    std::cerr << "tp-compare: no missions\n";
    return 2;
  }

  std::vector<Variant> variants = standard_variants(nominal);
  if (no_robustness) variants.resize(1);
  std::vector<std::string> mission_ids;
  for (const auto& m : mset.missions) mission_ids.push_back(m.id);
  std::vector<Variant> seed_variants;
  for (int k = 1; k <= seeds; ++k) {
    seed_variants.push_back({"seed " + std::to_string(k),
                             {"sensors.seed=" + std::to_string(k)},
                             "nominal plant, sensor noise seed " + std::to_string(k)});
  }
  std::vector<Job> jobs;
  for (const auto& v : seed_variants) {
    for (const auto& m : mset.missions) {
      if (m.id != "circle_r1_0p1") continue;
      for (const auto& c : contenders) jobs.push_back({&v, &m, &c});
    }
  }
  for (const auto& v : variants) {
    for (const auto& m : mset.missions) {
      const bool robust_ok = robust_ids.empty() || std::find(robust_ids.begin(), robust_ids.end(),
                                                             m.id) != robust_ids.end();
      if (v.name != "nominal" && !robust_ok) continue;
      for (const auto& c : contenders) jobs.push_back({&v, &m, &c});
    }
  }

  std::vector<Row> rows(jobs.size());
  ProgressLine progress("tp-compare", jobs.size());
  parallel_for(
      jobs.size(), threads,
      [&](std::size_t i) {
        const Job& j = jobs[i];
        Row& r = rows[i];
        r.variant = j.variant->name;
        r.mission = j.mission->id;
        r.contender = j.contender->name;
        std::vector<std::string> all = stack_sets;
        all.insert(all.end(), j.variant->sets.begin(), j.variant->sets.end());
        try {
          const auto b = run_contender(configs, all, *j.contender, baselines, *j.mission);
          r.summary = b.run.summary;
          r.control_steps = b.control_steps;
          r.invalid_commands = b.invalid_commands;
          r.limited_commands = b.limited_commands;
          r.gate_stale_steps = b.run.gate_stale_steps;
          r.wall_s = b.wall_s;
        } catch (const std::exception& e) {
          r.error = e.what();
        }
      },
      [&](std::size_t i) {
        progress.tick(rows[i].variant + " " + rows[i].mission + " " + rows[i].contender);
      });
  progress.finish();

  std::ostringstream md;
  md << "# trackpilot against the paper's controller and the baselines\n\n"
     << "Generated by `tp-compare` (sim/bench) in " << fixed(progress.elapsed_s(), 0)
     << " s: " << jobs.size()
     << " runs of the in-process stack (plant, sensors, EKF, guidance, motor I/O "
     << "gate) that differ only in the controller. Cross-track error (xte) is the distance of the "
     << "plant's true position from the path; heading and speed errors skip the first 10 s; time "
     << "is to completion.\n\n## Controllers\n\n";
  for (const auto& c : contenders) md << "- **" << c.name << "**: " << c.doc << "\n";
  for (const auto& n : mset.notes) md << "\nNote: " << n << "\n";

  const auto nominal_rows = select(rows, "nominal");
  std::cout << "\n== nominal ==\n";
  md << "\n## Nominal plant\n";
  for (const auto& m : mission_ids) {
    const auto t = run_table(select(rows, "nominal", m));
    std::cout << "\n" << m << "\n" << t.text();
    md << "\n### " << m << "\n\n" << t.markdown();
  }
  bool headed = false;
  for (const char* ours : {"trackpilot", "trackpilot_tuned"}) {
    const auto h = headline(nominal_rows, "circle_r1_0p1", ours);
    if (h.empty()) continue;
    if (!headed) md << "\n## The paper's headline manoeuvre\n";
    headed = true;
    std::cout << "\n" << h;
    md << "\n" << h;
  }
  if (!seed_variants.empty()) {
    for (const char* ours : {"trackpilot_tuned", "trackpilot"}) {
      const auto t = seed_table(rows, contenders, seed_variants, "circle_r1_0p1", ours);
      if (t.empty()) continue;
      const std::string head = "circle_r1_0p1 over sensor seeds 1.." + std::to_string(seeds) +
                               " (RMS cross-track error; ratios per seed against " + ours + ")";
      std::cout << "\n== " << head << " ==\n" << t;
      md << "\n## The headline manoeuvre over sensor seeds\n\n" << head << ".\n\n" << t;
      break;
    }
  }
  if (variants.size() > 1) {
    md << "\n## Robustness (max / RMS cross-track error [m])\n\n";
    std::cout << "\n== robustness: max / RMS cross-track error [m] ==\n";
    for (const auto& v : variants) {
      const auto t = grid(select(rows, v.name), contenders, mission_ids);
      std::cout << "\n" << v.name << ": " << v.doc << "\n" << t.text();
      md << "\n### " << v.name << "\n\n" << v.doc << "\n\n" << t.markdown();
    }
  }
  long errors = 0;
  for (const auto& r : rows) errors += r.error.empty() ? 0 : 1;
  try {
    std::filesystem::create_directories(out);
    std::ofstream(out + "/comparison.md") << md.str();
    std::ofstream(out + "/comparison.csv") << to_csv(rows);
  } catch (const std::exception& e) {
    std::cerr << "tp-compare: " << e.what() << "\n";
    return 2;
  }
  std::cout << "\nwrote " << out << "/comparison.md and comparison.csv (" << rows.size()
            << " runs, " << errors << " errors, " << fixed(progress.elapsed_s(), 1) << " s)\n";
  return errors ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "tp-compare: " << e.what() << "\n";
    return 2;
  }
}
