// tp::plot: nice tick values, the errors save_png reports, and that a series really lands in the
// picture in its colour where the axes put it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot/plot.hpp"

using tp::plot::nice_ticks;
using tp::plot::Panel;
using tp::plot::Series;

namespace {

void expect_ticks(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9) << i;
}

std::string temp_png(const std::string& name) {
  return ::testing::TempDir() + "/tp_plot_" + std::to_string(::getpid()) + "_" + name + ".png";
}

/// Pixels of exactly this RGB colour.
int count_colour(const cv::Mat& bgr_img, const tp::plot::Rgb& c) {
  int n = 0;
  for (int r = 0; r < bgr_img.rows; ++r) {
    for (int col = 0; col < bgr_img.cols; ++col) {
      const auto& p = bgr_img.at<cv::Vec3b>(r, col);
      if (p[0] == c.b && p[1] == c.g && p[2] == c.r) ++n;
    }
  }
  return n;
}

const tp::plot::Rgb kMagenta{255, 0, 255};  // used by nothing else in a plot

Series diagonal(bool with_colour) {
  Series s{"", {0.0, 1.0}, {0.0, 1.0}};  // no label: no legend swatch either
  if (with_colour) {
    s.auto_color = false;
    s.color = kMagenta;
  }
  s.width_px = 3;
  return s;
}

}  // namespace

TEST(NiceTicks, StepsAreOneTwoTwoAndAHalfOrFiveTimesAPowerOfTen) {
  // span 10 / 5 = 2 -> step 2
  expect_ticks(nice_ticks(0, 10, 5), {0, 2, 4, 6, 8, 10});
  // 1 / 6 = 0.167 -> step 0.2
  expect_ticks(nice_ticks(0, 1, 6), {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  // 15.9 / 6 = 2.65 -> step 5; ticks inside [lo, hi] only
  expect_ticks(nice_ticks(-3.7, 12.2, 6), {0, 5, 10});
  // 0.074 / 4 = 0.0185 -> step 0.02
  expect_ticks(nice_ticks(0.013, 0.087, 4), {0.02, 0.04, 0.06, 0.08});
  // 9 / 4 = 2.25 -> step 2.5
  expect_ticks(nice_ticks(0, 9, 4), {0, 2.5, 5, 7.5});
  // 300 / 6 = 50 -> step 50, negative range
  expect_ticks(nice_ticks(-400, -100, 6), {-400, -350, -300, -250, -200, -150, -100});
  // 7 / 6 = 1.17 -> step 2, from ceil(lo / step)
  expect_ticks(nice_ticks(0.5, 7.5), {2, 4, 6});
}

TEST(NiceTicks, DegenerateRangesGiveOneTick) {
  expect_ticks(nice_ticks(5, 5), {5});
  expect_ticks(nice_ticks(3, 1), {3});
  EXPECT_TRUE(nice_ticks(0, std::numeric_limits<double>::infinity()).empty());  // non-finite: none
}

TEST(NiceTicks, NonPositiveTargetIsTreatedAsOne) {
  // 10 / 1 = 10 -> step 10
  expect_ticks(nice_ticks(0, 10, 0), {0, 10});
  expect_ticks(nice_ticks(0, 10, -3), {0, 10});
}

TEST(SavePng, WritesAnImageOfTheRequestedSize) {
  const auto path = temp_png("size");
  Panel a{"a", "x", "y", {diagonal(false)}, false};
  Panel b{"b", "x", "y", {diagonal(false)}, true};
  tp::plot::save_png({a, b}, path, 640, 300);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 600) << "two panels of 300 px, stacked";
  std::filesystem::remove(path);
}

TEST(SavePng, UnwritablePathThrows) {
  Panel p{"t", "x", "y", {diagonal(false)}, false};
  const std::string dir =
      ::testing::TempDir() + "/tp_plot_no_such_dir_" + std::to_string(::getpid());
  EXPECT_THROW(tp::plot::save_png({p}, dir + "/out.png"), std::runtime_error);
  // A path below a regular file cannot be written either (root ignores permission bits).
  const std::string file = temp_png("plain_file");
  std::ofstream(file) << "x";
  EXPECT_THROW(tp::plot::save_png({p}, file + "/out.png"), std::runtime_error);
  std::filesystem::remove(file);
}

TEST(SavePng, MismatchedSeriesSizesThrowAndWriteNothing) {
  const auto path = temp_png("mismatch");
  std::filesystem::remove(path);
  Series bad{"bad", {0, 1, 2}, {0, 1}};
  Panel p{"t", "x", "y", {diagonal(false), bad}, false};
  try {
    tp::plot::save_png({p}, path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'bad'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SavePng, NoPanelsThrows) {
  EXPECT_THROW(tp::plot::save_png({}, temp_png("empty")), std::runtime_error);
}

TEST(SavePng, ASeriesIsDrawnInItsColourWhereTheAxesPutIt) {
  const auto with = temp_png("with"), without = temp_png("without");
  // 400 x 300 panel: the plot area is x 90..380, y 40..240 (margins 90/20/40/60).
  tp::plot::save_png({Panel{"", "", "", {diagonal(true)}, false}}, with, 400, 300);
  tp::plot::save_png({Panel{"", "", "", {diagonal(false)}, false}}, without, 400, 300);
  const cv::Mat a = cv::imread(with, cv::IMREAD_COLOR), b = cv::imread(without, cv::IMREAD_COLOR);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(count_colour(b, kMagenta), 0) << "magenta only comes from the series";
  // A 3 px line across the ~350 px diagonal has a solid core of several hundred pixels.
  EXPECT_GT(count_colour(a, kMagenta), 300);
  // The data (0..1 padded by 5 %) maps the point (0.5, 0.5) to the plot centre (235, 140).
  const auto& centre = a.at<cv::Vec3b>(140, 235);
  EXPECT_EQ(centre, cv::Vec3b(255, 0, 255));
  // The opposite corners of the plot area stay free of the line.
  EXPECT_EQ(count_colour(a(cv::Rect(95, 45, 60, 40)), kMagenta), 0);    // top left
  EXPECT_EQ(count_colour(a(cv::Rect(315, 195, 60, 40)), kMagenta), 0);  // bottom right
  // ... and the line runs from bottom left to top right.
  EXPECT_GT(count_colour(a(cv::Rect(95, 195, 60, 40)), kMagenta), 10);
  EXPECT_GT(count_colour(a(cv::Rect(315, 45, 60, 40)), kMagenta), 10);
  std::filesystem::remove(with);
  std::filesystem::remove(without);
}

TEST(SavePng, NonFinitePointsBreakTheLineInsteadOfFailing) {
  const auto path = temp_png("gap");
  Series s{"", {0.0, 0.4, std::nan(""), 0.6, 1.0}, {0.0, 0.4, 0.5, 0.6, 1.0}};
  s.auto_color = false;
  s.color = kMagenta;
  s.width_px = 3;
  tp::plot::save_png({Panel{"", "", "", {s}, false}}, path, 400, 300);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_GT(count_colour(img, kMagenta), 100);
  // No line between (0.4, 0.4) and (0.6, 0.6): the centre (235, 140) stays unpainted.
  EXPECT_EQ(count_colour(img(cv::Rect(230, 135, 11, 11)), kMagenta), 0);
  std::filesystem::remove(path);
}

// No NaN ever comes out of a public function.
TEST(NiceTicks, NonFiniteInputGivesNoNanTick) {
  for (double t : nice_ticks(std::nan(""), 1.0)) EXPECT_TRUE(std::isfinite(t));
}
