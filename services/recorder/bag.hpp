// tp::recorder — the run file ("bag"): every message of a run in one SQLite database.
//
// The layout follows ROS 2's sqlite3 bag storage (rosbag2_storage_default_plugins): a `topics`
// table and a `messages` table holding each serialized sample as a BLOB, indexed on receive
// time. trackpilot adds the bus stamp, the DDS writer (GUID, in a table of its own so the 47
// characters are not repeated on every row) and sequence number, and a `metadata` key/value
// table (format version, recorder command line, start and end times):
//
//   topics(id INTEGER PRIMARY KEY, name TEXT UNIQUE, type TEXT, serialization_format TEXT,
//          qos_class TEXT)
//   writers(id INTEGER PRIMARY KEY, guid TEXT UNIQUE)
//   messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, stamp_ns INTEGER,
//            source_timestamp INTEGER, writer_id INTEGER, writer_seq INTEGER, data BLOB)
//   metadata(key TEXT PRIMARY KEY, value TEXT)
//   INDEX timestamp_idx ON messages(timestamp)
//
// timestamp is the recorder's wall clock [ns since the Unix epoch] when it took the sample,
// stamp_ns the sample's bus-clock stamp, source_timestamp the writer's DDS source timestamp.
//
// While recording the database is in WAL mode and messages are inserted in batches, one
// transaction per batch, so the recorder keeps up with the bus; close() folds the WAL back into
// the main file so a finished run is exactly one file. This layer knows nothing of DDS: a
// payload is opaque bytes (CDR with its encapsulation header, serialization_format "cdr").
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace tp::recorder {

/// A bag that cannot be created, opened, read or written; the message names the file and why.
struct BagError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Format version written to metadata "format_version" and PRAGMA user_version.
inline constexpr int kBagFormatVersion = 1;

struct TopicInfo {
  std::int64_t id = 0;
  std::string name;                          ///< e.g. "tp/nav/state"
  std::string type;                          ///< DDS type name, e.g. "tp::msg::NavState"
  std::string serialization_format = "cdr";  ///< how `Message::data` is encoded
  std::string qos_class;                     ///< trackpilot QoS class ("state", "commands", ...)
};

struct Message {
  std::int64_t topic_id = 0;
  std::int64_t recv_ns = 0;     ///< [ns] recorder's wall clock (Unix epoch) when it took the sample
  std::int64_t stamp_ns = 0;    ///< [ns] bus clock: the sample's hdr.stamp_ns
  std::int64_t source_ns = 0;   ///< [ns] writer's wall clock (DDS source timestamp); 0: unknown
  std::string writer_guid;      ///< DDS GUID of the writer; empty: unknown
  std::int64_t writer_seq = 0;  ///< DDS sequence number from that writer; 0: unknown
  std::vector<std::uint8_t> data;  ///< serialized sample
};

struct TopicCount {
  std::int64_t messages = 0;
  std::int64_t bytes = 0;          ///< payload bytes
  std::int64_t first_recv_ns = 0;  ///< [ns] wall clock; 0 when no messages
  std::int64_t last_recv_ns = 0;
  std::int64_t first_stamp_ns = 0;  ///< [ns] bus clock
  std::int64_t last_stamp_ns = 0;
};

/// Writes one new bag. Not thread-safe: one thread calls it (the recorder queues to it).
class BagWriter {
 public:
  /// Creates `path`. Refuses an existing file unless `overwrite` (then it is replaced).
  explicit BagWriter(const std::string& path, bool overwrite = false);
  ~BagWriter();  ///< close(), errors swallowed: call close() to see them
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Registers a topic and returns its id. Adding the same name and type again returns the same
  /// id; the same name with another type throws BagError.
  std::int64_t add_topic(const std::string& name, const std::string& type,
                         const std::string& qos_class,
                         const std::string& serialization_format = "cdr");
  /// Sets (or replaces) a metadata entry.
  void set_metadata(const std::string& key, const std::string& value);
  /// Inserts `batch` in one transaction: all or none. Throws BagError on an unknown topic id or
  /// a failed write.
  void write(const std::vector<Message>& batch);
  /// Checkpoints the WAL into the main file and closes it (the run is then one file).
  /// Idempotent; throws BagError when the file cannot be finished.
  void close();

  const std::string& path() const { return path_; }
  std::int64_t messages_written() const { return messages_; }
  std::int64_t bytes_written() const { return bytes_; }  ///< payload bytes

 private:
  void exec(const std::string& sql);
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  std::int64_t writer_id(const std::string& guid);
  sqlite3_stmt* insert_writer_ = nullptr;
  std::map<std::int64_t, std::string> topic_ids_;
  std::map<std::string, std::int64_t> writer_ids_;
  std::int64_t messages_ = 0, bytes_ = 0;
};

/// Reads a finished (or interrupted) bag. Opening checks that the file exists, is a SQLite
/// database and has the bag schema; reading throws BagError on a damaged file.
class BagReader {
 public:
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<TopicInfo>& topics() const { return topics_; }
  /// The topic called `name`, if recorded.
  std::optional<TopicInfo> topic(const std::string& name) const;
  const TopicInfo& topic_by_id(std::int64_t id) const;  ///< throws BagError on an unknown id
  std::map<std::string, std::string> metadata() const;
  /// Message count, payload bytes and time span per topic id (every topic listed, even empty).
  std::map<std::int64_t, TopicCount> counts() const;
  std::int64_t message_count() const;

  /// Visits messages in receive-time order (ties in insertion order), only those of
  /// `topic_ids` when not empty. `f` returns false to stop early. Throws BagError when a page
  /// of the file is damaged.
  void for_each(const std::function<bool(const Message&)>& f,
                const std::vector<std::int64_t>& topic_ids = {}) const;

  /// SQLite's integrity check: empty when the file is sound, else the problems found.
  std::vector<std::string> verify() const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<TopicInfo> topics_;
  std::map<std::int64_t, std::string> writers_;
};

/// "tp/nav/state" -> "tp_nav_state": a topic name as a file name.
std::string topic_file_stem(const std::string& topic_name);

}  // namespace tp::recorder
