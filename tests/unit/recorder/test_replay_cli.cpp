// tp-replay's command line: exit code 2 for a missing or refused --domain and for a command topic
// asked for without --include-commands, before any DDS participant exists; and a replay that
// skips the command topics says so.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bus/topics.hpp"
#include "recorder/bag.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int rc = -1;
  std::string out;  // stdout and stderr
};

Run run(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / ("tp-replay-cli-" + std::to_string(getpid()));
  const std::string cmd = std::string(TP_REPLAY_BIN) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Run r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(log);
  std::ostringstream s;
  s << f.rdbuf();
  r.out = s.str();
  fs::remove(log);
  return r;
}

class ReplayCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tp-replay-cli-test-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    bag_ = (dir_ / "run.db").string();
    tp::recorder::BagWriter w(bag_);
    w.add_topic(tp::bus::topic::kPathStatus, "tp::msg::PathStatus", "state");
    w.add_topic(tp::bus::topic::kMissionCommand, "tp::msg::MissionCommand", "commands");
    w.add_topic(tp::bus::topic::kTrackSpeedCommand, "tp::msg::TrackSpeedCommand", "commands");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string bag_;
};

TEST_F(ReplayCli, NoDomainIsAUsageError) {
  const auto r = run(bag_);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--domain is required"), std::string::npos) << r.out;
}

TEST_F(ReplayCli, ProductionDomainIsRefusedUnlessAllowed) {
  const auto r = run(bag_ + " --domain 0");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("production domain"), std::string::npos) << r.out;
  // Allowed, it goes on to the file (a missing one here, so still 2 but for that reason).
  const auto a = run((dir_ / "missing.db").string() + " --domain 0 --allow-production-domain");
  EXPECT_EQ(a.rc, 2) << a.out;
  EXPECT_EQ(a.out.find("production domain"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("does not exist"), std::string::npos) << a.out;
}

TEST_F(ReplayCli, UnknownFlagIsTwoNotCli11sCode) {
  const auto r = run(bag_ + " --domain 5 --no-such-flag");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_EQ(run("--help").rc, 0);
}

TEST_F(ReplayCli, CommandTopicWithoutIncludeCommandsIsAUsageError) {
  const auto r =
      run(bag_ + " --domain 5 --topics " + std::string(tp::bus::topic::kTrackSpeedCommand));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--include-commands"), std::string::npos) << r.out;
}

TEST_F(ReplayCli, ReplaySkipsTheCommandTopicsAndSaysSo) {
  const int domain = 150 + static_cast<int>(getpid() % 60);
  const auto r = run(bag_ + " --domain " + std::to_string(domain) + " --start-delay 0 --profile " +
                     std::string(TP_SOURCE_DIR_DEFAULT) + "/deploy/dds/trackpilot.xml");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("skipping " + std::string(tp::bus::topic::kMissionCommand)),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("skipping " + std::string(tp::bus::topic::kTrackSpeedCommand)),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("skipping " + std::string(tp::bus::topic::kPathStatus)), std::string::npos)
      << r.out;
}

}  // namespace
