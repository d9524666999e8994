// tp::plot — line plots written as PNG files (trajectories, time histories), drawn with OpenCV so
// that a run leaves a picture a person can open without any plotting package.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tp::plot {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// Colours used in order by series that do not set one.
const std::vector<Rgb>& palette();

struct Series {
  std::string label;
  std::vector<double> x, y;  ///< same length; non-finite points break the line
  Rgb color{0, 0, 0};
  bool auto_color = true;
  int width_px = 2;
  bool dashed = false;
  bool markers = false;  ///< draw a small circle at each point (e.g. way points)
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool equal_aspect = false;  ///< same metres per pixel on both axes (trajectories)
};

/// Draws the panels stacked vertically (one column) into a PNG of width x (height per panel).
/// Throws std::runtime_error when the file cannot be written or a series is malformed.
void save_png(const std::vector<Panel>& panels, const std::string& path, int width_px = 1000,
              int panel_height_px = 700);

/// "Nice" tick positions covering [lo, hi] (about `target` of them); none for non-finite input.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace tp::plot
