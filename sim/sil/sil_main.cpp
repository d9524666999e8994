// tp-sil: runs missions through the whole stack in one process (no DDS), faster than real
// time, and writes the same summary, CSV and plots as the station.
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <iostream>

#include "sim/sil/sil_runner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"trackpilot simulation-in-the-loop: the stack in one process"};
  std::vector<std::string> configs, sets, missions;
  std::string out;
  app.add_option("missions", missions, "mission files")->required()->check(CLI::ExistingFile);
  app.add_option("--config", configs, "parameter files (layered)")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--set", sets, "override a parameter: name=value")->allow_extra_args(false);
  app.add_option("--out", out, "folder: one sub-folder of run files per mission");
  TP_CLI_PARSE(app, argc, argv);
  tp::sil::StackConfig cfg;
  try {
    cfg = tp::sil::StackConfig::load(configs, sets);
  } catch (const std::exception& e) {
    std::cerr << "tp-sil: bad parameter: " << e.what() << "\n";
    return 2;
  }
  int rc = 0;
  for (const auto& file : missions) {
    try {
      const auto m = tp::guidance::load_mission_file(file);
      const auto r = tp::sil::run_mission(cfg, m);
      std::cout << tp::eval::format_summary(r.summary) << std::endl;
      if (!out.empty()) tp::eval::write_run_files(out + "/" + m.id, m, r.samples, r.summary);
      if (r.final_state != "completed") rc = 1;
    } catch (const std::exception& e) {
      std::cerr << "tp-sil: " << file << ": " << e.what() << "\n";
      rc = 2;
    }
  }
  return rc;
}
