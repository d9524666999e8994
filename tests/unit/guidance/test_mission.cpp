// Mission format, validation and the arc helper (tp::guidance, mission.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "guidance/mission.hpp"
#include "params/params.hpp"

namespace tg = tp::guidance;

namespace {

constexpr double kPi = 3.14159265358979323846;

tg::Mission good() {
  tg::Mission m;
  m.id = "m1";
  m.waypoints = {{0.5, 1.0, 0.1}, {2.5, 1.0, 0.1}, {3.5, 2.0, 0.0}};
  return m;
}

// Runs validate_mission and returns the reason, or "" if it passed.
std::string reason(const tg::Mission& m) {
  try {
    tg::validate_mission(m);
  } catch (const tg::MissionError& e) {
    return e.what();
  }
  return "";
}

std::string parse_reason(const std::string& yaml) {
  try {
    tg::parse_mission_yaml(yaml, "test.yaml");
  } catch (const tg::MissionError& e) {
    return e.what();
  }
  return "";
}

const char* kGoodYaml = R"(
id: lane_change_0p1
description: "a lane change"
law: paper_los
los_k: 1.5
vehicle_length_m: 0.9
accept_radius_m: 0.1
link_loss: {policy: continue, timeout_s: 7.5}
start: {x_m: 0.5, y_m: 1.0, yaw_rad: 0.25}
tolerance: {cross_track_m: 0.05, nav_error_m: 0.08}
waypoints:
  - [0.5, 1.0, 0.1]
  - [2.0, 1.0, 0.1]
  - [4.0, 2.0, 0.05]
)";

::testing::AssertionResult has(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

}  // namespace

TEST(MissionValidate, AcceptsAGoodMissionWithZeroFinalSpeed) {
  EXPECT_EQ(reason(good()), "");
}

TEST(MissionValidate, RejectsFewerThanTwoWaypoints) {
  auto m = good();
  m.waypoints.resize(1);
  EXPECT_TRUE(has(reason(m), "needs at least two way points, has 1"));
  m.waypoints.clear();
  EXPECT_TRUE(has(reason(m), "has 0"));
}

TEST(MissionValidate, RejectsNonFiniteValuesNamingTheWaypoint) {
  auto m = good();
  m.waypoints[1].y_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(reason(m), "waypoint 1: not a finite number"));
  m = good();
  m.waypoints[2].speed_m_s = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(has(reason(m), "waypoint 2: not a finite number"));
}

TEST(MissionValidate, RejectsZeroLengthSegment) {
  auto m = good();
  m.waypoints[2] = {2.5, 1.0, 0.1};
  EXPECT_TRUE(has(reason(m), "waypoint 2: zero-length segment from waypoint 1"));
}

TEST(MissionValidate, RejectsNegativeSpeed) {
  auto m = good();
  m.waypoints[0].speed_m_s = -0.1;
  EXPECT_TRUE(has(reason(m), "waypoint 0: negative speed_m_s -0.1"));
}

TEST(MissionValidate, RejectsZeroSpeedBeforeTheLastWaypoint) {
  auto m = good();
  m.waypoints[1].speed_m_s = 0.0;
  EXPECT_TRUE(has(reason(m), "waypoint 1: zero speed_m_s before the last way point"));
}

TEST(MissionValidate, RejectsNonPositiveLookahead) {
  auto m = good();
  m.los_k = 0.0;
  EXPECT_TRUE(has(reason(m), "LOS distance K*L = 0 * 0.9 must be positive"));
  m = good();
  m.vehicle_length_m = -0.9;
  EXPECT_TRUE(has(reason(m), "K*L"));
  m.los_k = -1.0;  // the product is positive, the factors are not
  EXPECT_TRUE(has(reason(m), "K*L"));
  m = good();
  m.los_k = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(reason(m), "K*L"));
}

