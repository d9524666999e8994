// tp::recorder::Replayer — publishes a recorded run back onto the bus, every message unchanged
// (header, vehicle id and sequence numbers as recorded), in receive order, at the recorded
// relative wall-clock timing divided by the rate. Each topic is published with the QoS class it
// was recorded with. Replay onto a domain where the live writers of those topics are not
// running (a second plant clock would confuse every service).
//
// A replay must never drive a vehicle: command and mission topics (TrackSpeedCommand,
// MotorDrive, MissionCommand, Mission: QoS classes commands and mission) are left out unless
// ReplayOptions::include_commands, and tp-replay refuses the production domain (deploy/hosts:
// TP_DOMAIN=0) unless told so explicitly.
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bus/bus.hpp"
#include "recorder/bag.hpp"

namespace tp::recorder {

/// The DDS domain the vehicle and station use in production (deploy/hosts/*/host.env).
inline constexpr int kProductionDomain = 0;

/// Whether `topic` commands the vehicle or sets its mission: its QoS class in the topic table
/// (topic_table.hpp), or else `recorded_qos_class`, is "commands" or "mission".
bool is_command_topic(const std::string& topic, const std::string& recorded_qos_class = "");

struct TopicSelection {
  std::vector<std::string> replay;   ///< topics to write, in the order of `recorded`
  std::vector<std::string> skipped;  ///< command/mission topics left out
};

/// Which of the `recorded` topics (name, QoS class) a replay writes: `requested` (empty: all),
/// without command and mission topics unless `include_commands`. Throws std::invalid_argument
/// when `requested` names a topic that was not recorded, or a command/mission topic without
/// include_commands.
TopicSelection select_replay_topics(
    const std::vector<std::pair<std::string, std::string>>& recorded,
    const std::vector<std::string>& requested, bool include_commands);

/// Empty when tp-replay may write to a domain; else why not (exit code 2). `domain` unset: not
/// given on the command line (the replay has no default domain).
std::string check_replay_domain(const std::optional<int>& domain, bool allow_production);

struct ReplayOptions {
  double rate = 1.0;                  ///< [-] recorded seconds per wall second, > 0
  bool loop = false;                  ///< start again at the end until stopped
  std::vector<std::string> topics;    ///< only these (empty: every recorded topic)
  bool include_commands = false;      ///< also write command and mission topics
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
  /// Creates one writer per selected topic (select_replay_topics) on `bus`'s participant.
  /// Throws BagError on an unknown --topics name or a command topic asked for without
  /// include_commands, and std::runtime_error when a writer cannot be created. Skipped command
  /// topics, and topics of a type this build does not know, get a line on `log`.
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
