// tp::bench — running independent simulations on a few threads, with a progress line.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace tp::bench {

/// Calls job(i) for every i in [0, n) on `threads` worker threads (>= 1), each job once, in
/// rising order of start. After each job, done(i) runs under a lock (for progress and for
/// collecting results). The first exception a job throws is rethrown once all workers stopped;
/// jobs not started by then are skipped.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void(std::size_t)>& done = {});

/// "[ 12/360]  3%  4.1 s, ~118 s left  <label>" on one terminal line (stderr), rewritten in
/// place (when stderr is not a terminal: one plain line per 10 %); finish() ends the line.
/// Thread-safe.
class ProgressLine {
 public:
  ProgressLine(std::string title, std::size_t total);
  void tick(const std::string& label);
  void finish();
  double elapsed_s() const;

 private:
  std::string title_;
  std::size_t total_, done_ = 0;
  std::chrono::steady_clock::time_point t0_;
  bool tty_;
  int last_decile_ = -1;
  std::mutex mutex_;
};

}  // namespace tp::bench
