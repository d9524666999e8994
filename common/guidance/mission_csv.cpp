// The CSV mission reader (format in mission.hpp): `x_m,y_m[,speed_m_s]` rows.
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "guidance/mission.hpp"

namespace tp::guidance {
namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();  // "1,2," has an empty third cell
  return out;
}

// A whole cell as a number ("nan"/"inf" parse; validation rejects them with the way point).
bool to_number(const std::string& cell, double& v) {
  if (cell.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && errno != ERANGE;
}

// Which column a header name stands for: 0 x, 1 y, 2 speed, -1 none.
int column_of(const std::string& name) {
  const std::string n = lower(name);
  if (n == "x" || n == "x_m") return 0;
  if (n == "y" || n == "y_m") return 1;
  if (n == "speed" || n == "speed_m_s" || n == "v" || n == "v_m_s") return 2;
  return -1;
}

}  // namespace

Mission parse_mission_csv(const std::string& text, const std::string& source_name,
                          const std::string& id, bool validate, double default_speed_m_s) {
  Mission m;
  m.id = id;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  std::size_t columns = 0;  // 0 until the header or the first row fixes it
  bool header_allowed = true;
  bool from_header = false;
  auto fail = [&](const std::string& why) {
    throw MissionError(source_name + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();  // files written on Windows
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const auto cells = split(line);
    double first = 0;
    if (header_allowed && !to_number(cells[0], first)) {
      header_allowed = false;
      if (cells.size() < 2 || cells.size() > 3) {
        fail("header '" + line + "' must name 2 or 3 columns: x_m,y_m[,speed_m_s]");
      }
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (column_of(cells[c]) != static_cast<int>(c)) {
          fail("header column " + std::to_string(c + 1) + " is '" + cells[c] + "', expected " +
               (c == 0   ? "x_m"
                : c == 1 ? "y_m"
                         : "speed_m_s") +
               " (columns: x_m,y_m[,speed_m_s])");
        }
      }
      columns = cells.size();
      from_header = true;
      continue;
    }
    header_allowed = false;
    if (cells.size() < 2 || cells.size() > 3) {
      fail("expected x_m,y_m[,speed_m_s], got " + std::to_string(cells.size()) + " value(s) in '" +
           line + "'");
    }
    if (columns == 0) columns = cells.size();
    if (cells.size() != columns) {
      fail("has " + std::to_string(cells.size()) + " values, the " +
           (from_header ? std::string("header has ") : "first row has ") + std::to_string(columns));
    }
    double v[3] = {0, 0, default_speed_m_s};
    static const char* const names[3] = {"x_m", "y_m", "speed_m_s"};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!to_number(cells[c], v[c])) {
        fail(std::string(names[c]) + " '" + cells[c] + "' is not a number");
      }
    }
    if (m.waypoints.size() >= kMaxMissionWaypoints) {
      // Count the rest without keeping them, so the message says how long the file is.
      std::size_t rows = m.waypoints.size() + 1;
      while (std::getline(in, raw)) {
        const auto h = raw.find('#');
        if (!trim(h == std::string::npos ? raw : raw.substr(0, h)).empty()) ++rows;
      }
      fail(std::to_string(rows) + " way points, more than the limit of " +
           std::to_string(kMaxMissionWaypoints));
    }
    m.waypoints.push_back({v[0], v[1], v[2]});
  }
  if (validate) {
    try {
      validate_mission(m);
    } catch (const MissionError& e) {
      throw MissionError(source_name + ": " + e.what());
    }
  }
  return m;
}

}  // namespace tp::guidance
