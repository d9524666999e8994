// tp::recorder::Recorder — subscribes to trackpilot topics and stores every sample in a bag.
//
// One reader per topic, with the QoS class of that topic's writers. Samples are taken in the
// DDS listener thread (so a keep-last history never overwrites one before it is seen),
// serialized and queued; the recording thread commits the queue to SQLite in one transaction
// per flush period. If the disk falls behind, the queue is bounded and what does not fit is
// dropped and counted, never silently.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.hpp"
#include "params/params.hpp"
#include "recorder/bag.hpp"
#include "recorder/topic_table.hpp"

namespace tp::recorder {

struct RecorderParams {
  double progress_period_s = 5.0;  ///< wall time between progress lines
  double flush_period_s = 0.2;     ///< wall time a received sample waits at most for its commit
  double max_queue_mb = 512;       ///< queued payload beyond this is dropped (disk too slow)

  void declare(tp::params::Registry& r, const std::string& prefix = "recorder.");
  void validate() const;
};

struct TopicStats {
  std::string topic;
  std::int64_t messages = 0;  ///< stored
  std::int64_t bytes = 0;     ///< payload bytes stored
  std::int64_t dropped = 0;   ///< received but not stored (queue full or not serializable)
  int writers = 0;            ///< matched writers now
};

class Recorder {
 public:
  /// Registers `topics` in `bag` and subscribes to them on `bus`. Both must outlive this.
  Recorder(bus::Bus& bus, BagWriter& bag, const std::vector<TopicSpec>& topics,
           const RecorderParams& params);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Commits queued samples until `stop`; then unsubscribes and commits the rest. Writes a
  /// progress line to `log` every progress period. `tick` (may be empty) is called once per
  /// commit cycle and returns the bus time [ns] shown in progress lines (negative: unknown).
  /// Throws BagError when the bag cannot be written.
  void run(const std::atomic<bool>& stop, std::ostream& log,
           const std::function<std::int64_t()>& tick);

  /// Per topic, in the order given to the constructor.
  std::vector<TopicStats> stats() const;
  /// "12345 msgs (2468.0 msg/s), 3.4 MB; nav/state 500 (100.0/s), ..." over `elapsed_s`.
  std::string progress_line(double elapsed_s) const;

  class Channel;
  class Queue;

 private:
  BagWriter& bag_;
  RecorderParams params_;
  std::unique_ptr<Queue> queue_;
  std::vector<std::unique_ptr<Channel>> channels_;
};

}  // namespace tp::recorder
