// CSV export of recorded samples: one column per IDL field, named as in the IDL (the unit is
// part of each name), nested structs flattened with a dot (pose.x_m, hdr.stamp_ns), fixed
// arrays numbered (cov0..cov8), sequences reduced to their length (waypoints_size, data_size:
// camera pixels and mission way points are not put in a cell). Doubles are written as the
// shortest text that reads back bit for bit, booleans as 0/1, strings quoted per RFC 4180
// when they need it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tp::recorder {

/// Turns payloads of one topic type into CSV cells.
class CsvTable {
 public:
  /// Throws BagError for a type name that is not a trackpilot type.
  explicit CsvTable(const std::string& type);
  ~CsvTable();
  CsvTable(const CsvTable&) = delete;
  CsvTable& operator=(const CsvTable&) = delete;

  /// The field columns of the type, in IDL order.
  const std::vector<std::string>& columns() const;
  /// Decodes `data` and returns one cell per column (already CSV-escaped). Throws BagError on
  /// a payload that is not a valid sample of the type.
  std::vector<std::string> cells(const std::vector<std::uint8_t>& data);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// `text` as one CSV cell: quoted (with "" for ") when it holds a comma, quote, CR, LF or
/// leading/trailing space; unchanged otherwise.
std::string csv_escape(const std::string& text);

/// A double that reads back to the same bits ("nan", "inf", "-inf" when not finite).
std::string csv_number(double v);

}  // namespace tp::recorder
