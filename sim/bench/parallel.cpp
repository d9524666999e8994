#include "sim/bench/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <thread>

#include <unistd.h>
#include <vector>

namespace tp::bench {

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void(std::size_t)>& done) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  auto worker = [&] {
    for (std::size_t i; !failed && (i = next++) < n;) {
      try {
        job(i);
        std::lock_guard<std::mutex> lock(mutex);
        if (done) done(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const int count =
      std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n, 1))));
  std::vector<std::thread> pool;
  for (int k = 1; k < count; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

ProgressLine::ProgressLine(std::string title, std::size_t total)
    : title_(std::move(title)),
      total_(total),
      t0_(std::chrono::steady_clock::now()),
      tty_(isatty(2) != 0) {}

double ProgressLine::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void ProgressLine::tick(const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  const double t = elapsed_s();
  const double left = done_ > 0 ? t * double(total_ - std::min(done_, total_)) / double(done_) : 0;
  const int pct = int(100.0 * double(done_) / double(std::max<std::size_t>(total_, 1)));
  // A log file gets a line per 10 %, a terminal one line rewritten in place.
  if (!tty_) {
    if (pct / 10 == last_decile_ && done_ != total_) return;
    last_decile_ = pct / 10;
    std::fprintf(stderr, "%s [%4zu/%zu] %3d%%  %6.1f s, ~%.0f s left\n", title_.c_str(), done_,
                 total_, pct, t, left);
    return;
  }
  std::fprintf(stderr, "\r%s [%4zu/%zu] %3d%%  %6.1f s, ~%.0f s left  %-48.48s", title_.c_str(),
               done_, total_, pct, t, left, label.c_str());
  std::fflush(stderr);
}

void ProgressLine::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (tty_) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace tp::bench
