#include "sim/bench/report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace tp::bench {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o << std::setprecision(6) << v;
  return o.str();
}

}  // namespace

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

std::string Table::text() const {
  std::vector<std::size_t> w(header_.size(), 0);
  auto widen = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  };
  widen(header_);
  for (const auto& r : rows_) widen(r);
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string cell = i < r.size() ? r[i] : "";
      // First column left-aligned (names), the rest right-aligned (numbers).
      if (i == 0) {
        o << std::left << std::setw(int(w[i])) << cell;
      } else {
        o << "  " << std::right << std::setw(int(w[i])) << cell;
      }
    }
    o << "\n";
  };
  line(header_);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  o << std::string(total - 2, '-') << "\n";
  for (const auto& r : rows_) line(r);
  return o.str();
}

std::string Table::markdown() const {
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& r) {
    o << "|";
    for (std::size_t i = 0; i < header_.size(); ++i) o << " " << (i < r.size() ? r[i] : "") << " |";
    o << "\n";
  };
  line(header_);
  o << "|";
  for (std::size_t i = 0; i < header_.size(); ++i) o << (i == 0 ? " --- |" : " ---: |");
  o << "\n";
  for (const auto& r : rows_) line(r);
  return o.str();
}

Table run_table(const std::vector<Row>& rows) {
  Table t({"controller", "outcome", "max xte [m]", "RMS xte [m]", "max hdg [deg]", "RMS hdg [deg]",
           "RMS speed [m/s]", "time [s]"});
  for (const auto& r : rows) {
    if (!r.error.empty()) {
      t.add({r.contender, "error: " + r.error});
      continue;
    }
    const auto& s = r.summary;
    t.add({r.contender, s.outcome, fixed(s.max_cross_track_m, 3), fixed(s.rms_cross_track_m, 3),
           fixed(s.max_heading_error_rad * kDegPerRad, 1),
           fixed(s.rms_heading_error_rad * kDegPerRad, 1), fixed(s.rms_speed_error_m_s, 4),
           fixed(s.duration_s, 1)});
  }
  return t;
}

std::string to_csv(const std::vector<Row>& rows) {
  std::ostringstream o;
  o << "variant,mission,controller,outcome,max_cross_track_m,rms_cross_track_m,"
       "max_heading_error_rad,rms_heading_error_rad,rms_speed_error_m_s,duration_s,"
       "max_nav_error_m,control_steps,invalid_commands,limited_commands,gate_stale_steps,wall_s,"
       "error\n";
  for (const auto& r : rows) {
    const auto& s = r.summary;
    o << csv_field(r.variant) << ',' << csv_field(r.mission) << ',' << csv_field(r.contender) << ','
      << csv_field(r.error.empty() ? s.outcome : "error") << ',' << number(s.max_cross_track_m)
      << ',' << number(s.rms_cross_track_m) << ',' << number(s.max_heading_error_rad) << ','
      << number(s.rms_heading_error_rad) << ',' << number(s.rms_speed_error_m_s) << ','
      << number(s.duration_s) << ',' << number(s.max_nav_error_m) << ',' << r.control_steps << ','
      << r.invalid_commands << ',' << r.limited_commands << ',' << r.gate_stale_steps << ','
      << number(r.wall_s) << ',' << csv_field(r.error) << "\n";
  }
  return o.str();
}

}  // namespace tp::bench
