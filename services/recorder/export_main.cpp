// tp-export: a recorded run as CSV files, one per topic (see export.hpp).
//
//   tp-export run.db --out dir [--topics a,b]
//
// Exit codes: 0 written, 1 a file could not be written, 2 bad options or a missing or damaged
// run file.
#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/cli.hpp"
#include "recorder/export.hpp"
#include "recorder/tool_main.hpp"
#include "recorder/topic_table.hpp"

int main(int argc, char** argv) {
  CLI::App app{"writes a recorded trackpilot run as CSV files, one per topic", "tp-export"};
  std::string bag_path, out, topics;
  app.add_option("bag", bag_path, "run file written by tp-record")->required();
  app.add_option("--out", out, "folder for the CSV files (created)")->required();
  app.add_option("--topics", topics, "comma-separated topics (default: all recorded)");
  TP_CLI_PARSE(app, argc, argv);
  return tp::recorder::run_tool("tp-export", [&] {
    tp::recorder::BagReader bag(bag_path);
    const auto files = tp::recorder::export_csv(bag, out, tp::recorder::split_list(topics));
    std::int64_t rows = 0;
    for (const auto& f : files) {
      std::cout << f.path << ": " << f.rows << " rows\n";
      rows += f.rows;
    }
    std::cerr << "tp-export: wrote " << files.size() << " files (" << rows << " rows) into " << out
              << "\n";
    return 0;
  });
}
