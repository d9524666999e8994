// Pre-upload mission checks (guidance/feasibility.hpp): the shipped missions pass, crafted bad
// ones are flagged at the right way point with the right check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>

#include "guidance/feasibility.hpp"
#include "guidance/mission.hpp"

namespace tp::guidance {
namespace {

std::string missions_dir() {
  const char* env = std::getenv("TP_SOURCE_DIR");
  return std::string(env ? env : TP_SOURCE_DIR_DEFAULT) + "/deploy/missions";
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

FeasibilityParams bed_params() {
  FeasibilityParams p;  // the Table 1 vehicle on the default soil, the 6.0 m x 3.7 m soil bin
  EXPECT_DOUBLE_EQ(p.limits.region.x_max_m, 6.0);
  EXPECT_DOUBLE_EQ(p.limits.region.y_max_m, 3.7);
  return p;
}

Mission straight(std::vector<Waypoint> w, double k = 1.0) {
  Mission m;
  m.id = "crafted";
  m.los_k = k;
  m.vehicle_length_m = 0.9;
  m.waypoints = std::move(w);
  return m;
}

bool has(const FeasibilityReport& r, int wp, Severity s, const std::string& check) {
  for (const auto& f : r.at(wp)) {
    if (f.severity == s && f.check == check) return true;
  }
  return false;
}

std::string dump(const FeasibilityReport& r) {
  std::string s;
  for (const auto& f : r.findings) s += "  " + to_string(f) + "\n";
  return s;
}

TEST(Feasibility, TurnCapabilityOfTheTable1VehicleOnTheDefaultSoil) {
  const FeasibilityParams p;
  const TurnCapability c = turn_capability(p);
  ASSERT_TRUE(c.can_move);
  ASSERT_TRUE(c.can_turn);
  // M_r = mu_t W l_c / 4 = 0.3 * 167 * 9.81 * 0.8 / 4 (deploy/config/vehicle.yaml: ~98 N m).
  EXPECT_NEAR(c.turning_moment_n_m, 0.3 * 167 * 9.81 * 0.8 / 4, 1e-9);
  EXPECT_NEAR(c.outer_force_n, 172.0 + c.turning_moment_n_m / 0.55, 1e-9);
  // The soil was chosen for zero net force at 3 % slip (Fig. 11).
  EXPECT_NEAR(c.straight_slip, 0.03, 0.002);
  EXPECT_NEAR(c.max_speed_m_s, 0.05 * 10 * (1 - c.straight_slip), 1e-9);
  EXPECT_GT(c.outer_slip, c.straight_slip);
  EXPECT_LT(c.outer_slip, 0.9);
  // Yaw-rate headroom shrinks with speed and is gone at the top speed.
  EXPECT_GT(max_yaw_rate_rad_s(0.05, p), max_yaw_rate_rad_s(0.3, p));
  EXPECT_LE(max_yaw_rate_rad_s(c.max_speed_m_s, p), 0.0);
  std::cout << "M_r " << c.turning_moment_n_m << " N m, F_o " << c.outer_force_n << " N (limit "
            << c.track_force_limit_n << " N), i_o " << c.outer_slip << ", i_0 " << c.straight_slip
            << ", v_max " << c.max_speed_m_s << " m/s, psidot_max(0.1) "
            << max_yaw_rate_rad_s(0.1, p) << " rad/s, (0.3) " << max_yaw_rate_rad_s(0.3, p)
            << " rad/s\n";
}

TEST(Feasibility, ShippedMissionsAreFeasible) {
  const FeasibilityParams p = bed_params();
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(missions_dir())) {
    const std::string path = e.path().string();
    if (e.path().extension() != ".yaml" && e.path().extension() != ".csv") continue;
    const std::string text = slurp(path);
    // open_loop_*.yaml are sprocket-speed schedules (a `points:` list) for the open-loop tools,
    // not way-point missions.
    if (text.find("\npoints:") != std::string::npos && text.find("waypoints:") == std::string::npos)
      continue;
    const Mission m = load_mission_file(path);
    const auto r = check_feasibility(m, p);
    std::cout << e.path().filename().string() << ": " << r.errors() << " error(s), " << r.warnings()
              << " warning(s)\n"
              << dump(r);
    EXPECT_TRUE(r.feasible()) << path << "\n" << dump(r);
    ++checked;
  }
  EXPECT_GE(checked, 6);  // the paper's six manoeuvres at least
}

TEST(Feasibility, ShippedMissionWarningsAreTheExpectedOnes) {
  const FeasibilityParams p = bed_params();
  // Eq. 11 cuts the 1 m circle by R (1 - cos(K L / R)) = 0.38 m: a warning, not an error.
  const auto paper =
      check_feasibility(load_mission_file(missions_dir() + "/circle_r1_0p1_paper.yaml"), p);
  bool law = false;
  for (const auto& f : paper.findings) law = law || f.check == "law";
  EXPECT_TRUE(law) << dump(paper);
  const auto tangent =
      check_feasibility(load_mission_file(missions_dir() + "/circle_r1_0p1.yaml"), p);
  for (const auto& f : tangent.findings) EXPECT_NE(f.check, "law") << to_string(f);
  // Fig. 14: the middle leg (0.8 m) is shorter than K L = 0.9 m between two 38.7 deg turns.
  const auto dlc =
      check_feasibility(load_mission_file(missions_dir() + "/double_lane_change_0p1.yaml"), p);
  EXPECT_TRUE(has(dlc, 3, Severity::Warning, "settle")) << dump(dlc);
}

TEST(Feasibility, HairpinAtHighSpeedIsAnErrorAtItsWayPoint) {
  const double a = 170.0 * M_PI / 180.0;
  auto hairpin = [&](double v) {
    return straight({{1, 1, v}, {3, 1, v}, {3 + 1.5 * std::cos(a), 1 + 1.5 * std::sin(a), v}});
  };
  const FeasibilityParams p = bed_params();
  const auto fast = check_feasibility(hairpin(0.3), p);
  EXPECT_FALSE(fast.feasible());
  EXPECT_TRUE(has(fast, 1, Severity::Error, "turn")) << dump(fast);
  EXPECT_EQ(fast.errors(), 1u) << dump(fast);
  // The same corner crawled at 0.05 m/s is within reach (at most a warning).
  const auto slow = check_feasibility(hairpin(0.05), p);
  EXPECT_TRUE(slow.feasible()) << dump(slow);
}

TEST(Feasibility, SegmentShorterThanTheLosDistanceWarnsAtTheNextTurn) {
  // Zig-zag: 45 deg left at way point 1, 0.4 m on, 45 deg right at way point 2; K L = 1.35 m.
  const double s = 0.4 / std::sqrt(2.0);
  const Mission m = straight({{1, 1, 0.1}, {2, 1, 0.1}, {2 + s, 1 + s, 0.1}, {4, 1 + s, 0.1}}, 1.5);
  const auto r = check_feasibility(m, bed_params());
  EXPECT_TRUE(r.feasible()) << dump(r);
  EXPECT_TRUE(has(r, 2, Severity::Warning, "settle")) << dump(r);
  EXPECT_FALSE(has(r, 1, Severity::Warning, "settle")) << dump(r);
  // With a long middle leg the same turns settle.
  const Mission ok = straight({{1, 1, 0.1}, {2, 1, 0.1}, {3, 2, 0.1}, {5, 2, 0.1}}, 1.0);
  for (const auto& f : check_feasibility(ok, bed_params()).findings)
    EXPECT_NE(f.check, "settle") << to_string(f);
}

TEST(Feasibility, NanIsFlaggedAtItsWayPointAndTheRestIsStillChecked) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Mission m = straight({{1, 1, 0.1}, {2, 1, 0.1}, {3, nan, 0.1}, {4, 1, 0.9}});
  const auto r = check_feasibility(m, bed_params());
  EXPECT_TRUE(has(r, 2, Severity::Error, "geometry")) << dump(r);
  EXPECT_TRUE(has(r, 3, Severity::Error, "speed")) << dump(r);
  EXPECT_TRUE(r.at(0).empty()) << dump(r);
}

TEST(Feasibility, SpeedAboveTheVehiclesLimitIsAnError) {
  const FeasibilityParams p = bed_params();
  const auto r = check_feasibility(straight({{1, 1, 0.1}, {3, 1, 0.6}, {5, 1, 0.1}}), p);
  EXPECT_TRUE(has(r, 1, Severity::Error, "speed")) << dump(r);
  EXPECT_EQ(r.errors(), 1u) << dump(r);
  // An operator cap below the tracks' limit applies too.
  FeasibilityParams capped = p;
  capped.limits.max_speed_m_s = 0.08;
  const auto c = check_feasibility(straight({{1, 1, 0.1}, {3, 1, 0.05}}), capped);
  EXPECT_TRUE(has(c, 0, Severity::Error, "speed")) << dump(c);
  EXPECT_FALSE(has(c, 1, Severity::Error, "speed")) << dump(c);
  // Zero before the end, negative anywhere.
  const auto z = check_feasibility(straight({{1, 1, 0.1}, {2, 1, 0.0}, {3, 1, -0.1}}), p);
  EXPECT_TRUE(has(z, 1, Severity::Error, "speed")) << dump(z);
  EXPECT_TRUE(has(z, 2, Severity::Error, "speed")) << dump(z);
}

TEST(Feasibility, GeometryAndBed) {
  const FeasibilityParams p = bed_params();
  const auto one = check_feasibility(straight({{1, 1, 0.1}}), p);
  EXPECT_TRUE(has(one, -1, Severity::Error, "geometry")) << dump(one);
  const auto rep =
      check_feasibility(straight({{1, 1, 0.1}, {2, 1, 0.1}, {2, 1, 0.1}, {3, 1, 0}}), p);
  EXPECT_TRUE(has(rep, 2, Severity::Error, "geometry")) << dump(rep);
  const auto back = check_feasibility(straight({{1, 1, 0.1}, {3, 1, 0.1}, {2, 1, 0.1}}), p);
  EXPECT_TRUE(has(back, 1, Severity::Error, "turn")) << dump(back);
  const auto out = check_feasibility(straight({{1, 1, 0.1}, {6.5, 1, 0.1}}), p);
  EXPECT_TRUE(has(out, 1, Severity::Error, "region")) << dump(out);
  const auto edge = check_feasibility(straight({{1, 1, 0.1}, {5.8, 1, 0.1}}), p);
  EXPECT_TRUE(has(edge, 1, Severity::Warning, "region")) << dump(edge);
  EXPECT_TRUE(edge.feasible());
  // A larger operating region takes the same point.
  FeasibilityParams big = p;
  big.limits.region.x_max_m = 20;
  big.limits.region.y_max_m = 20;
  EXPECT_TRUE(check_feasibility(straight({{1, 1, 0.1}, {6.5, 1, 0.1}}), big).findings.empty())
      << dump(check_feasibility(straight({{1, 1, 0.1}, {6.5, 1, 0.1}}), big));
  // K*L and other mission-level faults are validate_mission's, with the same check names.
  Mission bad_k = straight({{1, 1, 0.1}, {2, 1, 0.1}});
  bad_k.los_k = 0;
  EXPECT_TRUE(has(check_feasibility(bad_k, p), -1, Severity::Error, "los"));
}

// Every problem validate_mission(m, effective_limits(p)) refuses is an error of the report, and
// a mission without errors passes it: the station's verdict is guidance's acceptance.
bool agrees(const Mission& m, const FeasibilityParams& p) {
  bool accepted = true;
  try {
    validate_mission(m, effective_limits(p));
  } catch (const MissionError&) {
    accepted = false;
  }
  return accepted == check_feasibility(m, p).feasible();
}

TEST(FeasibilityLimits, AbsurdLookaheadIsAnErrorNotFeasible) {
  const FeasibilityParams p = bed_params();
  Mission m = straight({{1, 1, 0.1}, {3, 1, 0.1}});
  m.los_k = 1e-300;
  m.vehicle_length_m = 1e-300;  // K*L = 0 in double: was "feasible"
  const auto r = check_feasibility(m, p);
  EXPECT_FALSE(r.feasible()) << dump(r);
  EXPECT_TRUE(has(r, -1, Severity::Error, "los")) << dump(r);
  EXPECT_TRUE(agrees(m, p));
  m.los_k = 0.05;
  m.vehicle_length_m = 0.9;  // 0.045 m, under the 0.05 m floor
  EXPECT_TRUE(has(check_feasibility(m, p), -1, Severity::Error, "los"));
  m.los_k = 1e6;  // K*L = 9e5 m: the LOS correction vanishes
  EXPECT_TRUE(has(check_feasibility(m, p), -1, Severity::Error, "los"));
  m.los_k = 1.0;
  EXPECT_TRUE(check_feasibility(m, p).feasible());
}

TEST(FeasibilityLimits, WayPointFarOutsideTheRegionIsAnErrorAtItsWayPoint) {
  const FeasibilityParams p = bed_params();
  const Mission m = straight({{1, 1, 0.1}, {1e308, 1, 0.1}, {3, 2, 0.1}});
  const auto r = check_feasibility(m, p);
  EXPECT_FALSE(r.feasible()) << dump(r);
  EXPECT_TRUE(has(r, 1, Severity::Error, "region")) << dump(r);
  // Nothing computed from 1e308 leaks out as inf/nan findings at the neighbours.
  for (const auto& f : r.findings) {
    EXPECT_EQ(f.reason.find("nan"), std::string::npos) << to_string(f);
    EXPECT_EQ(f.reason.find("inf"), std::string::npos) << to_string(f);
  }
  EXPECT_TRUE(agrees(m, p));
  Mission start_out = straight({{1, 1, 0.1}, {3, 1, 0.1}});
  start_out.start = Pose2{-2, 1, 0};
  EXPECT_TRUE(has(check_feasibility(start_out, p), -1, Severity::Error, "region"));
  EXPECT_TRUE(agrees(start_out, p));
}

TEST(FeasibilityLimits, SpeedTimeoutAndContinuePolicy) {
  FeasibilityParams p = bed_params();
  // Above the tracks' top speed (0.485 m/s) but under the 0.5 m/s cap: the model's error, and
  // effective_limits makes validate_mission refuse it as well.
  const Mission fast = straight({{1, 1, 0.1}, {3, 1, 0.49}, {5, 1, 0.1}});
  EXPECT_TRUE(has(check_feasibility(fast, p), 1, Severity::Error, "speed"));
  EXPECT_LT(effective_limits(p).max_speed_m_s, 0.49);
  EXPECT_TRUE(agrees(fast, p));
  Mission m = straight({{1, 1, 0.1}, {3, 1, 0.1}});
  for (double t : {0.1, 61.0, 1e300}) {
    m.link_loss_timeout_s = t;
    EXPECT_TRUE(has(check_feasibility(m, p), -1, Severity::Error, "link_loss")) << t;
    EXPECT_TRUE(agrees(m, p)) << t;
  }
  m.link_loss_timeout_s = 5;
  m.link_loss = LinkLossPolicy::Continue;
  EXPECT_TRUE(has(check_feasibility(m, p), -1, Severity::Error, "link_loss"));
  EXPECT_TRUE(agrees(m, p));
  p.limits.allow_link_loss_continue = true;
  EXPECT_TRUE(check_feasibility(m, p).feasible()) << dump(check_feasibility(m, p));
  EXPECT_TRUE(agrees(m, p));
}

TEST(FeasibilityLimits, TooManyWayPointsIsOneError) {
  FeasibilityParams p = bed_params();
  p.limits.max_waypoints = 50;
  std::vector<Waypoint> w;
  for (int i = 0; i < 51; ++i) w.push_back({1 + 0.08 * i, 1, 0.1});
  const auto r = check_feasibility(straight(w), p);
  EXPECT_EQ(r.errors(), 1u) << dump(r);
  EXPECT_TRUE(has(r, -1, Severity::Error, "geometry")) << dump(r);
  w.pop_back();
  EXPECT_TRUE(check_feasibility(straight(w), p).feasible());
}

TEST(Feasibility, SoilTooStiffSidewaysCannotTurn) {
  FeasibilityParams p = bed_params();
  p.soil.lateral_resistance_coeff = 1.0;  // M_r = 328 N m: F_o = 768 N > one track's 464 N
  EXPECT_FALSE(turn_capability(p).can_turn);
  const auto r = check_feasibility(straight({{1, 1, 0.1}, {2, 1, 0.1}, {3, 2, 0.1}}), p);
  EXPECT_TRUE(has(r, 1, Severity::Error, "traction")) << dump(r);
  // A straight run is still possible.
  EXPECT_TRUE(check_feasibility(straight({{1, 1, 0.1}, {3, 1, 0.1}}), p).feasible());
}

TEST(Feasibility, SharperCornerOvershootsMore) {
  const FeasibilityParams p = bed_params();
  auto warned = [&](double deg_turn, double v) {
    const double a = deg_turn * M_PI / 180;
    const auto r = check_feasibility(
        straight({{1, 1, v}, {3, 1, v}, {3 + 2 * std::cos(a), 1 + 2 * std::sin(a), v}}), p);
    return r.findings.size();
  };
  EXPECT_EQ(warned(20, 0.1), 0u);  // a gentle corner at the paper's speed
  EXPECT_GE(warned(90, 0.3), 1u);
}

}  // namespace
}  // namespace tp::guidance