TEST(MissionValidate, RejectsBadIds) {
  auto m = good();
  m.id = "";
  EXPECT_TRUE(has(reason(m), "id is empty"));
  m.id = std::string(64, 'a');
  EXPECT_TRUE(has(reason(m), "is 64 characters, more than 63"));
  m.id = std::string(63, 'a');
  EXPECT_EQ(reason(m), "");
  m.id = "lane change";
  EXPECT_TRUE(has(reason(m), "blank or non-printable"));
}

TEST(MissionValidate, RejectsBadAcceptRadiusTimeoutAndStart) {
  auto m = good();
  m.accept_radius_m = -0.01;
  EXPECT_TRUE(has(reason(m), "accept_radius_m -0.01"));
  m = good();
  m.link_loss_timeout_s = 0;
  EXPECT_TRUE(has(reason(m), "link_loss timeout_s 0"));
  m = good();
  m.start = tg::Pose2{0, std::numeric_limits<double>::quiet_NaN(), 0};
  EXPECT_TRUE(has(reason(m), "start pose is not finite"));
}

TEST(MissionYaml, ParsesEveryKey) {
  const auto m = tg::parse_mission_yaml(kGoodYaml, "test.yaml");
  EXPECT_EQ(m.id, "lane_change_0p1");
  EXPECT_EQ(m.description, "a lane change");
  EXPECT_EQ(m.law, tg::Law::PaperLos);
  EXPECT_DOUBLE_EQ(m.los_k, 1.5);
  EXPECT_DOUBLE_EQ(m.vehicle_length_m, 0.9);
  EXPECT_DOUBLE_EQ(m.lookahead_m(), 1.35);
  EXPECT_DOUBLE_EQ(m.accept_radius_m, 0.1);
  EXPECT_EQ(m.link_loss, tg::LinkLossPolicy::Continue);
  EXPECT_DOUBLE_EQ(m.link_loss_timeout_s, 7.5);
  ASSERT_TRUE(m.start.has_value());
  EXPECT_DOUBLE_EQ(m.start->yaw_rad, 0.25);
  EXPECT_EQ(m.tolerance.cross_track_m.value_or(-1), 0.05);
  EXPECT_EQ(m.tolerance.nav_error_m.value_or(-1), 0.08);
  ASSERT_EQ(m.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(m.waypoints[2].x_m, 4.0);
  EXPECT_DOUBLE_EQ(m.waypoints[2].y_m, 2.0);
  EXPECT_DOUBLE_EQ(m.waypoints[2].speed_m_s, 0.05);
}

TEST(MissionYaml, DefaultsForOptionalKeys) {
  const auto m = tg::parse_mission_yaml(
      "id: a\nlos_k: 1\nvehicle_length_m: 0.9\nwaypoints: [[0, 0, 0.1], [1, 0, 0.1]]\n", "x");
  EXPECT_EQ(m.law, tg::Law::TangentLos);
  EXPECT_DOUBLE_EQ(m.accept_radius_m, 0.05);
  EXPECT_EQ(m.link_loss, tg::LinkLossPolicy::Stop);
  EXPECT_DOUBLE_EQ(m.link_loss_timeout_s, 5.0);
  EXPECT_FALSE(m.start.has_value());
  EXPECT_FALSE(m.tolerance.cross_track_m || m.tolerance.nav_error_m) << "the station's limits";
}

TEST(MissionYaml, RejectsUnknownKeysAnywhere) {
  std::string y = kGoodYaml;
  EXPECT_TRUE(
      has(parse_reason(y + "speed: 3\n"), "test.yaml:15: unknown key 'speed' in the mission"));
  std::string ll = y;
  ll.replace(ll.find("timeout_s: 7.5"), 14, "timeout: 7.5");
  EXPECT_TRUE(has(parse_reason(ll), "unknown key 'timeout' in link_loss"));
  std::string st = y;
  st.replace(st.find("yaw_rad"), 7, "yaw");
  EXPECT_TRUE(has(parse_reason(st), "unknown key 'yaw' in start"));
}

TEST(MissionYaml, RejectsMalformedEntries) {
  const std::string base = "id: a\nlos_k: 1\nvehicle_length_m: 0.9\n";
  EXPECT_TRUE(has(parse_reason(base), "missing required key 'waypoints'"));
  EXPECT_TRUE(has(parse_reason(base + "waypoints: [[0, 0, 0.1], [1, 0]]\n"),
                  "waypoint 1: expected [x_m, y_m, speed_m_s]"));
  EXPECT_TRUE(has(parse_reason(base + "waypoints: [[0, 0, 0.1], [1, zero, 0.1]]\n"),
                  "waypoint 1 y_m: 'zero' is not a number"));
  EXPECT_TRUE(has(parse_reason(base + "waypoints: [[0, 0, 0.1], [1, .nan, 0.1]]\n"),
                  "waypoint 1: not a finite number"));
  EXPECT_TRUE(has(parse_reason(base + "law: pure_pursuit\nwaypoints: [[0, 0, 1], [1, 0, 1]]\n"),
                  "law 'pure_pursuit' is not paper_los or tangent_los"));
  EXPECT_TRUE(has(parse_reason(base + "link_loss: {policy: drift}\nwaypoints: [[0,0,1],[1,0,1]]\n"),
                  "link_loss.policy 'drift' is not stop or continue"));
  EXPECT_TRUE(has(parse_reason(base + "los_k: 2\nwaypoints: [[0, 0, 1], [1, 0, 1]]\n"),
                  "key 'los_k' repeated"));
  EXPECT_TRUE(
      has(parse_reason(base + "tolerance: {cross_track_m: 0}\nwaypoints: [[0,0,1],[1,0,1]]\n"),
          "tolerance.cross_track_m must be in (0, 100] m"));
  EXPECT_TRUE(has(parse_reason(base + "tolerance: {heading: 1}\nwaypoints: [[0,0,1],[1,0,1]]\n"),
                  "unknown key 'heading' in tolerance"));
  EXPECT_TRUE(has(parse_reason("id: [unclosed\n"), "test.yaml: not valid YAML"));
  EXPECT_TRUE(has(parse_reason("- 1\n- 2\n"), "must be a YAML mapping"));
}

TEST(MissionYaml, ValidationErrorsNameTheSource) {
  EXPECT_TRUE(has(parse_reason("id: a\nlos_k: 1\nvehicle_length_m: 0.9\n"
                               "waypoints: [[0, 0, 0.1], [1, 0, -0.1]]\n"),
                  "test.yaml: mission 'a': waypoint 1: negative speed_m_s"));
}

TEST(MissionYaml, RoundTripsThroughToYaml) {
  const auto m = tg::parse_mission_yaml(kGoodYaml, "test.yaml");
  const auto back = tg::parse_mission_yaml(tg::to_yaml(m), "again");
  EXPECT_EQ(back.id, m.id);
  EXPECT_EQ(back.description, m.description);
  EXPECT_EQ(back.law, m.law);
  EXPECT_EQ(back.link_loss, m.link_loss);
  EXPECT_EQ(back.link_loss_timeout_s, m.link_loss_timeout_s);
  ASSERT_TRUE(back.start.has_value());
  EXPECT_EQ(back.start->yaw_rad, m.start->yaw_rad);
  EXPECT_EQ(back.tolerance.cross_track_m, m.tolerance.cross_track_m);
  EXPECT_EQ(back.tolerance.nav_error_m, m.tolerance.nav_error_m);
  ASSERT_EQ(back.waypoints.size(), m.waypoints.size());
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    EXPECT_EQ(back.waypoints[i].x_m, m.waypoints[i].x_m);
    EXPECT_EQ(back.waypoints[i].speed_m_s, m.waypoints[i].speed_m_s);
  }
}

