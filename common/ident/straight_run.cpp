#include "ident/straight_run.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace tp::ident {
namespace {

std::string fmt(double v, int prec = 4) {
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

/// Least-squares slope of y(t) over samples with t in [t0, t1]; `n` gets the count.
double slope_in(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1,
                int& n) {
  double st = 0, sy = 0;
  n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    st += t[k];
    sy += y[k];
    ++n;
  }
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  const double mt = st / n, my = sy / n;
  double stt = 0, sty = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    stt += (t[k] - mt) * (t[k] - mt);
    sty += (t[k] - mt) * (y[k] - my);
  }
  return stt > 0 ? sty / stt : std::numeric_limits<double>::quiet_NaN();
}

void check_series(const std::vector<double>& t, std::size_t n, const char* what) {
  if (t.size() != n) throw IdentError(std::string(what) + ": series of different lengths");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t[k])) throw IdentError(std::string(what) + ": non-finite time");
    if (k > 0 && t[k] < t[k - 1]) throw IdentError(std::string(what) + ": time goes backwards");
  }
}

/// The steady window from the track speed plateau.
std::pair<double, double> plateau_window(const RunSeries& s, const RunOptions& o) {
  const auto& t = s.track_t_s;
  // Mean sprocket speed over ~0.2 s steps, at the middle of each step.
  std::vector<double> tm, w;
  std::size_t j = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    while (j < t.size() && t[j] < t[k] + 0.2) ++j;
    if (j >= t.size()) break;
    const double mean0 = 0.5 * (s.left_angle_rad[k] + s.right_angle_rad[k]);
    const double mean1 = 0.5 * (s.left_angle_rad[j] + s.right_angle_rad[j]);
    tm.push_back(0.5 * (t[k] + t[j]));
    w.push_back((mean1 - mean0) / (t[j] - t[k]));
  }
  if (w.size() < 3) throw IdentError("too few track samples for a speed plateau");
  const double wmax = *std::max_element(w.begin(), w.end());
  if (!(wmax > 0)) throw IdentError("the tracks never turned forward");
  std::vector<double> high;
  for (double v : w) {
    if (v >= 0.5 * wmax) high.push_back(v);
  }
  std::nth_element(high.begin(), high.begin() + high.size() / 2, high.end());
  const double level = high[high.size() / 2];
  double best_a = 0, best_b = -1, a = 0;
  bool in = false;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const bool ok = std::abs(w[k] - level) <= o.plateau_tol * level;
    if (ok && !in) a = tm[k];
    if (ok && tm[k] - a > best_b - best_a) {
      best_a = a;
      best_b = tm[k];
    }
    in = ok;
  }
  if (best_b <= best_a) throw IdentError("no track speed plateau found");
  return {best_a + o.settle_s, best_b - o.end_margin_s};
}

}  // namespace

