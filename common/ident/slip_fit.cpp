#include "ident/slip_fit.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "control/slip_curve.hpp"
#include "vehicle/traction.hpp"

namespace tp::ident {
namespace {

double shear(double slip, double shape) {
  // Wong's ratio with K = 1 and l_c = s: x = |i| s.
  return tp::vehicle::wong_shear_ratio(slip, 1.0, shape);
}

struct Ab {
  double a = 0, r = 0, ssr = std::numeric_limits<double>::infinity();
};

/// Least squares of F = A g(i; s) - R over A, R for a fixed shape s.
Ab solve_ab(const std::vector<SlipPoint>& pts, double s) {
  double sg = 0, sgg = 0, sf = 0, sgf = 0;
  const double n = static_cast<double>(pts.size());
  for (const auto& p : pts) {
    const double g = shear(p.slip, s);
    sg += g;
    sgg += g * g;
    sf += p.net_force_n;
    sgf += g * p.net_force_n;
  }
  const double det = n * sgg - sg * sg;
  Ab out;
  if (!(det > 1e-12 * n * sgg)) return out;  // g constant over the points: A, R not separable
  out.a = (n * sgf - sg * sf) / det;
  out.r = -(sf - out.a * sg) / n;
  double ssr = 0;
  for (const auto& p : pts) {
    const double e = p.net_force_n - (out.a * shear(p.slip, s) - out.r);
    ssr += e * e;
  }
  out.ssr = out.a > 0 ? ssr : std::numeric_limits<double>::infinity();
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

void check_points(const std::vector<SlipPoint>& pts, std::size_t min_points) {
  if (pts.size() < min_points) {
    throw IdentError("need at least " + std::to_string(min_points) + " runs (points), got " +
                     std::to_string(pts.size()));
  }
  double lo = 1e300, hi = -1e300, flo = 1e300, fhi = -1e300;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto& p = pts[k];
    if (!std::isfinite(p.slip) || !std::isfinite(p.net_force_n)) {
      throw IdentError("point " + std::to_string(k) + " is not finite");
    }
    if (!(p.slip > -1 && p.slip < 1)) {
      throw IdentError("point " + std::to_string(k) + ": slip " + fmt(p.slip) +
                       " is outside (-1, 1) (the vehicle did not move, or moved backwards)");
    }
    lo = std::min(lo, p.slip);
    hi = std::max(hi, p.slip);
    flo = std::min(flo, p.net_force_n);
    fhi = std::max(fhi, p.net_force_n);
  }
  if (hi - lo < 0.002) {
    throw IdentError("the slips span only " + fmt(hi - lo) +
                     " (< 0.002): all runs at one slip, the loads did not differ enough");
  }
  if (fhi - flo <= 0) throw IdentError("all net forces are equal: the loads did not differ");
}

FitStats fit_stats(const std::vector<SlipPoint>& pts, int parameters,
                   const std::function<double(double)>& model) {
  FitStats st;
  st.points = static_cast<int>(pts.size());
  st.parameters = parameters;
  double mean = 0;
  for (const auto& p : pts) mean += p.net_force_n;
  mean /= static_cast<double>(pts.size());
  double ssr = 0, sst = 0;
  for (const auto& p : pts) {
    const double e = p.net_force_n - model(p.slip);
    ssr += e * e;
    sst += (p.net_force_n - mean) * (p.net_force_n - mean);
  }
  st.r2 = sst > 0 ? 1 - ssr / sst : 0;
  st.rms_residual_n = std::sqrt(ssr / static_cast<double>(pts.size()));
  st.residual_std_n = st.points > parameters ? std::sqrt(ssr / (st.points - parameters))
                                             : std::numeric_limits<double>::infinity();
  return st;
}

LineFit fit_line(const std::vector<SlipPoint>& pts) {
  check_points(pts, 3);
  const double n = static_cast<double>(pts.size());
  double mi = 0, mf = 0;
  for (const auto& p : pts) {
    mi += p.slip;
    mf += p.net_force_n;
  }
  mi /= n;
  mf /= n;
  double sii = 0, sif = 0;
  for (const auto& p : pts) {
    sii += (p.slip - mi) * (p.slip - mi);
    sif += (p.slip - mi) * (p.net_force_n - mf);
  }
  LineFit f;
  f.slope_n = sif / sii;
  f.intercept_n = mf - f.slope_n * mi;
  if (!(f.slope_n > 0)) {
    throw IdentError("the fitted line falls (slope " + fmt(f.slope_n) +
                     " N per unit slip): more load must give more slip; check the runs");
  }
  f.zero_force_slip = -f.intercept_n / f.slope_n;
  f.stats = fit_stats(pts, 2, [&](double i) { return f.force_n(i); });
  return f;
}

double WongFit::force_n(double slip) const {
  return f_max_total_n * shear(slip, shape) - resistance_n;
}

WongFit fit_wong(const std::vector<SlipPoint>& pts) {
  check_points(pts, 4);
  // s = l_c / K: 0.1 (nearly linear over any slip) to 1e4 (saturated at 0.1 % slip).
  const double ls_lo = std::log(0.1), ls_hi = std::log(1e4);
  const int grid = 241;
  double best_ls = ls_lo, best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < grid; ++k) {
    const double ls = ls_lo + (ls_hi - ls_lo) * k / (grid - 1);
    const double ssr = solve_ab(pts, std::exp(ls)).ssr;
    if (ssr < best) {
      best = ssr;
      best_ls = ls;
    }
  }
  if (!std::isfinite(best)) {
    throw IdentError("no Wong-shaped curve with a positive maximum thrust fits the points");
  }
  // Golden section on log s within one grid step each side.
  const double step = (ls_hi - ls_lo) / (grid - 1);
  double a = std::max(ls_lo, best_ls - step), b = std::min(ls_hi, best_ls + step);
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - gr * (b - a), d = a + gr * (b - a);
  double fc = solve_ab(pts, std::exp(c)).ssr, fd = solve_ab(pts, std::exp(d)).ssr;
  for (int it = 0; it < 80; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - gr * (b - a);
      fc = solve_ab(pts, std::exp(c)).ssr;
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + gr * (b - a);
      fd = solve_ab(pts, std::exp(d)).ssr;
    }
  }
  double ls = 0.5 * (a + b);
  if (solve_ab(pts, std::exp(ls)).ssr > best) ls = best_ls;
  const Ab ab = solve_ab(pts, std::exp(ls));
  WongFit w;
  w.f_max_total_n = ab.a;
  w.shape = std::exp(ls);
  w.resistance_n = ab.r;
  w.stats = fit_stats(pts, 3, [&](double i) { return w.force_n(i); });
  // Zero of the (strictly increasing) curve in [-1, 1].
  double lo = -1, hi = 1;
  if (w.force_n(lo) > 0 || w.force_n(hi) < 0) {
    w.zero_force_slip = std::numeric_limits<double>::quiet_NaN();
    w.slope_at_zero_n = std::numeric_limits<double>::quiet_NaN();
  } else {
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (w.force_n(mid) < 0 ? lo : hi) = mid;
    }
    w.zero_force_slip = 0.5 * (lo + hi);
    const double h = 1e-5;
    w.slope_at_zero_n =
        (w.force_n(w.zero_force_slip + h) - w.force_n(w.zero_force_slip - h)) / (2 * h);
  }
  return w;
}