TEST(MissionYaml, MissingFileIsAMissionError) {
  EXPECT_THROW(tg::load_mission_file("/nonexistent/mission.yaml"), tg::MissionError);
}

TEST(ArcWaypoints, TenDegreeQuarterCircleHasTenPointsOnTheCircle) {
  const auto w = tg::arc_waypoints(3.0, 2.0, 1.0, -kPi / 2, kPi / 2, 10 * kPi / 180, 0.1);
  ASSERT_EQ(w.size(), 10u);  // 9 steps of exactly 10 degrees, both ends
  EXPECT_NEAR(w.front().x_m, 3.0, 1e-12);
  EXPECT_NEAR(w.front().y_m, 1.0, 1e-12);
  EXPECT_NEAR(w.back().x_m, 4.0, 1e-12);
  EXPECT_NEAR(w.back().y_m, 2.0, 1e-12);
  EXPECT_NEAR(w[1].x_m, 3.0 + std::sin(10 * kPi / 180), 1e-12);  // counter-clockwise
  for (const auto& p : w) {
    EXPECT_NEAR(std::hypot(p.x_m - 3.0, p.y_m - 2.0), 1.0, 1e-12);
    EXPECT_EQ(p.speed_m_s, 0.1);
  }
}

TEST(ArcWaypoints, NegativeSweepTurnsClockwiseAndStepIsAnUpperBound) {
  const auto w = tg::arc_waypoints(0, 0, 2.0, 0, -1.0, 0.3, 0.2);
  ASSERT_EQ(w.size(), 5u);  // ceil(1.0 / 0.3) = 4 steps of 0.25 rad
  EXPECT_NEAR(w[1].x_m, 2 * std::cos(-0.25), 1e-12);
  EXPECT_NEAR(w[1].y_m, 2 * std::sin(-0.25), 1e-12);
}

