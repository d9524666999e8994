// The topic table is the one list: the recorder's topics and every owner derive from it.
#include <gtest/gtest.h>

#include <set>

#include "bus/topic_table.hpp"
#include "bus/topics.hpp"
#include "recorder/topic_table.hpp"

namespace t = tp::bus::topic;

TEST(TopicTable, TheRecorderRecordsExactlyTheTableInItsOrderAndQos) {
  const auto& table = tp::bus::topic_table();
  const auto& rec = tp::recorder::trackpilot_topics();
  ASSERT_EQ(table.size(), rec.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(table[i].name, rec[i].name);
    EXPECT_EQ(table[i].qos_class, rec[i].qos_class) << table[i].name;
  }
}

TEST(TopicTable, EveryTopicHasAWriterAndKnownRolesAndOneCommandAuthority) {
  std::set<std::string> names;
  for (const auto& e : tp::bus::topic_table()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name << " twice";
    EXPECT_FALSE(e.writers.empty()) << e.name;
    for (const auto& r : e.writers) EXPECT_TRUE(tp::bus::is_role(r)) << r;
    for (const auto& r : e.readers) EXPECT_TRUE(tp::bus::is_role(r)) << r;
    // The observer writes nothing; the recorder nothing but its own Health.
    for (const auto& r : e.writers) {
      if (e.name != t::kHealth) {
        EXPECT_NE(r, tp::bus::role::kRecorder) << e.name;
      }
      EXPECT_NE(r, tp::bus::role::kObserver) << e.name;
    }
  }
  auto writers = [](const char* name) { return tp::bus::find_topic(name)->writers; };
  EXPECT_EQ(writers(t::kTrackSpeedCommand), std::vector<std::string>{"control"});
  EXPECT_EQ(writers(t::kMission), std::vector<std::string>{"station"});
  EXPECT_EQ(writers(t::kMissionCommand), std::vector<std::string>{"station"});
  EXPECT_EQ(writers(t::kMotorDrive), std::vector<std::string>{"motor_io"});
  EXPECT_EQ(tp::bus::find_topic("tp/nope"), nullptr);
}
