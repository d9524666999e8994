// tp::bench — the comparison's result rows and how they are printed: aligned text for the
// terminal, Markdown for the results page, CSV for anyone who wants to plot them.
#pragma once

#include <string>
#include <vector>

#include "eval/run_eval.hpp"

namespace tp::bench {

/// One run of the comparison.
struct Row {
  std::string variant;    ///< "nominal", "soil c -50%", ...
  std::string mission;    ///< mission id
  std::string contender;  ///< controller name
  tp::eval::RunSummary summary;
  long control_steps = 0;
  long invalid_commands = 0;
  long limited_commands = 0;
  long gate_stale_steps = 0;
  double wall_s = 0;
  std::string error;  ///< non-empty: the run could not be made (bad parameter, ...)

  bool completed() const { return error.empty() && summary.outcome == "completed"; }
};

/// A table of text cells; render() pads columns (text) or writes a Markdown table.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string text() const;
  std::string markdown() const;
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// `v` with `digits` decimals ("-" when not finite).
std::string fixed(double v, int digits);

/// The per-run table of one variant and mission: controller, outcome, max and RMS cross-track
/// error [m], max and RMS heading error [deg], RMS speed error [m/s], completion time [s].
Table run_table(const std::vector<Row>& rows);

/// Every row, one line each, with a header line.
std::string to_csv(const std::vector<Row>& rows);

}  // namespace tp::bench
