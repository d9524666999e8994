// CSV mission files (guidance/mission.hpp): header, comments, defaults, line-numbered errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "guidance/mission.hpp"

namespace tp::guidance {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_mission_csv(text, "m.csv", "m");
  } catch (const MissionError& e) {
    return e.what();
  }
  return "";
}

TEST(MissionCsv, HeaderCommentsAndSpeeds) {
  const Mission m = parse_mission_csv(
      "# lane change\n"
      "x_m, y_m, speed_m_s\n"
      "\n"
      "0.7,1.35,0.1   # start\n"
      "2.0,1.35,0.1\r\n"
      "  4.5 , 2.35 , 0.05\n",
      "m.csv", "lc");
  EXPECT_EQ(m.id, "lc");
  ASSERT_EQ(m.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(m.waypoints[2].x_m, 4.5);
  EXPECT_DOUBLE_EQ(m.waypoints[2].y_m, 2.35);
  EXPECT_DOUBLE_EQ(m.waypoints[2].speed_m_s, 0.05);
  EXPECT_DOUBLE_EQ(m.los_k, Mission{}.los_k);
}

TEST(MissionCsv, NoHeaderNoSpeedColumnGivesTheDefaultSpeed) {
  const Mission m = parse_mission_csv("1,1\n2,1\n3,2\n", "m.csv", "m");
  ASSERT_EQ(m.waypoints.size(), 3u);
  for (const auto& w : m.waypoints) EXPECT_DOUBLE_EQ(w.speed_m_s, kCsvDefaultSpeed_m_s);
  const Mission h = parse_mission_csv("x,y\n1,1\n2,1\n", "m.csv", "m", true, 0.05);
  EXPECT_DOUBLE_EQ(h.waypoints[1].speed_m_s, 0.05);
}

TEST(MissionCsv, BadRowsNameTheLine) {
  EXPECT_NE(error_of("x_m,y_m\n1,1\n2,abc\n").find("m.csv:3: y_m 'abc' is not a number"),
            std::string::npos)
      << error_of("x_m,y_m\n1,1\n2,abc\n");
  EXPECT_NE(error_of("1,1,0.1\n# c\n2,1\n").find("m.csv:3:"), std::string::npos)
      << error_of("1,1,0.1\n# c\n2,1\n");
  EXPECT_NE(error_of("x,y\n1,1,0.1\n").find("m.csv:2:"), std::string::npos);
  EXPECT_NE(error_of("1\n").find("m.csv:1:"), std::string::npos);
  EXPECT_NE(error_of("1,2,3,4\n").find("m.csv:1:"), std::string::npos);
  EXPECT_NE(error_of("x,z\n1,1\n").find("m.csv:1: header column 2 is 'z'"), std::string::npos)
      << error_of("x,z\n1,1\n");
  EXPECT_NE(error_of("1,1\n2,\n").find("m.csv:2:"), std::string::npos) << error_of("1,1\n2,\n");
  // A header after data is a bad row, not a header.
  EXPECT_NE(error_of("1,1\nx,y\n").find("m.csv:2: x_m 'x' is not a number"), std::string::npos)
      << error_of("1,1\nx,y\n");
  // The file parses but cannot be flown: validate_mission's reason, with the way point.
  EXPECT_NE(error_of("1,1\n1,1\n").find("waypoint 1"), std::string::npos) << error_of("1,1\n1,1\n");
  EXPECT_NE(error_of("# nothing\n").find("at least two"), std::string::npos);
}

TEST(MissionCsv, UncheckedKeepsNanForTheFeasibilityReport) {
  const Mission m = parse_mission_csv("1,1,0.1\n2,nan,0.1\n", "m.csv", "m", false);
  ASSERT_EQ(m.waypoints.size(), 2u);
  EXPECT_TRUE(std::isnan(m.waypoints[1].y_m));
  EXPECT_NE(error_of("1,1,0.1\n2,nan,0.1\n").find("not a finite number"), std::string::npos);
}

TEST(MissionCsv, LoadMissionFileDispatchesOnTheExtension) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/my lane-change.CSV";
  {
    std::ofstream f(path);
    f << "x_m,y_m,speed_m_s\n0.7,1.35,0.1\n2.0,1.35,0.1\n4.5,2.35,0.1\n";
  }
  const Mission m = load_mission_file(path);
  EXPECT_EQ(m.id, "my_lane-change");
  EXPECT_EQ(m.waypoints.size(), 3u);
  // The same mission through YAML round-trips to the same way points.
  const Mission y = parse_mission_yaml(to_yaml(m), "rt");
  EXPECT_EQ(y.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(y.waypoints[2].y_m, 2.35);
  std::remove(path.c_str());
  const std::string bad = dir + "/bad.csv";
  {
    std::ofstream f(bad);
    f << "1,1\n2,1\n3;4\n";
  }
  try {
    read_mission_file(bad);
    FAIL() << "no error";
  } catch (const MissionError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":3:"), std::string::npos) << e.what();
  }
  std::remove(bad.c_str());
}

TEST(MissionCsv, TenThousandRowsParseAndOneMoreIsRefusedWithTheCount) {
  auto rows = [](int n) {
    std::string t = "x_m,y_m,speed_m_s\n";
    for (int i = 0; i < n; ++i) t += std::to_string(0.5 + 1e-4 * i) + ",1.0,0.1\n";
    return t;
  };
  EXPECT_EQ(parse_mission_csv(rows(10000), "m.csv", "m").waypoints.size(), 10000u);
  // Line 10002 is the 10,001st row (line 1 is the header); comments are not counted.
  const std::string e = error_of(rows(10001) + "# end\n");
  EXPECT_NE(e.find("m.csv:10002: 10001 way points, more than the limit of 10000"),
            std::string::npos)
      << e;
  const std::string e2 = error_of(rows(12000));
  EXPECT_NE(e2.find("12000 way points, more than the limit of 10000"), std::string::npos) << e2;
}

TEST(MissionCsv, LimitsApplyToCsvAsToYaml) {
  // The file parses and has the form, but way point 1 is outside the bed.
  const Mission m = parse_mission_csv("1,1\n1e308,1\n", "m.csv", "m");
  try {
    validate_mission(m, MissionLimits{});
    FAIL() << "accepted";
  } catch (const MissionError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1: (1e+308, 1) m is outside the operating"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tp::guidance
