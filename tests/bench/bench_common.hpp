// Shared helpers of the system benchmarks (bench_bus_chain, bench_loop_jitter, bench_system):
// the one monotonic clock, percentiles, the machine description, child processes and the
// Markdown fragment every program writes with --out. Header-only; benchmarks, not tests.
#pragma once

#include <signal.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../system/stack.hpp"

namespace tp::bench {

/// CLOCK_MONOTONIC [ns]: one host, so one clock for every process of a benchmark.
inline std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Percentiles {
  std::size_t n = 0;
  double p50 = NAN, p99 = NAN, max = NAN, mean = NAN, min = NAN;
};

/// Nearest-rank percentiles of `v` (any unit); NaN fields when empty.
inline Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
  };
  double sum = 0;
  for (double x : v) sum += x;
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.max = v.back();
  p.min = v.front();
  p.mean = sum / static_cast<double>(v.size());
  return p;
}

inline std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

/// "AMD EPYC, 2 cores, Linux 6.1.0" from /proc/cpuinfo and uname.
inline std::string machine() {
  std::ifstream f("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  utsname u{};
  uname(&u);
  std::ostringstream o;
  o << model << ", " << std::thread::hardware_concurrency() << " cores, " << u.sysname << " "
    << u.release;
  return o.str();
}

/// The 1-, 5- and 15-minute load averages, as "1.23 / 1.50 / 1.70".
inline std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  double a = NAN, b = NAN, c = NAN;
  f >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f / %.2f / %.2f", a, b, c);
  return buf;
}

/// CPU time a process has used [s] (utime + stime of /proc/PID/stat), or -1 when it is gone.
inline double cpu_s(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return -1;
  // Fields after the comm: 3 state, 4 ppid, ... 14 utime, 15 stime.
  std::istringstream rest(stat.substr(close + 2));
  std::string x;
  long utime = 0, stime = 0;
  for (int field = 3; field <= 15 && rest >> x; ++field) {
    if (field == 14) utime = std::stol(x);
    if (field == 15) stime = std::stol(x);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// A Markdown table: header row and body rows (already formatted cells).
struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;

  std::string text() const {
    std::vector<std::size_t> w(head.size(), 0);
    for (std::size_t i = 0; i < head.size(); ++i) w[i] = head[i].size();
    for (const auto& r : rows)
      for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
    std::ostringstream o;
    auto line = [&](const std::vector<std::string>& r) {
      for (std::size_t i = 0; i < w.size(); ++i) {
        const std::string c = i < r.size() ? r[i] : "";
        o << (i ? "  " : "") << c << std::string(w[i] - c.size(), ' ');
      }
      o << "\n";
    };
    line(head);
    for (const auto& r : rows) line(r);
    return o.str();
  }

  std::string markdown() const {
    std::ostringstream o;
    o << "|";
    for (const auto& h : head) o << " " << h << " |";
    o << "\n|";
    for (std::size_t i = 0; i < head.size(); ++i) o << (i ? " ---: |" : " --- |");
    o << "\n";
    for (const auto& r : rows) {
      o << "|";
      for (const auto& c : r) o << " " << c << " |";
      o << "\n";
    }
    return o.str();
  }
};

/// Writes `text` to `path` (the --out fragment); throws with the reason when it cannot.
inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  if (!f) throw std::runtime_error("error writing " + path);
}

/// The benchmarks' ending: the Markdown fragment (`title`, the table, the settings) written to
/// `out` when given, then the exit code: 1 when it cannot be written or a figure is not finite
/// (`why_not_finite` says what to check), else 0. Messages go to stderr, prefixed `program: `.
inline int finish(const std::string& program, const std::string& out, const std::string& fragment,
                  bool finite, const std::string& why_not_finite) {
  if (!out.empty()) {
    try {
      write_file(out, fragment);
    } catch (const std::exception& e) {
      std::cerr << program << ": " << e.what() << "\n";
      return 1;
    }
  }
  if (!finite) {
    std::cerr << program << ": some figures are not finite" << why_not_finite << "\n";
    return 1;
  }
  return 0;
}

/// A child process: the system tests' one (tests/system/stack.hpp).
using Child = tp::systest::Process;

/// This executable's path (to start itself in another role).
inline std::string self_exe() {
  char b[4096];
  const ssize_t n = readlink("/proc/self/exe", b, sizeof b - 1);
  if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe");
  b[n] = 0;
  return b;
}

}  // namespace tp::bench
