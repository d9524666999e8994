// tp::ident — identification of the net-track-force vs slip curve (Hong et al., Fig. 11) from
// straight runs under different loads, and the slip-curve file control loads.
//
// Hong et al., Section 5: "the test vehicle performed several straight runs under different
// loading conditions. Fig. 11 shows the experimental data of the sum of the net forces from the
// two tracks and the corresponding linear least square fitting of the points" — zero net force at
// about 3 % slip, about 589 N measured maximum. Two models are fitted to the points here:
//  - the paper's line  F(i) = k (i - i0), ordinary least squares in (i, F);
//  - a Wong-shaped curve (vehicle/traction.hpp, Wong 2001 ch. 2-3): two tracks' thrust minus a
//    constant motion resistance,  F(i) = A g(i; s) - R,  g = 1 - (1 - e^{-s|i|}) / (s|i|) (odd
//    in i), s = l_c / K the contact length over the shear modulus. Least squares over A, R
//    (linear) for each s, s by a log-grid search refined by golden section.
// Forces are totals of both tracks [N], slips dimensionless (Eq. 4-5).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tp::ident {

/// Bad input for an identification: too few points, degenerate slips, non-finite values...
/// The message says why.
struct IdentError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// One steady straight run: its slip [-] and the total net force of both tracks [N].
struct SlipPoint {
  double slip = 0;
  double net_force_n = 0;
};

struct FitStats {
  int points = 0;
  int parameters = 0;
  double r2 = 0;              ///< coefficient of determination [-]
  double rms_residual_n = 0;  ///< sqrt(sum of squared residuals / points) [N]
  /// sqrt(SSR / (points - parameters)): comparable between models with different parameter
  /// counts; +inf when points == parameters.
  double residual_std_n = 0;
};

struct LineFit {
  double slope_n = 0;          ///< k [N per unit slip]
  double intercept_n = 0;      ///< F at slip 0 [N]
  double zero_force_slip = 0;  ///< i0 = -intercept / slope [-]
  FitStats stats;
  double force_n(double slip) const { return intercept_n + slope_n * slip; }
};

struct WongFit {
  double f_max_total_n = 0;    ///< A: both tracks' maximum thrust [N]
  double shape = 0;            ///< s = l_c / K [-]
  double resistance_n = 0;     ///< R: total motion resistance [N]
  double zero_force_slip = 0;  ///< F(i0) = 0; NaN when the curve has no zero in [-1, 1]
  double slope_at_zero_n = 0;  ///< dF/di at i0 [N per unit slip]
  FitStats stats;
  double force_n(double slip) const;
};

/// Checks points for a fit with `min_points` points: throws IdentError when there are fewer,
/// when a value is not finite, a slip is outside (-1, 1), the slips span less than 0.002 (all
/// runs at the same slip: the loads did not differ) or all forces are equal.
void check_points(const std::vector<SlipPoint>& pts, std::size_t min_points);

/// The paper's line. At least 3 points; throws IdentError (see check_points) and when the slope
/// is not positive (a slip curve must rise).
LineFit fit_line(const std::vector<SlipPoint>& pts);

/// Wong-shaped curve; at least 4 points (3 parameters). Throws IdentError on bad points or when
/// no curve with A > 0 fits.
WongFit fit_wong(const std::vector<SlipPoint>& pts);

/// Statistics of `model` against the points (r2, RMS, residual std with `parameters`).
FitStats fit_stats(const std::vector<SlipPoint>& pts, int parameters,
                   const std::function<double(double)>& model);

/// The slip-curve file control loads (control/slip_curve.hpp, deploy/config/slip_curve_*.yaml):
/// points sampled from `force_of_slip` over [slip_min, slip_max] (`n` points, denser near the
/// low end, plus `zero_slip` exactly when it lies inside), checked with control's SlipCurve
/// (strictly increasing) before it is returned. `comment` lines go at the top, `source` and
/// `fit` into their fields. Throws IdentError when the sampled curve is not a valid slip curve.
struct CurveFile {
  std::string yaml;
  std::vector<SlipPoint> points;
};
CurveFile slip_curve_file(const std::function<double(double)>& force_of_slip, double slip_min,
                          double slip_max, int n, double zero_slip, const std::string& source,
                          const std::string& fit, const std::vector<std::string>& comment);

}  // namespace tp::ident
