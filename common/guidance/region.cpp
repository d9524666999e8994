#include "guidance/region.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace tp::guidance {

bool OperatingRegion::contains(double x, double y, double margin_m) const {
  // Written so that any NaN (coordinate or margin) makes a comparison false, hence "outside".
  return x >= x_min_m - margin_m && x <= x_max_m + margin_m && y >= y_min_m - margin_m &&
         y <= y_max_m + margin_m && std::isfinite(x) && std::isfinite(y);
}

double OperatingRegion::distance_outside_m(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::numeric_limits<double>::infinity();
  const double dx = std::max({x_min_m - x, 0.0, x - x_max_m});
  const double dy = std::max({y_min_m - y, 0.0, y - y_max_m});
  return std::hypot(dx, dy);
}

double OperatingRegion::edge_distance_m(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return -std::numeric_limits<double>::infinity();
  if (!contains(x, y)) return -distance_outside_m(x, y);
  return std::min({x - x_min_m, x_max_m - x, y - y_min_m, y_max_m - y});
}

std::pair<double, double> OperatingRegion::clamp(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    return {0.5 * (x_min_m + x_max_m), 0.5 * (y_min_m + y_max_m)};
  }
  return {std::clamp(x, x_min_m, x_max_m), std::clamp(y, y_min_m, y_max_m)};
}

std::string OperatingRegion::describe() const {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "[" << x_min_m << ", " << x_max_m << "] x [" << y_min_m
    << ", " << y_max_m << "] m";
  return s.str();
}

void OperatingRegion::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "x_min_m", &x_min_m, "m", -1e6, 1e6,
        "operating region (world frame): x lower bound; missions and the vehicle stay inside")
      .add(p + "x_max_m", &x_max_m, "m", -1e6, 1e6,
           "operating region: x upper bound (default the bed's 6.0 m length)")
      .add(p + "y_min_m", &y_min_m, "m", -1e6, 1e6, "operating region: y lower bound")
      .add(p + "y_max_m", &y_max_m, "m", -1e6, 1e6,
           "operating region: y upper bound (default the bed's 3.7 m width)");
}

void OperatingRegion::validate() const {
  tp::params::require(std::isfinite(x_min_m) && std::isfinite(x_max_m) && std::isfinite(y_min_m) &&
                          std::isfinite(y_max_m),
                      "region: bounds must be finite");
  tp::params::require(
      x_max_m > x_min_m && y_max_m > y_min_m,
      "region: x_max_m must exceed x_min_m and y_max_m exceed y_min_m (" + describe() + ")");
}

}  // namespace tp::guidance
