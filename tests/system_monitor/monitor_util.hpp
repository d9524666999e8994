// Helpers of the monitoring tests: real trackpilot processes on a fixed domain with a chosen
// DDS participant profile, and running outside tools (tshark, the Cyclone DDS reader).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bus/bus.hpp"
#include "stack.hpp"

namespace tp::montest {

inline std::string profile_file() {
  return systest::source_dir() + "/deploy/dds/trackpilot.xml";
}

/// A per-test folder for logs and captures.
inline std::string test_dir(const std::string& name) {
  const std::string d = std::filesystem::temp_directory_path().string() + "/tp-monitor-" + name +
                        "-" + std::to_string(getpid());
  std::filesystem::create_directories(d);
  return d;
}

/// argv of a trackpilot service on `domain` with participant profile `participant_profile`.
inline std::vector<std::string> service_argv(const std::string& exe, int domain,
                                             const std::string& participant_profile,
                                             const std::string& vehicle_id,
                                             const std::vector<std::string>& extra = {}) {
  const std::string d = systest::source_dir() + "/deploy";
  std::vector<std::string> a{systest::bin_dir() + "/" + exe,
                             "--domain",
                             std::to_string(domain),
                             "--profile",
                             profile_file(),
                             "--participant-profile",
                             participant_profile,
                             "--config",
                             d + "/config/vehicle.yaml",
                             "--config",
                             d + "/config/sim.yaml",
                             "--vehicle-id",
                             vehicle_id};
  for (const auto& e : extra) a.push_back(e);
  return a;
}

inline std::vector<std::string> plant_argv(int domain, const std::string& participant_profile,
                                           const std::string& vehicle_id) {
  return service_argv("tp-plant", domain, participant_profile, vehicle_id,
                      {"--rtf", "1", "--start-from",
                       systest::source_dir() + "/deploy/missions/lane_change_0p1.yaml"});
}

/// The options of a test-side participant with the given profile.
inline bus::BusOptions bus_options(int domain, const std::string& participant_profile,
                                   const std::string& vehicle_id, const std::string& name) {
  bus::BusOptions o;
  o.domain_id = domain;
  o.profile_file = profile_file();
  o.participant_profile = participant_profile;
  o.vehicle_id = vehicle_id;
  o.name = name;
  return o;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Runs a shell command and returns its standard output (stderr is not captured).
inline std::string run_capture(const std::string& cmd, int* exit_code = nullptr) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  if (exit_code) *exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

/// Waits until the file at `path` contains `text`, or `limit` passes.
inline bool wait_for_text(const std::string& path, const std::string& text,
                          std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

inline std::string hex_of(const std::string& s) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) {
    out.push_back(digits[c >> 4]);
    out.push_back(digits[c & 15]);
  }
  return out;
}

}  // namespace tp::montest
