#include "recorder/bag.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <system_error>

namespace tp::recorder {
namespace {

namespace fs = std::filesystem;

// 'TPBG': marks the file as a trackpilot bag for `file`-like tools and for BagReader.
constexpr int kApplicationId = 0x54504247;

/// An owned prepared statement.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql, const std::string& path) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db);
      sqlite3_finalize(s_);
      throw BagError("bag '" + path + "': " + why);
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() { return s_; }
  /// SQLITE_ROW or SQLITE_DONE; anything else throws with SQLite's reason.
  int step(const std::string& path) {
    const int rc = sqlite3_step(s_);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
      throw BagError("bag '" + path + "': " + sqlite3_errmsg(db_));
    return rc;
  }
  std::string text(int col) {
    const auto* t = sqlite3_column_text(s_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::int64_t i64(int col) { return sqlite3_column_int64(s_, col); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

void exec_on(sqlite3* db, const std::string& sql, const std::string& path) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    throw BagError("bag '" + path + "': " + why);
  }
}

const char* kSchema = R"sql(
CREATE TABLE writers(id INTEGER PRIMARY KEY, guid TEXT NOT NULL UNIQUE);
CREATE TABLE topics(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  type TEXT NOT NULL,
  serialization_format TEXT NOT NULL,
  qos_class TEXT NOT NULL);
CREATE TABLE messages(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  timestamp INTEGER NOT NULL,
  stamp_ns INTEGER NOT NULL,
  source_timestamp INTEGER NOT NULL,
  writer_id INTEGER NOT NULL,
  writer_seq INTEGER NOT NULL,
  data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages(timestamp ASC);
CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT NOT NULL);
)sql";

}  // namespace

std::string topic_file_stem(const std::string& topic_name) {
  std::string s;
  for (char c : topic_name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '-';
    s += keep ? c : '_';
  }
  return s.empty() ? "_" : s;
}

// ---------------------------------------------------------------------------------------------
BagWriter::BagWriter(const std::string& path, bool overwrite) : path_(path) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!overwrite) throw BagError("bag '" + path + "' already exists (refusing to overwrite it)");
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix, ec);
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError("cannot create bag '" + path + "': " + why);
  }
  try {
    // WAL + synchronous=NORMAL: a commit is an append to the WAL without fsync, so batches are
    // cheap; the file stays consistent if the recorder is killed (the last batch may be lost).
    exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    exec("PRAGMA application_id=" + std::to_string(kApplicationId) +
         "; PRAGMA user_version=" + std::to_string(kBagFormatVersion) + ";");
    exec(std::string("BEGIN;") + kSchema + "COMMIT;");
    if (sqlite3_prepare_v2(db_,
                           "INSERT INTO messages(topic_id, timestamp, stamp_ns, source_timestamp, "
                           "writer_id, writer_seq, data) VALUES(?,?,?,?,?,?,?)",
                           -1, &insert_, nullptr) != SQLITE_OK ||
        sqlite3_prepare_v2(db_, "INSERT INTO writers(guid) VALUES(?)", -1, &insert_writer_,
                           nullptr) != SQLITE_OK)
      throw BagError("bag '" + path + "': " + sqlite3_errmsg(db_));
    set_metadata("format", "trackpilot-bag");
    set_metadata("format_version", std::to_string(kBagFormatVersion));
  } catch (...) {
    sqlite3_finalize(insert_);
    sqlite3_finalize(insert_writer_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const BagError&) {
    // Destructors do not throw; close() reports the same error to a caller that asks.
  }
}

void BagWriter::exec(const std::string& sql) {
  if (!db_) throw BagError("bag '" + path_ + "' is closed");
  exec_on(db_, sql, path_);
}

