// CSV export of a bag: one file per topic, <dir>/<topic with / as _>.csv, a row per message in
// receive order: recv_ns (the recorder's wall clock [ns]) then every field of the sample (see
// csv_fields.hpp). Mission way points go to <stem>_waypoints.csv (a row per way point), and
// <dir>/index.csv lists each topic with its type, QoS class, message count and file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "recorder/bag.hpp"

namespace tp::recorder {

struct ExportedFile {
  std::string topic;  ///< topic name; the way-point file has the Mission topic's name
  std::string path;
  std::int64_t rows = 0;  ///< data rows (without the header)
};

/// Writes the CSV files of `topics` (every recorded topic when empty) into `dir` (created).
/// Topics of a type this build does not know are listed in index.csv with no file. Throws
/// BagError on a damaged bag or an undecodable payload, std::runtime_error when a file cannot
/// be written.
std::vector<ExportedFile> export_csv(const BagReader& bag, const std::string& dir,
                                     const std::vector<std::string>& topics = {});

}  // namespace tp::recorder
