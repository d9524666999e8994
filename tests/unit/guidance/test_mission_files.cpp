// The paper's manoeuvres in deploy/missions: they load, fit the soil bin, start where they say,
// match the arc helper, and a kinematic vehicle flies each of them to the end.
#include <gtest/gtest.h>

#include <dirent.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "mission_files.hpp"

namespace tg = tp::guidance;
namespace tt = tp::guidance::test;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

struct Expected {
  const char* name;
  tg::Law law;
  double los_k;  // Table 2 (simulation, 1.5) or Table 3 (experiment, 1)
  double speed_m_s;
};

const std::vector<Expected> kMissions = {
    {"lane_change_0p05", tg::Law::TangentLos, 1.5, 0.05},
    {"turn_lane_change_0p1", tg::Law::TangentLos, 1.5, 0.1},
    {"lane_change_0p1", tg::Law::TangentLos, 1.0, 0.1},
    {"double_lane_change_0p1", tg::Law::TangentLos, 1.0, 0.1},
    {"circle_r1_0p1", tg::Law::TangentLos, 1.0, 0.1},
    {"circle_r1_0p1_paper", tg::Law::PaperLos, 1.0, 0.1},
};

// The soil bin is 6.0 m x 3.7 m; paths keep 0.5 m from its edges.
constexpr double kBedX_m = 6.0, kBedY_m = 3.7, kMargin_m = 0.5;

void expect_same_points(const std::vector<tg::Waypoint>& file, std::size_t first,
                        const std::vector<tg::Waypoint>& arc) {
  ASSERT_GE(file.size(), first + arc.size());
  for (std::size_t i = 0; i < arc.size(); ++i) {
    EXPECT_NEAR(file[first + i].x_m, arc[i].x_m, 1e-4) << "way point " << first + i;
    EXPECT_NEAR(file[first + i].y_m, arc[i].y_m, 1e-4) << "way point " << first + i;
  }
}
}  // namespace

TEST(MissionFiles, EachPaperManoeuvreLoadsAndFitsTheBed) {
  for (const auto& e : kMissions) {
    SCOPED_TRACE(e.name);
    const tg::Mission m = tt::load(e.name);
    EXPECT_EQ(m.id, e.name);
    EXPECT_EQ(m.law, e.law);
    EXPECT_DOUBLE_EQ(m.los_k, e.los_k);
    EXPECT_DOUBLE_EQ(m.vehicle_length_m, 0.9);  // Table 1
    for (const auto& w : m.waypoints) {
      EXPECT_GE(w.x_m, kMargin_m - 1e-9);
      EXPECT_LE(w.x_m, kBedX_m - kMargin_m + 1e-9);
      EXPECT_GE(w.y_m, kMargin_m - 1e-9);
      EXPECT_LE(w.y_m, kBedY_m - kMargin_m + 1e-9);
      EXPECT_DOUBLE_EQ(w.speed_m_s, e.speed_m_s);
    }
    // The start pose is the first way point, facing along the first segment.
    ASSERT_TRUE(m.start.has_value());
    const tg::Path path(m.waypoints);
    EXPECT_NEAR(m.start->x_m, m.waypoints[0].x_m, 1e-9);
    EXPECT_NEAR(m.start->y_m, m.waypoints[0].y_m, 1e-9);
    EXPECT_NEAR(m.start->yaw_rad, path.segment_heading_rad(0), 1e-9);
  }
}

TEST(MissionFiles, EveryMissionFileInTheFolderIsValid) {
  DIR* dir = opendir(tt::missions_dir().c_str());
  ASSERT_NE(dir, nullptr) << tt::missions_dir();
  int checked = 0;
  while (const dirent* ent = readdir(dir)) {
    const std::string name = ent->d_name;
    if (name.size() < 6 || name.substr(name.size() - 5) != ".yaml") {
      continue;
    }
    if (name.rfind("open_loop_", 0) == 0) {
      continue;  // open-loop track-speed schedules, not paths
    }
    EXPECT_NO_THROW(tg::load_mission_file(tt::missions_dir() + "/" + name)) << name;
    ++checked;
  }
  closedir(dir);
  EXPECT_GE(checked, static_cast<int>(kMissions.size()));
}

TEST(MissionFiles, CirclesAreTheArcHelpersTenDegreePoints) {
  const auto arc = tg::arc_waypoints(3.0, 1.85, 1.0, -kPi / 2, 2 * kPi, 10 * kDeg, 0.1);
  ASSERT_EQ(arc.size(), 37u);
  for (const char* name : {"circle_r1_0p1", "circle_r1_0p1_paper"}) {
    SCOPED_TRACE(name);
    const auto m = tt::load(name);
    ASSERT_EQ(m.waypoints.size(), 38u);  // 1.0 m lead-in, then the 360 degrees
    expect_same_points(m.waypoints, 1, arc);
  }
  const auto turn = tg::arc_waypoints(1.8, 1.2, 1.0, kPi, -kPi / 2, 10 * kDeg, 0.1);
  expect_same_points(tt::load("turn_lane_change_0p1").waypoints, 1, turn);
}

TEST(MissionFiles, AKinematicVehicleFliesEachToTheEndOnTheBed) {
  // Measured with dt 0.05 s and default parameters (tangent blend 0.3 m), distance to the
  // polyline: see the bounds below; the paper-law circle is covered in test_kinematic_circle.
  for (const auto& e : kMissions) {
    if (e.law != tg::Law::TangentLos) {
      continue;
    }
    SCOPED_TRACE(e.name);
    const auto m = tt::load(e.name);
    const auto r = tt::fly(m, tg::GuidanceParams{}, 0.05, [](double, double, const auto&) {});
    std::cout << e.name << ": max path error " << r.max_path_error_m << " m, " << r.time_s
              << " s\n";
    EXPECT_TRUE(r.completed);
    EXPECT_LT(r.max_path_error_m, 0.03);
    EXPECT_GE(r.min_x_m, kMargin_m - 0.05);
    EXPECT_LE(r.max_x_m, kBedX_m - kMargin_m + 0.05);
    EXPECT_GE(r.min_y_m, kMargin_m - 0.05);
    EXPECT_LE(r.max_y_m, kBedY_m - kMargin_m + 0.05);
  }
}