TEST(ArcWaypoints, RejectsDegenerateArcs) {
  EXPECT_THROW(tg::arc_waypoints(0, 0, 0.0, 0, 1, 0.1, 0.1), tg::MissionError);
  EXPECT_THROW(tg::arc_waypoints(0, 0, 1.0, 0, 0, 0.1, 0.1), tg::MissionError);
  EXPECT_THROW(tg::arc_waypoints(0, 0, 1.0, 0, 1, 0.0, 0.1), tg::MissionError);
  EXPECT_THROW(tg::arc_waypoints(0, std::nan(""), 1.0, 0, 1, 0.1, 0.1), tg::MissionError);
}

// --- Mission limits (validate_mission with MissionLimits) -----------------------------------

namespace {

std::string limit_reason(const tg::Mission& m, const tg::MissionLimits& l = {}) {
  try {
    tg::validate_mission(m, l);
  } catch (const tg::MissionError& e) {
    return e.what();
  }
  return "";
}

// A line of n way points inside the bed, 0.1 mm apart (1 m long at 10,000).
std::vector<tg::Waypoint> line(std::size_t n) {
  std::vector<tg::Waypoint> w;
  for (std::size_t i = 0; i < n; ++i) w.push_back({0.5 + 1e-4 * static_cast<double>(i), 1.0, 0.1});
  return w;
}

std::string yaml_with(std::size_t n) {
  std::string y = "id: big\nlos_k: 1\nvehicle_length_m: 0.9\nwaypoints:\n";
  for (const auto& w : line(n)) {
    y += "  - [" + std::to_string(w.x_m) + ", 1.0, 0.1]\n";
  }
  return y;
}

}  // namespace

