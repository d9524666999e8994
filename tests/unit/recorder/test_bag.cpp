// The recorder's run file (services/recorder/bag.hpp): round trips, batches, schema, and the
// errors a missing, foreign, truncated or damaged file gives.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "recorder/bag.hpp"

namespace fs = std::filesystem;
using tp::recorder::BagError;
using tp::recorder::BagReader;
using tp::recorder::BagWriter;
using tp::recorder::Message;

namespace {

class BagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tp-bag-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

Message msg(std::int64_t topic, std::int64_t recv, std::vector<std::uint8_t> data,
            std::string guid = "01.0f.aa|0.0.1.3", std::int64_t seq = 1) {
  Message m;
  m.topic_id = topic;
  m.recv_ns = recv;
  m.stamp_ns = recv / 10;
  m.source_ns = recv - 5;
  m.writer_guid = std::move(guid);
  m.writer_seq = seq;
  m.data = std::move(data);
  return m;
}

std::vector<Message> read_all(const BagReader& r, const std::vector<std::int64_t>& ids = {}) {
  std::vector<Message> out;
  r.for_each(
      [&](const Message& m) {
        out.push_back(m);
        return true;
      },
      ids);
  return out;
}

/// What the test expects an error message to contain, for a readable failure.
void expect_error(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no BagError (expected one mentioning '" << part << "')";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST_F(BagTest, RoundTripKeepsEveryFieldAndOrdersByReceiveTime) {
  const std::string p = path("run.db");
  std::int64_t nav = 0, status = 0;
  {
    BagWriter w(p);
    nav = w.add_topic("tp/nav/state", "tp::msg::NavState", "state");
    status = w.add_topic("tp/guidance/path_status", "tp::msg::PathStatus", "state");
    // Written out of receive order, with a tie at 300 and bytes that are not text.
    w.write({msg(nav, 300, {0x00, 0x01, 0xff, 0x00}, "g1", 7), msg(status, 100, {0x42}, "g2", 1)});
    w.write({msg(nav, 200, {}, "", 0), msg(status, 300, {9, 8, 7}, "g2", 2)});
    w.set_metadata("k", "v1");
    w.set_metadata("k", "v2");
    EXPECT_EQ(w.messages_written(), 4);
    EXPECT_EQ(w.bytes_written(), 8);
    w.close();
  }
  BagReader r(p);
  ASSERT_EQ(r.topics().size(), 2u);
  EXPECT_EQ(r.topics()[0].name, "tp/nav/state");
  EXPECT_EQ(r.topics()[0].type, "tp::msg::NavState");
  EXPECT_EQ(r.topics()[0].qos_class, "state");
  EXPECT_EQ(r.topics()[0].serialization_format, "cdr");
  EXPECT_EQ(r.topic("tp/guidance/path_status")->id, status);
  EXPECT_FALSE(r.topic("tp/none"));
  EXPECT_EQ(r.metadata().at("k"), "v2");
  EXPECT_EQ(r.metadata().at("format"), "trackpilot-bag");
  EXPECT_EQ(r.message_count(), 4);

  const auto all = read_all(r);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].recv_ns, 100);
  EXPECT_EQ(all[1].recv_ns, 200);
  EXPECT_EQ(all[2].recv_ns, 300);  // the tie keeps insertion order: nav first
  EXPECT_EQ(all[2].topic_id, nav);
  EXPECT_EQ(all[3].topic_id, status);
  EXPECT_EQ(all[2].data, (std::vector<std::uint8_t>{0x00, 0x01, 0xff, 0x00}));
  EXPECT_EQ(all[2].writer_guid, "g1");
  EXPECT_EQ(all[2].writer_seq, 7);
  EXPECT_EQ(all[2].stamp_ns, 30);
  EXPECT_EQ(all[2].source_ns, 295);
  EXPECT_TRUE(all[1].data.empty());
  EXPECT_EQ(all[1].writer_guid, "");  // unknown writer stays unknown

  const auto only_status = read_all(r, {status});
  ASSERT_EQ(only_status.size(), 2u);
  EXPECT_EQ(only_status[1].data, (std::vector<std::uint8_t>{9, 8, 7}));

  const auto c = r.counts();
  EXPECT_EQ(c.at(nav).messages, 2);
  EXPECT_EQ(c.at(nav).bytes, 4);
  EXPECT_EQ(c.at(nav).first_recv_ns, 200);
  EXPECT_EQ(c.at(nav).last_recv_ns, 300);
  EXPECT_EQ(c.at(status).first_stamp_ns, 10);
  EXPECT_TRUE(r.verify().empty());
}

