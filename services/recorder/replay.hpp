// tp::recorder::Replayer — publishes a recorded run back onto the bus, every message unchanged
// (header, vehicle id and sequence numbers as recorded), in receive order, at the recorded
// relative wall-clock timing divided by the rate. Each topic is published with the QoS class it
// was recorded with. Replay onto a domain where the live writers of those topics are not
// running (a second plant clock would confuse every service).
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.hpp"
#include "recorder/bag.hpp"

namespace tp::recorder {

struct ReplayOptions {
  double rate = 1.0;                  ///< [-] recorded seconds per wall second, > 0
  bool loop = false;                  ///< start again at the end until stopped
  std::vector<std::string> topics;    ///< only these (empty: every recorded topic)
  std::vector<std::string> wait_for;  ///< wait until these topics have a matched reader
  double wait_timeout_s = 10.0;       ///< [s] wall time for wait_for
  double start_delay_s = 1.0;         ///< [s] discovery time before the first message
  double progress_period_s = 5.0;     ///< [s] wall time between progress lines

  void validate() const;  ///< throws std::invalid_argument naming the bad option
};

struct ReplayResult {
  std::int64_t published = 0;  ///< messages written to the bus
  std::int64_t failed = 0;     ///< not decodable or refused by DDS
  int passes = 0;
  bool stopped = false;  ///< ended by the stop flag, not by the end of the run
};

class Replayer {
 public:
  /// Creates one writer per selected topic on `bus`'s participant. Throws BagError on an
  /// unknown --topics name, and std::runtime_error when a writer cannot be created. Topics of a
  /// type this build does not know are skipped with a line on `log`.
  Replayer(bus::Bus& bus, const BagReader& bag, const ReplayOptions& options, std::ostream& log);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  /// Waits for the readers (wait_for or start delay), then replays. Returns when the run (or
  /// every pass with loop) is over or `stop` is set. False from the wait: see `waited_ok()`.
  ReplayResult run(const std::atomic<bool>& stop);
  /// False when a wait_for topic found no reader within the timeout.
  bool waited_ok() const { return waited_ok_; }

  class Republisher;

 private:
  bool wait_readers(const std::atomic<bool>& stop);
  const BagReader& bag_;
  ReplayOptions opt_;
  std::ostream& log_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;  // the bus's
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;            // ours
  std::map<std::int64_t, std::unique_ptr<Republisher>> pubs_;
  bool waited_ok_ = true;
};

}  // namespace tp::recorder