TEST(MissionLimits, DefaultsAreThePapersBedAndTheIssuesBounds) {
  const tg::MissionLimits l;
  EXPECT_EQ(l.max_waypoints, 10000);
  EXPECT_DOUBLE_EQ(l.region.x_min_m, 0.0);
  EXPECT_DOUBLE_EQ(l.region.x_max_m, 6.0);
  EXPECT_DOUBLE_EQ(l.region.y_max_m, 3.7);
  EXPECT_DOUBLE_EQ(l.min_lookahead_m, 0.05);
  EXPECT_DOUBLE_EQ(l.min_link_loss_timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(l.max_link_loss_timeout_s, 60.0);
  EXPECT_FALSE(l.allow_link_loss_continue);
  EXPECT_NO_THROW(l.validate());
  EXPECT_EQ(limit_reason(good()), "");
}

TEST(MissionLimits, WaypointOutsideTheRegionNamesItAndTheRegion) {
  auto m = good();
  m.waypoints[1].x_m = 1e308;
  const auto r = limit_reason(m);
  EXPECT_TRUE(has(r, "mission 'm1': waypoint 1: (1e+308, 1) m is outside the operating region"))
      << r;
  EXPECT_TRUE(has(r, "[0.00, 6.00] x [0.00, 3.70] m")) << r;
  EXPECT_EQ(reason(m), "");  // the form alone does not know the region
  m = good();
  m.waypoints[2].y_m = -0.01;
  EXPECT_TRUE(has(limit_reason(m), "waypoint 2: (3.5, -0.01) m is outside"));
  m = good();
  m.waypoints[0] = {6.0, 3.7, 0.1};  // the corner itself is inside
  EXPECT_EQ(limit_reason(m), "");
}

TEST(MissionLimits, StartPoseOutsideTheRegion) {
  auto m = good();
  m.start = tg::Pose2{7.0, 1.0, 0.0};
  EXPECT_TRUE(has(limit_reason(m), "start pose (7, 1) m is outside the operating region"));
  m.start = tg::Pose2{0.5, 1.0, 0.0};
  EXPECT_EQ(limit_reason(m), "");
}

TEST(MissionLimits, SpeedAboveTheLimit) {
  auto m = good();
  m.waypoints[1].speed_m_s = 0.6;
  EXPECT_TRUE(has(limit_reason(m), "waypoint 1: speed_m_s 0.6 is above the limit 0.5 m/s"));
  tg::MissionLimits l;
  l.max_speed_m_s = 0.08;
  EXPECT_TRUE(has(limit_reason(good(), l), "waypoint 0: speed_m_s 0.1 is above the limit 0.08"));
}

TEST(MissionLimits, LookaheadFloorAndCeiling) {
  auto m = good();
  m.los_k = 1e-300;
  m.vehicle_length_m = 1e-300;  // the form accepts it: both factors positive
  EXPECT_TRUE(has(limit_reason(m), "K*L")) << limit_reason(m);
  m = good();
  m.los_k = 0.05;  // 0.045 m
  EXPECT_TRUE(has(limit_reason(m), "= 0.045 m is outside [0.05, 10] m")) << limit_reason(m);
  EXPECT_EQ(reason(m), "");
  m.los_k = 100;  // 90 m
  EXPECT_TRUE(has(limit_reason(m), "= 90 m is outside")) << limit_reason(m);
  m.los_k = 1e300;
  m.vehicle_length_m = 1e300;  // the product overflows: not finite, for the form too
  EXPECT_TRUE(has(reason(m), "K*L = 1e+300 * 1e+300 must be positive and finite")) << reason(m);
}

TEST(MissionLimits, LinkLossTimeoutRange) {
  auto m = good();
  for (double t : {0.49, 60.01, 1e300}) {
    m.link_loss_timeout_s = t;
    EXPECT_TRUE(has(limit_reason(m), "link_loss timeout_s")) << t;
    EXPECT_TRUE(has(limit_reason(m), "is outside [0.5, 60] s")) << t << limit_reason(m);
  }
  for (double t : {0.5, 60.0}) {
    m.link_loss_timeout_s = t;
    EXPECT_EQ(limit_reason(m), "") << t;
  }
}

TEST(MissionLimits, ContinuePolicyNeedsTheOperatorsFlag) {
  auto m = good();
  m.link_loss = tg::LinkLossPolicy::Continue;
  EXPECT_TRUE(has(limit_reason(m), "link_loss policy 'continue'"));
  EXPECT_TRUE(has(limit_reason(m), "--allow-link-loss-continue"));
  EXPECT_EQ(reason(m), "");
  tg::MissionLimits l;
  l.allow_link_loss_continue = true;
  EXPECT_EQ(limit_reason(m, l), "");
}

TEST(MissionLimits, WaypointCount) {
  auto m = good();
  m.waypoints = line(10000);
  EXPECT_EQ(limit_reason(m), "");
  m.waypoints = line(10001);
  EXPECT_TRUE(has(limit_reason(m), "has 10001 way points, more than the limit of 10000"))
      << limit_reason(m);
  EXPECT_TRUE(has(reason(m), "has 10001 way points, more than the limit of 10000"));
  tg::MissionLimits l;
  l.max_waypoints = 100;
  m.waypoints = line(101);
  EXPECT_TRUE(has(limit_reason(m, l), "has 101 way points, more than the limit of 100"));
}

TEST(MissionLimits, FirstProblemInWaypointOrderAndAllListed) {
  auto m = good();
  m.waypoints[2].x_m = 9;          // region
  m.waypoints[1].speed_m_s = 0.7;  // speed, earlier
  m.link_loss = tg::LinkLossPolicy::Continue;
  EXPECT_TRUE(has(limit_reason(m), "waypoint 1: speed_m_s 0.7"));
  const auto all = tg::mission_problems(m, tg::MissionLimits{});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].waypoint, 1);
  EXPECT_EQ(all[0].check, "speed");
  EXPECT_EQ(all[1].waypoint, 2);
  EXPECT_EQ(all[1].check, "region");
  EXPECT_EQ(all[2].waypoint, -1);
  EXPECT_EQ(all[2].check, "link_loss");
}

