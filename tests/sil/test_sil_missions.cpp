// Simulation-in-the-loop: libraries + plant in one process, on the paper's manoeuvres.
//
// Bounds (max distance from the path, trackpilot defaults: tangent LOS with fillet corners, preset
// "trackpilot", plant-model slip curve) were measured over sensor seeds 1-5 and set at about 1.5x
// the worst seen, rounded up; README.md lists the measured values. Tightened with the fillet
// corners and the tuned preset (they were 0.02-0.06 m max, 0.01-0.035 m RMS). The 1.0 m
// circle at 0.1 m/s is the paper's headline: 0.1 m maximum error on the scale vehicle; trackpilot
// must stay well under.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "guidance/mission.hpp"
#include "sim/sil/sil_runner.hpp"

namespace {

std::string src(const std::string& rel) {
  const char* top = std::getenv("TP_SOURCE_DIR");
  return std::string(top ? top : ".") + "/" + rel;
}

tp::sil::StackConfig config(std::vector<std::string> sets = {}) {
  return tp::sil::StackConfig::load(
      {src("deploy/config/vehicle.yaml"), src("deploy/config/sim.yaml")}, sets);
}

tp::sil::SilResult run(const std::string& mission, std::vector<std::string> sets = {}) {
  const auto m = tp::guidance::load_mission_file(src("deploy/missions/" + mission + ".yaml"));
  return tp::sil::run_mission(config(sets), m);
}

struct Case {
  const char* mission;
  double max_error_m;
  double rms_error_m;
};

class PaperManoeuvre : public ::testing::TestWithParam<Case> {};

TEST_P(PaperManoeuvre, CompletesWithinBoundOverSeeds) {
  const Case c = GetParam();
  for (int seed = 1; seed <= 5; ++seed) {
    const auto r = run(c.mission, {"sensors.seed=" + std::to_string(seed)});
    SCOPED_TRACE(std::string(c.mission) + " seed " + std::to_string(seed) + ": " +
                 tp::eval::format_summary(r.summary));
    EXPECT_EQ(r.final_state, "completed");
    EXPECT_LT(r.summary.max_cross_track_m, c.max_error_m);
    EXPECT_LT(r.summary.rms_cross_track_m, c.rms_error_m);
    EXPECT_LT(r.summary.rms_speed_error_m_s, 0.01);
    EXPECT_EQ(r.gate_stale_steps, 0) << "motor I/O fell into its stale-command failsafe";
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperManoeuvre,
                         ::testing::Values(Case{"lane_change_0p05", 0.02, 0.004},      // Fig. 6-7
                                           Case{"turn_lane_change_0p1", 0.021, 0.01},  // Fig. 8
                                           Case{"lane_change_0p1", 0.02, 0.006},       // Fig. 12-13
                                           Case{"double_lane_change_0p1", 0.033,
                                                0.009},                           // Fig. 14-15
                                           Case{"circle_r1_0p1", 0.014, 0.006}),  // Fig. 16-17
                         [](const auto& p) { return std::string(p.param.mission); });

// The paper's LOS law (Eq. 11) aims from the vehicle at a point K*L ahead on the path; on a
// curve that settles inside the circle (DESIGN.md, "Notes on the paper"). Shown, not hidden.
TEST(PaperLaw, CutsTheCircleAsPredicted) {
  const auto r = run("circle_r1_0p1_paper");
  ASSERT_EQ(r.final_state, "completed");
  EXPECT_GT(r.summary.max_cross_track_m, 0.2);
  EXPECT_LT(r.summary.max_cross_track_m, 0.45);
  const auto ours = run("circle_r1_0p1");
  EXPECT_LT(ours.summary.max_cross_track_m * 4, r.summary.max_cross_track_m);
}

// The paper's own gains (Table 3 with the paper's linear slip curve) fly its experiments.
TEST(PaperGains, Table3FliesTheLaneChange) {
  const auto r = run("lane_change_0p1",
                     {"control.preset=paper_exp", "control.slip_curve_file=slip_curve_paper.yaml"});
  EXPECT_EQ(r.final_state, "completed");
  EXPECT_LT(r.summary.max_cross_track_m, 0.05);
}

// Table 2 (simulation gains) on the slow lane change of Fig. 6: completes, less tightly.
TEST(PaperGains, Table2FliesTheSlowLaneChange) {
  const auto r = run("lane_change_0p05",
                     {"control.preset=paper_sim", "control.slip_curve_file=slip_curve_paper.yaml"});
  EXPECT_EQ(r.final_state, "completed");
  EXPECT_LT(r.summary.max_cross_track_m, 0.12);
}

// Disturbances the paper names: the hose pulling sideways, and fixes that stop for a while.
TEST(Robustness, HoseAndFixDropout) {
  // Dead reckoning through a 15 s outage is allowed here (by default fusion holds after 5 s).
  const auto r =
      run("circle_r1_0p1", {"hose.force_n=60", "sensors.fix.dropout_start_s=20",
                            "sensors.fix.dropout_duration_s=15", "fusion.fix_timeout_s=20"});
  EXPECT_EQ(r.final_state, "completed");
  EXPECT_LT(r.summary.max_cross_track_m, 0.09);
  EXPECT_LT(r.summary.max_nav_error_m, 0.1);
}

TEST(Robustness, RareNoisyFixes) {
  const auto r = run("circle_r1_0p1",
                     {"sensors.fix.dropout_probability=0.8", "sensors.fix.position_std_m=0.03"});
  EXPECT_EQ(r.final_state, "completed");
  EXPECT_LT(r.summary.max_cross_track_m, 0.07);
}

// Open-loop runs (Fig. 4-5): the plant alone, driven by a sprocket-speed schedule.
TEST(OpenLoop, StraightRunTravelsOnePointFiveMetres) {
  const auto s =
      tp::sim::OpenLoopSchedule::load_file(src("deploy/missions/open_loop_straight.yaml"));
  const auto traj = tp::sil::run_open_loop(config(), s, 0.5, 1.85, 0.0);
  ASSERT_FALSE(traj.empty());
  EXPECT_NEAR(traj.back().x_m - 0.5, 1.5, 0.05);
  EXPECT_NEAR(traj.back().y_m, 1.85, 0.005);
}

TEST(OpenLoop, TurningRunTurnsRightMoreThanNinetyDegrees) {
  const auto s =
      tp::sim::OpenLoopSchedule::load_file(src("deploy/missions/open_loop_turning.yaml"));
  const auto traj = tp::sil::run_open_loop(config(), s, 0.5, 3.0, 0.0);
  ASSERT_FALSE(traj.empty());
  double yaw = 0, prev = 0;
  for (const auto& p : traj) {  // unwrap
    double d = p.yaw_rad - prev;
    while (d > M_PI) d -= 2 * M_PI;
    while (d < -M_PI) d += 2 * M_PI;
    yaw += d;
    prev = p.yaw_rad;
  }
  EXPECT_LT(yaw, -M_PI / 2);
}

}  // namespace
