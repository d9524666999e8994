#include <gtest/gtest.h>

#include <cmath>

#include "safety/input_check.hpp"

namespace {

using tp::safety::InputGate;
using tp::safety::InputMonitor;
using tp::safety::Reject;

constexpr tp::time::Nanos kS = 1'000'000'000;

TEST(InputCheck, JudgesFutureAndStaleStamps) {
  const tp::safety::StampPolicy p{0.5, 1.0};
  EXPECT_EQ(tp::safety::judge_stamp(10 * kS, 10 * kS, p), Reject::None);
  EXPECT_EQ(tp::safety::judge_stamp(10 * kS, 10 * kS + kS / 2, p), Reject::None);
  EXPECT_EQ(tp::safety::judge_stamp(10 * kS, 10 * kS + kS / 2 + 1, p), Reject::Future);
  EXPECT_EQ(tp::safety::judge_stamp(10 * kS, 10 * kS + 86400 * kS, p), Reject::Future);
  EXPECT_EQ(tp::safety::judge_stamp(10 * kS, 9 * kS, p), Reject::None);
  EXPECT_EQ(tp::safety::judge_stamp(10 * kS, 9 * kS - 1, p), Reject::Stale);
}

TEST(InputCheck, GateCountsPerTopicAndReasonAndNamesTheTopic) {
  InputMonitor m;
  InputGate g(m, "tp1");
  const tp::safety::StampPolicy p{0.5, 1.0};
  EXPECT_TRUE(g.check("tp/nav/pose_fix", "tp1", 5 * kS, 5 * kS, p));
  EXPECT_FALSE(g.check("tp/nav/pose_fix", "tp2", 5 * kS, 5 * kS, p));
  EXPECT_FALSE(g.check("tp/nav/pose_fix", "tp1", 5 * kS + 86400 * kS, 5 * kS, p));
  EXPECT_FALSE(g.check("tp/nav/pose_fix", "tp1", 5 * kS + 86400 * kS, 5 * kS, p));
  EXPECT_FALSE(g.reject("tp/motor_io/yaw_rate", Reject::NonFinite, 5 * kS, "non-finite rate"));
  EXPECT_EQ(m.accepted_count("tp/nav/pose_fix"), 1u);
  EXPECT_EQ(m.rejected_count("tp/nav/pose_fix", Reject::Foreign), 1u);
  EXPECT_EQ(m.rejected_count("tp/nav/pose_fix", Reject::Future), 2u);
  EXPECT_EQ(m.rejected_count("tp/motor_io/yaw_rate", Reject::NonFinite), 1u);
  EXPECT_EQ(m.rejected_total(), 4u);
  EXPECT_EQ(m.foreign_total(), 1u);
  const auto line = m.recent(5 * kS);
  ASSERT_TRUE(line);
  EXPECT_NE(line->find("tp/motor_io/yaw_rate"), std::string::npos) << *line;
  EXPECT_NE(line->find("1 so far"), std::string::npos) << *line;
  EXPECT_FALSE(m.recent(8 * kS, 2.0)) << "a rejection 3 s ago is no longer news";
  g.check("tp/nav/pose_fix", "tp1", 9 * kS + 86400 * kS, 9 * kS, p);
  EXPECT_NE(m.recent(9 * kS)->find("86400.000 s in the future (3 so far)"), std::string::npos)
      << *m.recent(9 * kS);
  // Another vehicle's samples are counted but are no Health warning.
  EXPECT_FALSE(g.check("tp/nav/pose_fix", "tp2", 20 * kS, 20 * kS, p));
  EXPECT_EQ(m.foreign_total(), 2u);
  EXPECT_FALSE(m.recent(20 * kS));
}

TEST(InputCheck, AllFinite) {
  EXPECT_TRUE(tp::safety::all_finite({0.0, -1e308, 1e308}));
  EXPECT_FALSE(tp::safety::all_finite({0.0, std::nan("")}));
  EXPECT_FALSE(tp::safety::all_finite({INFINITY}));
  EXPECT_FALSE(tp::safety::all_finite({-INFINITY, 1.0}));
}

}  // namespace