TEST(MissionLimits, DeclaredOnceWithBoundsAndValidated) {
  tp::params::Registry r;
  tg::MissionLimits l;
  l.declare(r);
  for (const char* name :
       {"mission.max_waypoints", "mission.max_speed_m_s", "mission.min_lookahead_m",
        "mission.max_lookahead_m", "mission.min_link_loss_timeout_s",
        "mission.max_link_loss_timeout_s", "mission.allow_link_loss_continue", "region.x_min_m",
        "region.x_max_m", "region.y_min_m", "region.y_max_m"}) {
    EXPECT_TRUE(r.has(name)) << name;
  }
  EXPECT_THROW(r.set("mission.max_waypoints", "10001"), tp::params::ParamError);
  r.set("mission.allow_link_loss_continue", "true");
  EXPECT_TRUE(l.allow_link_loss_continue);
  r.set("region.x_max_m", "20");
  EXPECT_DOUBLE_EQ(l.region.x_max_m, 20.0);
  r.set("mission.min_link_loss_timeout_s", "90");
  EXPECT_THROW(l.validate(), tp::params::ParamError);  // min above max
  // Without a region prefix the caller declares the region itself.
  tp::params::Registry r2;
  tg::MissionLimits l2;
  l2.declare(r2, "guidance.mission.", "");
  EXPECT_TRUE(r2.has("guidance.mission.max_waypoints"));
  EXPECT_FALSE(r2.has("region.x_min_m"));
}

TEST(MissionYamlLimits, TenThousandWaypointsParseAndOneMoreIsRefusedWithTheCount) {
  const auto ok = tg::parse_mission_yaml(yaml_with(10000), "big.yaml");
  EXPECT_EQ(ok.waypoints.size(), 10000u);
  const auto r = parse_reason(yaml_with(10001));
  EXPECT_TRUE(has(r, "10001 way points, more than the limit of 10000")) << r;
}