std::int64_t BagWriter::add_topic(const std::string& name, const std::string& type,
                                  const std::string& qos_class,
                                  const std::string& serialization_format) {
  if (!db_) throw BagError("bag '" + path_ + "' is closed");
  if (name.empty() || type.empty()) throw BagError("bag '" + path_ + "': empty topic or type name");
  {
    Stmt q(db_, "SELECT id, type FROM topics WHERE name=?", path_);
    sqlite3_bind_text(q.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
    if (q.step(path_) == SQLITE_ROW) {
      if (q.text(1) != type)
        throw BagError("bag '" + path_ + "': topic '" + name + "' already recorded as type '" +
                       q.text(1) + "', not '" + type + "'");
      return q.i64(0);
    }
  }
  Stmt ins(db_, "INSERT INTO topics(name, type, serialization_format, qos_class) VALUES(?,?,?,?)",
           path_);
  sqlite3_bind_text(ins.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(ins.get(), 2, type.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(ins.get(), 3, serialization_format.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(ins.get(), 4, qos_class.c_str(), -1, SQLITE_TRANSIENT);
  ins.step(path_);
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  topic_ids_[id] = name;
  return id;
}

void BagWriter::set_metadata(const std::string& key, const std::string& value) {
  if (!db_) throw BagError("bag '" + path_ + "' is closed");
  Stmt q(db_, "INSERT OR REPLACE INTO metadata(key, value) VALUES(?,?)", path_);
  sqlite3_bind_text(q.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q.get(), 2, value.c_str(), -1, SQLITE_TRANSIENT);
  q.step(path_);
}

std::int64_t BagWriter::writer_id(const std::string& guid) {
  if (guid.empty()) return 0;
  auto it = writer_ids_.find(guid);
  if (it != writer_ids_.end()) return it->second;
  sqlite3_reset(insert_writer_);
  sqlite3_bind_text(insert_writer_, 1, guid.c_str(), static_cast<int>(guid.size()),
                    SQLITE_TRANSIENT);
  if (sqlite3_step(insert_writer_) != SQLITE_DONE)
    throw BagError("bag '" + path_ + "': insert failed: " + sqlite3_errmsg(db_));
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  writer_ids_[guid] = id;
  return id;
}

void BagWriter::write(const std::vector<Message>& batch) {
  if (!db_) throw BagError("bag '" + path_ + "' is closed");
  if (batch.empty()) return;
  for (const auto& m : batch) {
    if (!topic_ids_.count(m.topic_id))
      throw BagError("bag '" + path_ + "': message for unknown topic id " +
                     std::to_string(m.topic_id));
  }
  exec("BEGIN IMMEDIATE");
  std::int64_t bytes = 0;
  const auto known_writers = writer_ids_;  // restored if the transaction rolls back
  try {
    for (const auto& m : batch) {
      const std::int64_t wid = writer_id(m.writer_guid);
      sqlite3_reset(insert_);
      sqlite3_bind_int64(insert_, 1, m.topic_id);
      sqlite3_bind_int64(insert_, 2, m.recv_ns);
      sqlite3_bind_int64(insert_, 3, m.stamp_ns);
      sqlite3_bind_int64(insert_, 4, m.source_ns);
      sqlite3_bind_int64(insert_, 5, wid);
      sqlite3_bind_int64(insert_, 6, m.writer_seq);
      // A zero-length blob must still be a BLOB (not NULL): pass a non-null pointer.
      static const std::uint8_t kEmpty = 0;
      sqlite3_bind_blob64(insert_, 7, m.data.empty() ? &kEmpty : m.data.data(), m.data.size(),
                          SQLITE_STATIC);
      if (sqlite3_step(insert_) != SQLITE_DONE)
        throw BagError("bag '" + path_ + "': insert failed: " + sqlite3_errmsg(db_));
      bytes += static_cast<std::int64_t>(m.data.size());
    }
    sqlite3_reset(insert_);
    sqlite3_clear_bindings(insert_);
    exec("COMMIT");
  } catch (...) {
    sqlite3_reset(insert_);
    sqlite3_clear_bindings(insert_);
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    writer_ids_ = known_writers;
    throw;
  }
  messages_ += static_cast<std::int64_t>(batch.size());
  bytes_ += bytes;
}

void BagWriter::close() {
  if (!db_) return;
  sqlite3_finalize(insert_);
  sqlite3_finalize(insert_writer_);
  insert_ = insert_writer_ = nullptr;
  std::string why;
  char* err = nullptr;
  // Fold the WAL into the database and leave WAL mode, so the finished run is one plain file
  // that any sqlite3 (also on a read-only medium) opens.
  if (sqlite3_exec(db_, "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;", nullptr,
                   nullptr, &err) != SQLITE_OK) {
    why = err ? err : sqlite3_errmsg(db_);
  }
  sqlite3_free(err);
  if (sqlite3_close(db_) != SQLITE_OK && why.empty()) why = sqlite3_errmsg(db_);
  db_ = nullptr;
  if (!why.empty()) throw BagError("bag '" + path_ + "': cannot finish the file: " + why);
}

// ---------------------------------------------------------------------------------------------
BagReader::BagReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw BagError("no bag at '" + path + "' (file does not exist)");
  if (!fs::is_regular_file(path, ec)) throw BagError("'" + path + "' is not a file");
  // A recording that was killed leaves its last batches in the -wal file; opening read-write
  // lets SQLite fold them in instead of failing.
  const bool wal = fs::exists(path + "-wal", ec);
  const int flags = wal ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError("cannot open bag '" + path + "': " + why);
  }
  try {
    std::int64_t app_id = 0, version = 0;
    try {
      Stmt a(db_, "PRAGMA application_id", path_);
      if (a.step(path_) == SQLITE_ROW) app_id = a.i64(0);
      Stmt v(db_, "PRAGMA user_version", path_);
      if (v.step(path_) == SQLITE_ROW) version = v.i64(0);
    } catch (const BagError& e) {
      if (sqlite3_errcode(db_) == SQLITE_CORRUPT)
        throw BagError("bag '" + path + "' is damaged (" + sqlite3_errmsg(db_) + ")");
      throw BagError("'" + path + "' is not a trackpilot bag (" + sqlite3_errmsg(db_) + ")");
    }
    if (app_id != kApplicationId)
      throw BagError("'" + path +
                     "' is not a trackpilot bag (an SQLite file without the bag's application "
                     "id: another program's, or its header is damaged)");
    if (version > kBagFormatVersion)
      throw BagError("bag '" + path + "' has format version " + std::to_string(version) +
                     "; this tool reads up to " + std::to_string(kBagFormatVersion));
    for (const char* table : {"topics", "writers", "messages", "metadata"}) {
      Stmt t(db_, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?", path_);
      sqlite3_bind_text(t.get(), 1, table, -1, SQLITE_STATIC);
      if (t.step(path_) != SQLITE_ROW)
        throw BagError("bag '" + path + "' is damaged: no table '" + table + "'");
    }
    Stmt q(db_, "SELECT id, name, type, serialization_format, qos_class FROM topics ORDER BY id",
           path_);
    while (q.step(path_) == SQLITE_ROW) {
      topics_.push_back({q.i64(0), q.text(1), q.text(2), q.text(3), q.text(4)});
    }
    Stmt w(db_, "SELECT id, guid FROM writers", path_);
    while (w.step(path_) == SQLITE_ROW) writers_[w.i64(0)] = w.text(1);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

BagReader::~BagReader() {
  sqlite3_close(db_);
}

std::optional<TopicInfo> BagReader::topic(const std::string& name) const {
  for (const auto& t : topics_) {
    if (t.name == name) return t;
  }
  return std::nullopt;
}

const TopicInfo& BagReader::topic_by_id(std::int64_t id) const {
  for (const auto& t : topics_) {
    if (t.id == id) return t;
  }
  throw BagError("bag '" + path_ + "' is damaged: message of unknown topic id " +
                 std::to_string(id));
}

std::map<std::string, std::string> BagReader::metadata() const {
  std::map<std::string, std::string> out;
  Stmt q(db_, "SELECT key, value FROM metadata", path_);
  while (q.step(path_) == SQLITE_ROW) out[q.text(0)] = q.text(1);
  return out;
}

std::map<std::int64_t, TopicCount> BagReader::counts() const {
  std::map<std::int64_t, TopicCount> out;
  for (const auto& t : topics_) out[t.id] = {};
  Stmt q(db_,
         "SELECT topic_id, COUNT(*), SUM(LENGTH(data)), MIN(timestamp), MAX(timestamp), "
         "MIN(stamp_ns), MAX(stamp_ns) FROM messages GROUP BY topic_id",
         path_);
  while (q.step(path_) == SQLITE_ROW) {
    out[q.i64(0)] = {q.i64(1), q.i64(2), q.i64(3), q.i64(4), q.i64(5), q.i64(6)};
  }
  return out;
}

std::int64_t BagReader::message_count() const {
  Stmt q(db_, "SELECT COUNT(*) FROM messages", path_);
  q.step(path_);
  return q.i64(0);
}

void BagReader::for_each(const std::function<bool(const Message&)>& f,
                         const std::vector<std::int64_t>& topic_ids) const {
  std::string sql =
      "SELECT topic_id, timestamp, stamp_ns, source_timestamp, writer_id, writer_seq, data "
      "FROM messages";
  if (!topic_ids.empty()) {
    sql += " WHERE topic_id IN (";
    for (std::size_t i = 0; i < topic_ids.size(); ++i) sql += i ? ",?" : "?";
    sql += ")";
  }
  sql += " ORDER BY timestamp, id";
  Stmt q(db_, sql, path_);
  for (std::size_t i = 0; i < topic_ids.size(); ++i)
    sqlite3_bind_int64(q.get(), static_cast<int>(i + 1), topic_ids[i]);
  Message m;
  while (q.step(path_) == SQLITE_ROW) {
    m.topic_id = q.i64(0);
    m.recv_ns = q.i64(1);
    m.stamp_ns = q.i64(2);
    m.source_ns = q.i64(3);
    const auto w = writers_.find(q.i64(4));
    if (w == writers_.end()) {
      m.writer_guid.clear();
    } else if (m.writer_guid != w->second) {
      m.writer_guid = w->second;
    }
    m.writer_seq = q.i64(5);
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(q.get(), 6));
    const int n = sqlite3_column_bytes(q.get(), 6);
    m.data.assign(blob, blob + (blob ? n : 0));
    if (!f(m)) return;
  }
}

std::vector<std::string> BagReader::verify() const {
  std::vector<std::string> problems;
  try {
    Stmt q(db_, "PRAGMA integrity_check", path_);
    while (q.step(path_) == SQLITE_ROW) {
      if (q.text(0) != "ok") problems.push_back(q.text(0));
    }
  } catch (const BagError& e) {
    problems.push_back(e.what());
  }
  return problems;
}

}  // namespace tp::recorder