RunPoint analyse_run(const RunSeries& s, const RunOptions& o) {
  if (!(o.sprocket_radius_m > 0)) throw IdentError("sprocket radius must be > 0");
  check_series(s.track_t_s, s.left_angle_rad.size(), "track angles");
  check_series(s.track_t_s, s.right_angle_rad.size(), "track angles");
  check_series(s.pos_t_s, s.x_m.size(), "positions");
  check_series(s.pos_t_s, s.y_m.size(), "positions");
  if (!s.yaw_rad.empty()) check_series(s.pos_t_s, s.yaw_rad.size(), "heading");
  check_series(s.speed_t_s, s.speed_m_s.size(), "speeds");
  check_series(s.load_t_s, s.load_n.size(), "loads");
  if (s.track_t_s.size() < 10) throw IdentError("fewer than 10 track samples");

  RunPoint r;
  double t0 = o.window_t0_s, t1 = o.window_t1_s;
  if (!(std::isfinite(t0) && std::isfinite(t1))) std::tie(t0, t1) = plateau_window(s, o);
  if (t1 - t0 < o.min_window_s) {
    throw IdentError("steady window " + fmt(t1 - t0, 3) + " s is shorter than " +
                     fmt(o.min_window_s, 3) + " s (run longer at constant track speed)");
  }
  r.t0_s = t0;
  r.t1_s = t1;
  int n = 0;
  r.left_rad_s = slope_in(s.track_t_s, s.left_angle_rad, t0, t1, n);
  r.right_rad_s = slope_in(s.track_t_s, s.right_angle_rad, t0, t1, n);
  if (!(std::isfinite(r.left_rad_s) && std::isfinite(r.right_rad_s)))
    throw IdentError("too few track samples in the steady window");
  if (!(r.left_rad_s > 0 && r.right_rad_s > 0))
    throw IdentError("a track does not turn forward in the steady window");

  int np = 0;
  const double vx = slope_in(s.pos_t_s, s.x_m, t0, t1, np);
  const double vy = slope_in(s.pos_t_s, s.y_m, t0, t1, np);
  if (np >= 3 && std::isfinite(vx) && std::isfinite(vy)) {
    r.speed_m_s = std::hypot(vx, vy);
    r.speed_source = "positions";
    if (!s.yaw_rad.empty()) {
      // Unwrapped heading, for the yaw rate and the straightness check.
      std::vector<double> yaw(s.yaw_rad.size());
      double acc = s.yaw_rad.front();
      for (std::size_t k = 0; k < yaw.size(); ++k) {
        if (k > 0) acc += std::remainder(s.yaw_rad[k] - s.yaw_rad[k - 1], 2 * M_PI);
        yaw[k] = acc;
      }
      int ny = 0;
      r.yaw_rate_rad_s = slope_in(s.pos_t_s, yaw, t0, t1, ny);
      if (!std::isfinite(r.yaw_rate_rad_s)) r.yaw_rate_rad_s = 0;
      r.heading_change_deg = r.yaw_rate_rad_s * (t1 - t0) * 180 / M_PI;
      // The direction of travel should be the heading (forward, not backwards).
      const double h = std::atan2(vy, vx);
      double mean_yaw = 0;
      int m = 0;
      for (std::size_t k = 0; k < yaw.size(); ++k) {
        if (s.pos_t_s[k] >= t0 && s.pos_t_s[k] <= t1) {
          mean_yaw += yaw[k];
          ++m;
        }
      }
      if (m > 0 && std::cos(h - mean_yaw / m) < 0) r.speed_m_s = -r.speed_m_s;
    }
  } else {
    double sum = 0;
    int ns = 0;
    for (std::size_t k = 0; k < s.speed_t_s.size(); ++k) {
      if (s.speed_t_s[k] >= t0 && s.speed_t_s[k] <= t1) {
        sum += s.speed_m_s[k];
        ++ns;
      }
    }
    if (ns < 3) throw IdentError("no positions or speeds over ground in the steady window");
    r.speed_m_s = sum / ns;
    r.speed_source = "speed";
  }
  if (!(r.speed_m_s > 0)) throw IdentError("the vehicle did not move forward in the window");

  const double rr = o.sprocket_radius_m, b = o.half_gauge_m;
  r.slip_left = 1 - (r.speed_m_s - b * r.yaw_rate_rad_s) / (rr * r.left_rad_s);
  r.slip_right = 1 - (r.speed_m_s + b * r.yaw_rate_rad_s) / (rr * r.right_rad_s);
  r.point.slip = 0.5 * (r.slip_left + r.slip_right);

  if (std::isfinite(o.load_override_n)) {
    r.point.net_force_n = o.load_override_n;
    r.load_source = "given";
  } else {
    double sum = 0, sum2 = 0;
    int nl = 0;
    for (std::size_t k = 0; k < s.load_t_s.size(); ++k) {
      if (s.load_t_s[k] >= t0 && s.load_t_s[k] <= t1) {
        sum += s.load_n[k];
        sum2 += s.load_n[k] * s.load_n[k];
        ++nl;
      }
    }
    if (nl < 3) throw IdentError("no load (drawbar pull) samples in the steady window");
    r.point.net_force_n = sum / nl;
    r.load_std_n = std::sqrt(std::max(0.0, sum2 / nl - r.point.net_force_n * r.point.net_force_n));
    r.load_source = "load cell";
  }
  if (!std::isfinite(r.point.slip) || !std::isfinite(r.point.net_force_n))
    throw IdentError("the run gave a non-finite slip or force");
  return r;
}

}  // namespace tp::ident
