#include "plot/plot.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace tp::plot {
namespace {

cv::Scalar bgr(const Rgb& c) {
  return cv::Scalar(c.b, c.g, c.r);
}

std::string tick_text(double v, double step) {
  std::ostringstream s;
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  s << std::fixed << std::setprecision(std::max(0, decimals)) << (std::abs(v) < 1e-12 ? 0.0 : v);
  return s.str();
}

struct Box {
  double x0, x1, y0, y1;
};

Box data_bounds(const Panel& p) {
  Box b{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& s : p.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      b.x0 = std::min(b.x0, s.x[i]);
      b.x1 = std::max(b.x1, s.x[i]);
      b.y0 = std::min(b.y0, s.y[i]);
      b.y1 = std::max(b.y1, s.y[i]);
    }
  }
  if (!std::isfinite(b.x0)) b = {0, 1, 0, 1};
  auto widen = [](double& lo, double& hi) {
    const double span = hi - lo;
    const double pad = span > 1e-12 ? 0.05 * span : std::max(1e-3, 0.05 * std::abs(lo) + 0.5);
    lo -= pad;
    hi += pad;
  };
  widen(b.x0, b.x1);
  widen(b.y0, b.y1);
  return b;
}

void draw_panel(cv::Mat& img, const cv::Rect& area, const Panel& p) {
  const int left = 90, right = 20, top = 40, bottom = 60;
  cv::Rect plot(area.x + left, area.y + top, area.width - left - right, area.height - top - bottom);
  Box b = data_bounds(p);
  if (p.equal_aspect) {
    // Grow the narrower span so one metre is the same number of pixels on both axes.
    const double sx = (b.x1 - b.x0) / plot.width, sy = (b.y1 - b.y0) / plot.height;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    b = {cx - s * plot.width / 2, cx + s * plot.width / 2, cy - s * plot.height / 2,
         cy + s * plot.height / 2};
  }
  auto px = [&](double x, double y) {
    return cv::Point2d(plot.x + (x - b.x0) / (b.x1 - b.x0) * plot.width,
                       plot.y + plot.height - (y - b.y0) / (b.y1 - b.y0) * plot.height);
  };
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar grid(225, 225, 225), axis(60, 60, 60);
  const auto xt = nice_ticks(b.x0, b.x1), yt = nice_ticks(b.y0, b.y1);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double t : xt) {
    const auto q = px(t, b.y0);
    cv::line(img, {int(q.x), plot.y}, {int(q.x), plot.y + plot.height}, grid, 1);
    const auto txt = tick_text(t, xstep);
    cv::putText(img, txt, {int(q.x) - 4 * int(txt.size()), plot.y + plot.height + 22}, font, 0.5,
                axis, 1, cv::LINE_AA);
  }
  for (double t : yt) {
    const auto q = px(b.x0, t);
    cv::line(img, {plot.x, int(q.y)}, {plot.x + plot.width, int(q.y)}, grid, 1);
    const auto txt = tick_text(t, ystep);
    cv::putText(img, txt, {plot.x - 10 - 9 * int(txt.size()), int(q.y) + 5}, font, 0.5, axis, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, plot, axis, 1);
  cv::putText(img, p.title, {area.x + left, area.y + 26}, font, 0.7, cv::Scalar(0, 0, 0), 2,
              cv::LINE_AA);
  cv::putText(img, p.x_label,
              {plot.x + plot.width / 2 - 5 * int(p.x_label.size()), plot.y + plot.height + 48},
              font, 0.6, axis, 1, cv::LINE_AA);
  cv::Mat ylab(30, std::max(10, 12 * int(p.y_label.size())), CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(ylab, p.y_label, {0, 22}, font, 0.6, axis, 1, cv::LINE_AA);
  cv::rotate(ylab, ylab, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int yl_y = std::max(area.y, plot.y + plot.height / 2 - ylab.rows / 2);
  if (yl_y + ylab.rows <= img.rows)
    ylab.copyTo(img(cv::Rect(area.x + 4, yl_y, ylab.cols, ylab.rows)));

  cv::Mat layer = img(plot);
  std::size_t k = 0;
  std::vector<std::pair<std::string, Rgb>> legend;
  for (const auto& s : p.series) {
    const Rgb c = s.auto_color ? palette()[k++ % palette().size()] : s.color;
    const cv::Point2d off(plot.x, plot.y);
    bool have_prev = false;
    cv::Point2d prev;
    double dash_len = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const cv::Point2d q = px(s.x[i], s.y[i]) - off;
      if (have_prev) {
        dash_len += cv::norm(q - prev);
        const bool on = !s.dashed || std::fmod(dash_len, 16.0) < 10.0;
        if (on) cv::line(layer, prev, q, bgr(c), s.width_px, cv::LINE_AA);
      }
      if (s.markers) cv::circle(layer, q, 4, bgr(c), 1, cv::LINE_AA);
      prev = q;
      have_prev = true;
    }
    if (!s.label.empty()) legend.emplace_back(s.label, c);
  }
  // The legend last, on a white box, so no line runs through it.
  if (!legend.empty()) {
    const int lx = plot.x + plot.width - 250;
    cv::rectangle(img, cv::Rect(lx - 8, plot.y + 6, 250, 20 * static_cast<int>(legend.size()) + 8),
                  cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, cv::Rect(lx - 8, plot.y + 6, 250, 20 * static_cast<int>(legend.size()) + 8),
                  cv::Scalar(200, 200, 200), 1);
    int legend_y = plot.y + 22;
    for (const auto& [label, c] : legend) {
      cv::line(img, {lx, legend_y - 5}, {lx + 30, legend_y - 5}, bgr(c), 3, cv::LINE_AA);
      cv::putText(img, label, {lx + 38, legend_y}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      legend_y += 20;
    }
  }
}

}  // namespace

const std::vector<Rgb>& palette() {
  static const std::vector<Rgb> p = {{31, 119, 180}, {214, 39, 40},   {44, 160, 44},
                                     {255, 127, 14}, {148, 103, 189}, {140, 86, 75}};
  return p;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(v);
  return t;
}

void save_png(const std::vector<Panel>& panels, const std::string& path, int width_px,
              int panel_height_px) {
  if (panels.empty()) throw std::runtime_error("plot: nothing to draw");
  for (const auto& p : panels) {
    for (const auto& s : p.series) {
      if (s.x.size() != s.y.size()) {
        throw std::runtime_error("plot: series '" + s.label + "' has x and y of different length");
      }
    }
  }
  cv::Mat img(panel_height_px * static_cast<int>(panels.size()), width_px, CV_8UC3,
              cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < panels.size(); ++i) {
    draw_panel(img, cv::Rect(0, static_cast<int>(i) * panel_height_px, width_px, panel_height_px),
               panels[i]);
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("plot: cannot write " + path);
}

}  // namespace tp::plot