CurveFile slip_curve_file(const std::function<double(double)>& force_of_slip, double slip_min,
                          double slip_max, int n, double zero_slip, const std::string& source,
                          const std::string& fit, const std::vector<std::string>& comment) {
  if (!(std::isfinite(slip_min) && std::isfinite(slip_max) && slip_min < slip_max &&
        slip_min > -1 && slip_max < 1)) {
    throw IdentError("slip range [" + fmt(slip_min) + ", " + fmt(slip_max) +
                     "] is not an increasing range inside (-1, 1)");
  }
  if (n < 2) throw IdentError("a slip curve needs at least 2 points");
  std::vector<double> slips;
  for (int k = 0; k < n; ++k) {
    const double a = static_cast<double>(k) / (n - 1);
    slips.push_back(slip_min + (slip_max - slip_min) * a * a);  // denser at the low end
  }
  if (std::isfinite(zero_slip) && zero_slip > slip_min && zero_slip < slip_max) {
    slips.push_back(zero_slip);
    std::sort(slips.begin(), slips.end());
    slips.erase(std::unique(slips.begin(), slips.end(),
                            [](double x, double y) { return std::abs(x - y) < 1e-6; }),
                slips.end());
  }
  CurveFile out;
  std::vector<tp::control::SlipForcePoint> cp;
  for (double s : slips) {
    const double f = force_of_slip(s);
    out.points.push_back({s, f});
    cp.push_back({s, f});
  }
  const std::string why = tp::control::SlipCurve::check_points(cp);
  if (!why.empty()) throw IdentError("the identified curve is not a valid slip curve: " + why);
  std::ostringstream y;
  y << std::setprecision(8);
  for (const auto& c : comment) y << "# " << c << "\n";
  auto quoted = [](std::string t) {
    std::replace(t.begin(), t.end(), '"', '\'');
    return "\"" + t + "\"";
  };
  y << "source: " << quoted(source) << "\n"
    << "fit: " << quoted(fit) << "\n"
    << "points:\n";
  for (const auto& p : out.points) y << "  - [" << p.slip << ", " << p.net_force_n << "]\n";
  out.yaml = y.str();
  return out;
}

}  // namespace tp::ident
