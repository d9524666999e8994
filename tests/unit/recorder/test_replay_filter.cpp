// tp-replay's safety rules (recorder/replay.hpp): which topics a replay writes and which DDS
// domains it refuses.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bus/topics.hpp"
#include "recorder/replay.hpp"
#include "recorder/topic_table.hpp"

namespace tp::recorder {
namespace {

namespace topic = tp::bus::topic;

std::vector<std::pair<std::string, std::string>> every_topic() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& t : trackpilot_topics()) out.emplace_back(t.name, t.qos_class);
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

const char* const kCommandTopics[] = {topic::kMissionCommand, topic::kMission,
                                      topic::kTrackSpeedCommand, topic::kMotorDrive};

TEST(ReplayTopics, CommandAndMissionTopicsAreTheFourThatDriveTheVehicle) {
  for (const char* t : kCommandTopics) EXPECT_TRUE(is_command_topic(t)) << t;
  for (const char* t : {topic::kPathStatus, topic::kNavState, topic::kPoseFix, topic::kClock,
                        topic::kHealth, topic::kDriveFeedback}) {
    EXPECT_FALSE(is_command_topic(t)) << t;
  }
  // A topic this build does not know is judged by the QoS class it was recorded with.
  EXPECT_TRUE(is_command_topic("tp/other/cmd", "commands"));
  EXPECT_TRUE(is_command_topic("tp/other/plan", "mission"));
  EXPECT_FALSE(is_command_topic("tp/other/state", "state"));
  // The table's class wins over a relabelled recording.
  EXPECT_TRUE(is_command_topic(topic::kTrackSpeedCommand, "state"));
}

TEST(ReplayTopics, DefaultSelectionSkipsEveryCommandTopicAndSaysWhich) {
  const auto sel = select_replay_topics(every_topic(), {}, false);
  for (const char* t : kCommandTopics) {
    EXPECT_FALSE(contains(sel.replay, t)) << t;
    EXPECT_TRUE(contains(sel.skipped, t)) << t;
  }
  EXPECT_EQ(sel.skipped.size(), 4u);
  EXPECT_EQ(sel.replay.size() + sel.skipped.size(), trackpilot_topics().size());
  EXPECT_TRUE(contains(sel.replay, topic::kPathStatus));
  EXPECT_EQ(sel.replay.front(), trackpilot_topics()[1].name);  // the recorded order is kept
}

TEST(ReplayTopics, IncludeCommandsReplaysEverything) {
  const auto sel = select_replay_topics(every_topic(), {}, true);
  EXPECT_TRUE(sel.skipped.empty());
  EXPECT_EQ(sel.replay.size(), trackpilot_topics().size());
  const auto one = select_replay_topics(every_topic(), {topic::kMissionCommand}, true);
  ASSERT_EQ(one.replay.size(), 1u);
  EXPECT_EQ(one.replay[0], topic::kMissionCommand);
}

TEST(ReplayTopics, AskingForACommandTopicWithoutTheFlagIsAnError) {
  try {
    select_replay_topics(every_topic(), {topic::kPathStatus, topic::kTrackSpeedCommand}, false);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--include-commands"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(topic::kTrackSpeedCommand), std::string::npos);
  }
  EXPECT_THROW(select_replay_topics(every_topic(), {"tp/no/such"}, true), std::invalid_argument);
  const auto sel = select_replay_topics(every_topic(), {topic::kPathStatus}, false);
  ASSERT_EQ(sel.replay.size(), 1u);
  EXPECT_TRUE(sel.skipped.empty());
}

TEST(ReplayDomain, RequiredAndNeverTheProductionDomainUnlessAllowed) {
  EXPECT_EQ(kProductionDomain, 0);
  EXPECT_NE(check_replay_domain(std::nullopt, false).find("--domain is required"),
            std::string::npos);
  EXPECT_NE(check_replay_domain(std::nullopt, true), "");  // the flag does not pick a domain
  EXPECT_NE(check_replay_domain(0, false).find("production domain"), std::string::npos);
  EXPECT_EQ(check_replay_domain(0, true), "");
  EXPECT_EQ(check_replay_domain(7, false), "");
}

}  // namespace
}  // namespace tp::recorder