TEST_F(BagTest, StopsEarlyWhenTheVisitorSaysSo) {
  const std::string p = path("run.db");
  {
    BagWriter w(p);
    const auto t = w.add_topic("a", "T", "state");
    w.write({msg(t, 1, {1}), msg(t, 2, {2}), msg(t, 3, {3})});
  }
  BagReader r(p);
  int seen = 0;
  r.for_each([&](const Message&) { return ++seen < 2; });
  EXPECT_EQ(seen, 2);
}

TEST_F(BagTest, ManyMessagesInOneTransaction) {
  const std::string p = path("big.db");
  constexpr int kN = 100000;
  std::vector<Message> batch;
  for (int i = 0; i < kN; ++i) {
    batch.push_back(msg(1 + i % 3, 1000 + i, std::vector<std::uint8_t>(60, std::uint8_t(i)),
                        "writer-" + std::to_string(i % 5), i));
  }
  const auto t0 = std::chrono::steady_clock::now();
  {
    BagWriter w(p);
    for (const char* n : {"a", "b", "c"}) w.add_topic(n, "T", "sensors");
    w.write(batch);
    w.close();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ figures  ] " << kN << " messages of 60 B in one transaction: " << s << " s ("
            << kN / s << " msg/s), file " << fs::file_size(p) / 1e6 << " MB\n";
  BagReader r(p);
  EXPECT_EQ(r.message_count(), kN);
  std::int64_t n = 0, last = 0;
  bool ordered = true;
  r.for_each([&](const Message& m) {
    ordered = ordered && m.recv_ns > last && m.data.size() == 60 &&
              m.data[0] == std::uint8_t(m.writer_seq) &&
              m.writer_guid == "writer-" + std::to_string(m.writer_seq % 5);
    last = m.recv_ns;
    ++n;
    return true;
  });
  EXPECT_EQ(n, kN);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(r.counts().at(2).messages, kN / 3);
}

TEST_F(BagTest, ABatchWithAnUnknownTopicIsRefusedWhole) {
  const std::string p = path("run.db");
  {
    BagWriter w(p);
    const auto t = w.add_topic("a", "T", "state");
    w.write({msg(t, 1, {1})});
    expect_error([&] { w.write({msg(t, 2, {2}), msg(t + 5, 3, {3})}); }, "unknown topic id");
    EXPECT_EQ(w.messages_written(), 1);
  }
  EXPECT_EQ(BagReader(p).message_count(), 1);
}

TEST_F(BagTest, TopicsAreAddedOnceAndKeepTheirType) {
  BagWriter w(path("run.db"));
  const auto a = w.add_topic("tp/a", "T1", "state");
  EXPECT_EQ(w.add_topic("tp/a", "T1", "state"), a);
  EXPECT_NE(w.add_topic("tp/b", "T1", "state"), a);
  expect_error([&] { w.add_topic("tp/a", "T2", "state"); }, "already recorded as type 'T1'");
  expect_error([&] { w.add_topic("", "T2", "state"); }, "empty topic");
}

TEST_F(BagTest, RefusesToOverwriteUnlessAsked) {
  const std::string p = path("run.db");
  {
    BagWriter w(p);
    const auto t = w.add_topic("a", "T", "state");
    w.write({msg(t, 1, {1}), msg(t, 2, {2})});
  }
  expect_error([&] { BagWriter again(p); }, "already exists");
  EXPECT_EQ(BagReader(p).message_count(), 2);
  { BagWriter fresh(p, true); }
  EXPECT_EQ(BagReader(p).message_count(), 0);
}

TEST_F(BagTest, SchemaIsTheDocumentedOneAndAClosedBagIsOneFile) {
  const std::string p = path("run.db");
  {
    BagWriter w(p);
    const auto t = w.add_topic("a", "T", "state");
    w.write({msg(t, 1, {1})});
    EXPECT_TRUE(fs::exists(p + "-wal"));  // recording in WAL mode
    w.close();
  }
  EXPECT_FALSE(fs::exists(p + "-wal"));
  EXPECT_FALSE(fs::exists(p + "-shm"));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(p.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto query = [&](const std::string& sql) {
    std::vector<std::string> rows;
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    while (s && sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const auto* t = sqlite3_column_text(s, c);
        row += (c ? "|" : "") + std::string(t ? reinterpret_cast<const char*>(t) : "");
      }
      rows.push_back(row);
    }
    sqlite3_finalize(s);
    return rows;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(query("SELECT name FROM pragma_table_info('messages')"),
            (V{"id", "topic_id", "timestamp", "stamp_ns", "source_timestamp", "writer_id",
               "writer_seq", "data"}));
  EXPECT_EQ(query("SELECT name FROM pragma_table_info('topics')"),
            (V{"id", "name", "type", "serialization_format", "qos_class"}));
  EXPECT_EQ(query("SELECT name FROM pragma_table_info('writers')"), (V{"id", "guid"}));
  EXPECT_EQ(query("SELECT name FROM pragma_table_info('metadata')"), (V{"key", "value"}));
  EXPECT_EQ(query("SELECT name FROM pragma_index_info('timestamp_idx')"), (V{"timestamp"}));
  EXPECT_EQ(query("PRAGMA journal_mode"), (V{"delete"}));
  EXPECT_EQ(query("PRAGMA application_id"), (V{std::to_string(0x54504247)}));
  EXPECT_EQ(query("SELECT typeof(data) FROM messages"), (V{"blob"}));
  sqlite3_close(db);
}

TEST_F(BagTest, AKilledRecordingKeepsItsCommittedBatches) {
  const std::string p = path("killed.db");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    BagWriter* w = new BagWriter(p);  // never closed: the process dies with the WAL open
    const auto t = w->add_topic("a", "T", "state");
    w->write({msg(t, 1, {1}), msg(t, 2, {2})});
    w->write({msg(t, 3, {3})});
    _exit(0);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  ASSERT_TRUE(fs::exists(p + "-wal"));
  BagReader r(p);
  EXPECT_EQ(r.message_count(), 3);
  EXPECT_TRUE(r.verify().empty());
}

TEST_F(BagTest, MissingFileIsAClearError) {
  expect_error([&] { BagReader r(path("nope.db")); }, "does not exist");
  expect_error([&] { BagReader r(dir_.string()); }, "is not a file");
  EXPECT_FALSE(fs::exists(path("nope.db")));  // opening did not create it
}

TEST_F(BagTest, AFileThatIsNotABagIsAClearError) {
  const std::string junk = path("junk.db");
  std::ofstream(junk) << "this is not an SQLite database, just some text\n";
  expect_error([&] { BagReader r(junk); }, "is not a trackpilot bag");
  const std::string empty = path("empty.db");
  std::ofstream{empty};
  expect_error([&] { BagReader r(empty); }, "not a trackpilot bag");
  // A valid SQLite file of another application.
  const std::string other = path("other.db");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE x(a);", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  expect_error([&] { BagReader r(other); }, "not a trackpilot bag");
}

TEST_F(BagTest, ATruncatedOrDamagedBagIsReported) {
  const std::string p = path("run.db");
  {
    BagWriter w(p);
    const auto t = w.add_topic("a", "T", "state");
    std::vector<Message> batch;
    for (int i = 0; i < 20000; ++i) batch.push_back(msg(t, i, std::vector<std::uint8_t>(50, 7)));
    w.write(batch);
  }
  const auto size = fs::file_size(p);
  // Truncated (a copy cut short, a full disk): the pages that are gone are noticed.
  const std::string cut = path("cut.db");
  fs::copy_file(p, cut);
  fs::resize_file(cut, size / 2);
  bool reported = false;
  try {
    BagReader r(cut);
    reported = !r.verify().empty();
    std::int64_t n = 0;
    r.for_each([&](const Message&) { return ++n, true; });
    reported = reported || n != 20000;
  } catch (const BagError& e) {
    reported = true;
  }
  EXPECT_TRUE(reported);
  // Garbage over pages in the middle: the integrity check names the damage, reading throws.
  const std::string bad = path("bad.db");
  fs::copy_file(p, bad);
  {
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 3));
    const std::string garbage(16384, '\x5a');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  BagReader r(bad);
  EXPECT_FALSE(r.verify().empty());
  EXPECT_THROW(read_all(r), BagError);
}

TEST(BagNames, TopicFileStem) {
  EXPECT_EQ(tp::recorder::topic_file_stem("tp/nav/state"), "tp_nav_state");
  EXPECT_EQ(tp::recorder::topic_file_stem("a b/../c"), "a_b____c");
  EXPECT_EQ(tp::recorder::topic_file_stem(""), "_");
}
