// tp::eval: the run figures on hand-made samples of a straight two-point mission, and the files
// write_run_files leaves (summary.json parsed back, trajectory.csv, the two PNGs).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/run_eval.hpp"
#include "guidance/mission.hpp"

using tp::eval::RunSample;
using tp::eval::RunSummary;

namespace {

// (0, 0) -> (2, 0) at 0.1 m/s: the distance from the path is |y| between x = 0 and 2.
tp::guidance::Mission straight() {
  tp::guidance::Mission m;
  m.id = "straight_2m";
  m.waypoints = {{0.0, 0.0, 0.1}, {2.0, 0.0, 0.1}};
  return m;
}

RunSample sample(double t, double x, double y, double yaw, double psi_d, double v, double v_d,
                 double est_x, double est_y) {
  RunSample s;
  s.t_s = t;
  s.x_m = x;
  s.y_m = y;
  s.yaw_rad = yaw;
  s.desired_heading_rad = psi_d;
  s.speed_m_s = v;
  s.desired_speed_m_s = v_d;
  s.est_x_m = est_x;
  s.est_y_m = est_y;
  s.slip_left = 0.03;
  s.slip_right = 0.04;
  return s;
}

// Four samples; settle_s = 10 keeps the last two for heading and speed.
//  t   position      distance   heading error          speed error   nav error
//  0   (0, 0.1)      0.1        0.2 (skipped)          0.1 (skipped) 0
//  5   (1, -0.2)     0.2        0.1 (skipped)          0.05 (skip.)  |(0.3, 0.4)| = 0.5
//  10  (1.5, 0)      0          |0.05 - -0.1| = 0.15   -0.02         0
//  15  (2.5, 0.3)    |(0.5, 0.3)| (past the end)       0             0
//                               |wrap(-3.1 - 3.1)| = 2 pi - 6.2
std::vector<RunSample> samples() {
  return {sample(0, 0.0, 0.1, 0.2, 0.0, 0.0, 0.1, 0.0, 0.1),
          sample(5, 1.0, -0.2, 0.1, 0.0, 0.05, 0.1, 1.3, 0.2),
          sample(10, 1.5, 0.0, -0.1, 0.05, 0.12, 0.1, 1.5, 0.0),
          sample(15, 2.5, 0.3, 3.1, -3.1, 0.1, 0.1, 2.5, 0.3)};
}

std::string temp_dir(const std::string& name) {
  return ::testing::TempDir() + "/tp_eval_" + std::to_string(::getpid()) + "_" + name;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(Evaluate, FiguresOfAStraightRun) {
  const RunSummary s = tp::eval::evaluate(straight(), samples(), "completed", 10.0);
  EXPECT_EQ(s.mission_id, "straight_2m");
  EXPECT_EQ(s.outcome, "completed");
  EXPECT_EQ(s.samples, 4u);
  EXPECT_DOUBLE_EQ(s.path_length_m, 2.0);
  EXPECT_DOUBLE_EQ(s.duration_s, 15.0);
  EXPECT_DOUBLE_EQ(s.settle_s, 10.0);
  EXPECT_NEAR(s.max_cross_track_m, std::sqrt(0.34), 1e-12);
  EXPECT_NEAR(s.rms_cross_track_m, std::sqrt((0.01 + 0.04 + 0.0 + 0.34) / 4), 1e-12);
  const double eh4 = 2 * M_PI - 6.2;  // 0.0831853
  EXPECT_NEAR(s.max_heading_error_rad, 0.15, 1e-12);
  EXPECT_NEAR(s.rms_heading_error_rad, std::sqrt((0.15 * 0.15 + eh4 * eh4) / 2), 1e-12);
  EXPECT_NEAR(s.rms_speed_error_m_s, std::sqrt((0.02 * 0.02 + 0.0) / 2), 1e-12);
  EXPECT_NEAR(s.max_nav_error_m, 0.5, 1e-12);
}

TEST(Evaluate, SettleZeroCountsEveryHeadingAndSpeedSample) {
  const RunSummary s = tp::eval::evaluate(straight(), samples(), "completed", 0.0);
  const double eh4 = 2 * M_PI - 6.2;
  EXPECT_NEAR(s.max_heading_error_rad, 0.2, 1e-12);
  EXPECT_NEAR(s.rms_heading_error_rad, std::sqrt((0.04 + 0.01 + 0.0225 + eh4 * eh4) / 4), 1e-12);
  EXPECT_NEAR(s.rms_speed_error_m_s, std::sqrt((0.01 + 0.0025 + 0.0004 + 0.0) / 4), 1e-12);
  // The cross-track and nav figures do not depend on settle_s.
  EXPECT_NEAR(s.max_cross_track_m, std::sqrt(0.34), 1e-12);
  EXPECT_NEAR(s.max_nav_error_m, 0.5, 1e-12);
}

TEST(Evaluate, AllSamplesInsideSettleGiveZeroHeadingAndSpeedErrors) {
  const RunSummary s = tp::eval::evaluate(straight(), samples(), "timeout", 100.0);
  EXPECT_EQ(s.max_heading_error_rad, 0.0);
  EXPECT_EQ(s.rms_heading_error_rad, 0.0);
  EXPECT_EQ(s.rms_speed_error_m_s, 0.0);
  EXPECT_NEAR(s.max_cross_track_m, std::sqrt(0.34), 1e-12);
  EXPECT_EQ(s.outcome, "timeout");
}

TEST(Evaluate, NoSamples) {
  const RunSummary s = tp::eval::evaluate(straight(), {}, "aborted");
  EXPECT_EQ(s.samples, 0u);
  EXPECT_EQ(s.duration_s, 0.0);
  EXPECT_EQ(s.max_cross_track_m, 0.0);
  EXPECT_EQ(s.rms_cross_track_m, 0.0);
  EXPECT_DOUBLE_EQ(s.path_length_m, 2.0);
  EXPECT_EQ(s.settle_s, 10.0) << "the default settle time";
}

TEST(Evaluate, DistanceBeforeTheStartIsToTheFirstWayPoint) {
  // The path is not extended for the error: (-0.3, 0.4) is 0.5 m from (0, 0).
  const RunSummary s =
      tp::eval::evaluate(straight(), {sample(0, -0.3, 0.4, 0, 0, 0, 0, -0.3, 0.4)}, "completed");
  EXPECT_NEAR(s.max_cross_track_m, 0.5, 1e-12);
  EXPECT_NEAR(s.rms_cross_track_m, 0.5, 1e-12);
}

TEST(Evaluate, FormatSummaryShowsTheFigures) {
  const RunSummary s = tp::eval::evaluate(straight(), samples(), "completed", 10.0);
  const std::string line = tp::eval::format_summary(s);
  EXPECT_NE(line.find("straight_2m: completed in 15.0 s"), std::string::npos) << line;
  EXPECT_NE(line.find("cross-track max 0.583 m"), std::string::npos) << line;
  EXPECT_NE(line.find("nav error max 0.500 m"), std::string::npos) << line;
}

TEST(WriteRunFiles, WritesSummaryCsvAndPngs) {
  const auto mission = straight();
  const auto smp = samples();
  const RunSummary s = tp::eval::evaluate(mission, smp, "completed", 10.0);
  const std::string dir = temp_dir("run") + "/nested/dir";  // created by write_run_files
  std::filesystem::remove_all(temp_dir("run"));
  tp::eval::write_run_files(dir, mission, smp, s);

  const auto j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  EXPECT_EQ(j.at("mission_id").get<std::string>(), "straight_2m");
  EXPECT_EQ(j.at("outcome").get<std::string>(), "completed");
  EXPECT_EQ(j.at("samples").get<int>(), 4);
  EXPECT_NEAR(j.at("duration_s").get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(j.at("path_length_m").get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j.at("max_cross_track_m").get<double>(), std::sqrt(0.34), 1e-8);
  EXPECT_NEAR(j.at("rms_cross_track_m").get<double>(), s.rms_cross_track_m, 1e-8);
  EXPECT_NEAR(j.at("max_heading_error_rad").get<double>(), 0.15, 1e-8);
  EXPECT_NEAR(j.at("rms_heading_error_rad").get<double>(), s.rms_heading_error_rad, 1e-8);
  EXPECT_NEAR(j.at("rms_speed_error_m_s").get<double>(), s.rms_speed_error_m_s, 1e-8);
  EXPECT_NEAR(j.at("max_nav_error_m").get<double>(), 0.5, 1e-8);
  EXPECT_NEAR(j.at("settle_s").get<double>(), 10.0, 1e-9);

  std::ifstream csv(dir + "/trajectory.csv");
  ASSERT_TRUE(csv.good());
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 1u + smp.size());
  EXPECT_EQ(lines[0],
            "t_s,x_m,y_m,yaw_rad,speed_m_s,desired_heading_rad,desired_speed_m_s,slip_left,"
            "slip_right,est_x_m,est_y_m");
  EXPECT_EQ(lines[2], "5,1,-0.2,0.1,0.05,0,0.1,0.03,0.04,1.3,0.2");
  EXPECT_EQ(lines[4], "15,2.5,0.3,3.1,0.1,-3.1,0.1,0.03,0.04,2.5,0.3");

  const cv::Mat traj = cv::imread(dir + "/trajectory.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(traj.empty());
  EXPECT_EQ(traj.cols, 1000);
  EXPECT_EQ(traj.rows, 800);
  const cv::Mat hist = cv::imread(dir + "/history.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(hist.empty());
  EXPECT_EQ(hist.cols, 1000);
  EXPECT_EQ(hist.rows, 3 * 360) << "three panels of 360 px";
  std::filesystem::remove_all(temp_dir("run"));
}

TEST(WriteRunFiles, UnwritableDirectoryThrows) {
  // A directory cannot be created below a regular file (root ignores permission bits).
  const std::string file = temp_dir("plain_file");
  std::ofstream(file) << "x";
  const auto mission = straight();
  const auto smp = samples();
  const RunSummary s = tp::eval::evaluate(mission, smp, "completed");
  EXPECT_THROW(tp::eval::write_run_files(file + "/sub", mission, smp, s), std::runtime_error);
  std::filesystem::remove(file);
}

// summary.json stays valid JSON whatever the mission id, and broken samples are left out.
TEST(WriteRunFiles, SummaryJsonStaysValidForAQuoteInTheMissionId) {
  auto mission = straight();
  mission.id = "a\"b";
  const RunSummary s = tp::eval::evaluate(mission, samples(), "completed");
  EXPECT_TRUE(nlohmann::json::accept(tp::eval::to_json(s))) << tp::eval::to_json(s);
}

TEST(Evaluate, NanSpeedInASampleGivesNoNanFigure) {
  auto smp = samples();
  smp[3].speed_m_s = std::nan("");
  const RunSummary s = tp::eval::evaluate(straight(), smp, "completed", 10.0);
  EXPECT_TRUE(std::isfinite(s.rms_speed_error_m_s)) << s.rms_speed_error_m_s;
  EXPECT_TRUE(nlohmann::json::accept(tp::eval::to_json(s))) << tp::eval::to_json(s);
}
