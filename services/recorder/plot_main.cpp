// tp-plot-run: the paper's figures for a recorded run (see run_data.hpp): path vs desired
// (Fig. 6, 12, 14, 16), heading and speed vs time (Fig. 7, 13, 15, 17), cross-track error,
// estimated vs true slip and sprocket speeds, as PNG files, with the run's summary.json.
//
//   tp-plot-run run.db --out dir [--mission ID]
//
// Exit codes: 0 written, 1 a file could not be written, 2 a missing or damaged run file or no
// usable mission in it.
#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/cli.hpp"
#include "recorder/run_data.hpp"
#include "recorder/tool_main.hpp"

int main(int argc, char** argv) {
  CLI::App app{"plots a recorded trackpilot run like the paper's figures", "tp-plot-run"};
  std::string bag_path, out, mission;
  app.add_option("bag", bag_path, "run file written by tp-record")->required();
  app.add_option("--out", out, "folder for the PNG files (created)")->required();
  app.add_option("--mission", mission, "mission id (default: the one started last)");
  TP_CLI_PARSE(app, argc, argv);
  return tp::recorder::run_tool("tp-plot-run", [&] {
    tp::recorder::BagReader bag(bag_path);
    const auto run = tp::recorder::load_run(bag, mission);
    const auto files = tp::recorder::write_run_plots(run, out);
    const auto summary = tp::eval::evaluate(run.mission, run.samples, run.outcome);
    std::cout << tp::eval::format_summary(summary) << "\n";
    std::cerr << "tp-plot-run: " << run.samples.size() << " samples from "
              << (run.truth ? "PlantTruth" : "NavState") << "; wrote";
    for (const auto& f : files) std::cerr << " " << f;
    std::cerr << " into " << out << "\n";
    return 0;
  });
}
