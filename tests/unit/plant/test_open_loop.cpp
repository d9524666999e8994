// Open-loop schedules: the file format, interpolation, errors, and the two mission files run on the
// plant (the paper's Fig. 4 straight run and Fig. 5 turn).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "sim/model/open_loop.hpp"
#include "sim/model/plant.hpp"

using tp::sim::OpenLoopSchedule;
using tp::sim::ScheduleError;

namespace {

std::string mission(const std::string& name) {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return std::string(s ? s : ".") + "/deploy/missions/" + name;
}

OpenLoopSchedule parse(const std::string& text) {
  return OpenLoopSchedule::from_yaml(YAML::Load(text), "test");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ScheduleError& e) {
    return e.what();
  }
  return "";
}

// Runs a schedule on the default plant at 1 kHz and returns the final state.
tp::sim::PlantState run(const OpenLoopSchedule& s) {
  tp::sim::Plant p{tp::sim::PlantParams{}};
  const int n = static_cast<int>(std::lround((s.end_time_s() + 2.0) * 1000));
  for (int k = 0; k < n; ++k) {
    const auto c = s.at(k * 1e-3);
    p.set_drive(c.left_rad_s, c.right_rad_s, true);
    p.step(1e-3);
  }
  return p.state();
}

}  // namespace

TEST(OpenLoop, InterpolatesLinearlyAndHoldsOutside) {
  const auto s = parse(R"(
description: "ramp"
points:
  - {t_s: 1.0, left_rad_s: 0.0, right_rad_s: 2.0}
  - {t_s: 3.0, left_rad_s: 2.0, right_rad_s: 0.0}
  - {t_s: 4.0, left_rad_s: 2.0, right_rad_s: 1.0}
)");
  EXPECT_EQ(s.description(), "ramp");
  EXPECT_EQ(s.at(0.0).left_rad_s, 0.0);  // held before the first point
  EXPECT_EQ(s.at(0.0).right_rad_s, 2.0);
  EXPECT_NEAR(s.at(1.5).left_rad_s, 0.5, 1e-12);
  EXPECT_NEAR(s.at(1.5).right_rad_s, 1.5, 1e-12);
  EXPECT_NEAR(s.at(3.5).right_rad_s, 0.5, 1e-12);
  EXPECT_EQ(s.at(3.0).left_rad_s, 2.0);    // exactly on a point
  EXPECT_EQ(s.at(99.0).right_rad_s, 1.0);  // held after the last
  EXPECT_EQ(s.start_time_s(), 1.0);
  EXPECT_EQ(s.end_time_s(), 4.0);
}

TEST(OpenLoop, MalformedFilesAreRejectedWithTheReason) {
  EXPECT_NE(error_of("points: []").find("no points"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("mapping"), std::string::npos);
  EXPECT_NE(error_of("pts: []").find("unknown key 'pts'"), std::string::npos);
  EXPECT_NE(error_of("points: {t_s: 0}").find("must be a list"), std::string::npos);
  EXPECT_NE(error_of("points: [{t_s: 0, left_rad_s: 1}]").find("point 0: missing right_rad_s"),
            std::string::npos);
  EXPECT_NE(error_of("points: [{t_s: 0, left_rad_s: 1, right_rad_s: 1, speed: 2}]")
                .find("unknown key 'speed'"),
            std::string::npos);
  EXPECT_NE(error_of("points: [{t_s: 0, left_rad_s: fast, right_rad_s: 1}]").find("not a number"),
            std::string::npos);
  EXPECT_NE(error_of("points: [{t_s: 0, left_rad_s: .nan, right_rad_s: 1}]").find("not finite"),
            std::string::npos);
  EXPECT_NE(error_of("points: [{t_s: -1, left_rad_s: 0, right_rad_s: 0}]").find("t_s < 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"(points:
  - {t_s: 1, left_rad_s: 0, right_rad_s: 0}
  - {t_s: 1, left_rad_s: 1, right_rad_s: 1})")
                .find("point 1: t_s does not increase"),
            std::string::npos);
  EXPECT_NE(error_of("points: [{t_s: 0, left_rad_s: 2000, right_rad_s: 0}]").find("1000 rad/s"),
            std::string::npos);
  EXPECT_THROW(OpenLoopSchedule::load_file("/nonexistent/schedule.yaml"), ScheduleError);
  EXPECT_THROW(parse("points: [{t_s: 0, left_rad_s: 0, right_rad_s: 0}]").at(std::nan("")),
               std::invalid_argument);
}

TEST(OpenLoop, StraightFileRunsAboutOneAndAHalfMetresStraight) {
  const auto s = OpenLoopSchedule::load_file(mission("open_loop_straight.yaml"));
  for (const auto& p : s.points()) EXPECT_EQ(p.left_rad_s, p.right_rad_s);
  EXPECT_EQ(s.points().back().left_rad_s, 0.0);
  const auto end = run(s);
  EXPECT_NEAR(end.x_m, 1.5, 0.05);  // Fig. 4: ~1.5 m of travel
  EXPECT_NEAR(end.y_m, 0.0, 1e-9);
  EXPECT_NEAR(end.vx_m_s, 0.0, 1e-6);  // stopped
}

TEST(OpenLoop, TurningFileRaisesTheRatioFrom1p4To2p5) {
  const auto s = OpenLoopSchedule::load_file(mission("open_loop_turning.yaml"));
  double prev_ratio = 0;
  int moving = 0;
  for (const auto& p : s.points()) {
    if (p.right_rad_s <= 0) continue;
    const double ratio = p.left_rad_s / p.right_rad_s;
    if (moving == 0) {
      EXPECT_NEAR(ratio, 1.4, 0.005);
    }
    EXPECT_GE(ratio, prev_ratio);
    // Mean track speed r (wL + wR) / 2 stays ~0.103 m/s (~0.1 m/s over ground).
    EXPECT_NEAR(0.05 * (p.left_rad_s + p.right_rad_s) / 2, 0.103, 0.001);
    prev_ratio = ratio;
    ++moving;
  }
  EXPECT_NEAR(prev_ratio, 2.5, 0.005);
  EXPECT_GE(moving, 10);
  // On the plant: a clockwise (right) turn that tightens.
  const auto end = run(s);
  EXPECT_LT(end.yaw_rad, -1.5);
  EXPECT_LT(end.y_m, -1.0);
}
