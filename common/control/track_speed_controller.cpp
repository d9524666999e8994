#include "control/track_speed_controller.hpp"
#include "math/angle.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tp::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Finite and physically possible: bounds far beyond any tracked vehicle, there only so that the
// products in Eq. 18-25 cannot overflow into inf or NaN.
constexpr double kMaxSpeedMS = 100.0;
constexpr double kMaxRateRadS = 100.0;
constexpr double kMaxAngleRad = 1e6;

std::string check_inputs(const ControlInputs& in) {
  return tp::params::check_bounded_inputs("control",
                                          {{"v_d_m_s", in.v_d_m_s, kMaxSpeedMS},
                                           {"psi_d_rad", in.psi_d_rad, kMaxAngleRad},
                                           {"psi_rate_d_rad_s", in.psi_rate_d_rad_s, kMaxRateRadS},
                                           {"v_m_s", in.v_m_s, kMaxSpeedMS},
                                           {"psi_rad", in.psi_rad, kMaxAngleRad},
                                           {"yaw_rate_rad_s", in.yaw_rate_rad_s, kMaxRateRadS}});
}

ControlOutput invalid(std::string reason) {
  ControlOutput out;
  out.valid = false;
  out.reason = std::move(reason);
  return out;
}

}  // namespace

double wrap_angle_rad(double angle_rad) {
  return tp::math::wrap_angle_rad(angle_rad);
}

void ControllerParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "k_v_p", &gains.k_v_p, "1/s", 0.0, 1e4, "k_vP (k_sigma1): velocity P gain, Eq. 18")
      .add(p + "k_v_i", &gains.k_v_i, "1/s^2", 0.0, 1e4, "k_vI (k_sigma2): velocity I gain, Eq. 18")
      .add(p + "k_psi_d", &gains.k_psi_d, "1/s", 0.0, 1e4,
           "k_psiD (k_delta1): heading-rate gain, Eq. 19")
      .add(p + "k_psi_p", &gains.k_psi_p, "1/s^2", 0.0, 1e5,
           "k_psiP (k_delta2): heading gain, Eq. 19")
      .add(p + "k_psi", &gains.k_psi, "1/s", 0.0, 100.0,
           "k_psi: direct heading term on the sprocket speeds, Eq. 24-25")
      .add(p + "model_mass_kg", &model_mass_kg, "kg", 1.0, 1e5, "M used in Eq. 18")
      .add(p + "model_inertia_kg_m2", &model_inertia_kg_m2, "kg m^2", 0.01, 1e7,
           "I used in Eq. 19 (paper presets: 5988, physical: 19.1)")
      .add(p + "max_sprocket_rad_s", &max_sprocket_rad_s, "rad/s", 0.01, 1000.0,
           "sprocket speed limit; both sides scale together above it")
      .add(p + "max_slip", &max_slip, "-", 0.0, 0.99, "upper clamp of the desired track slips")
      .add(p + "integral_force_limit_n", &integral_force_limit_n, "N", 0.0, 1e6,
           "limit of the integral's share M k_vI int e_v of F_sigma");
}

void ControllerParams::validate() const {
  using tp::params::require;
  const double values[] = {gains.k_v_p,           gains.k_v_i,        gains.k_psi_d,
                           gains.k_psi_p,         gains.k_psi,        model_mass_kg,
                           model_inertia_kg_m2,   max_sprocket_rad_s, max_slip,
                           integral_force_limit_n};
  for (double v : values) require(std::isfinite(v), "control: a parameter is not finite");
  require(gains.k_v_p >= 0 && gains.k_v_i >= 0 && gains.k_psi_d >= 0 && gains.k_psi_p >= 0 &&
              gains.k_psi >= 0,
          "control: gains must be >= 0 (Eq. 14-15 need positive constants)");
  require(model_mass_kg > 0, "control: model_mass_kg must be > 0");
  require(model_inertia_kg_m2 > 0, "control: model_inertia_kg_m2 must be > 0");
  require(max_sprocket_rad_s > 0, "control: max_sprocket_rad_s must be > 0");
  require(max_slip >= 0 && max_slip < 1,
          "control: max_slip must be in [0, 1) (Eq. 24-25 divide by 1 - i)");
  require(integral_force_limit_n >= 0, "control: integral_force_limit_n must be >= 0");
}

TrackSpeedController::TrackSpeedController(const ControllerParams& params,
                                           const tp::vehicle::VehicleParams& vehicle,
                                           SlipCurve curve)
    : params_(params),
      half_gauge_m_(vehicle.half_gauge_m),
      sprocket_radius_m_(vehicle.sprocket_radius_m),
      curve_(std::move(curve)) {
  using tp::params::require;
  params_.validate();
  require(std::isfinite(half_gauge_m_) && half_gauge_m_ > 0,
          "control: vehicle half_gauge_m must be > 0");
  require(std::isfinite(sprocket_radius_m_) && sprocket_radius_m_ > 0,
          "control: vehicle sprocket_radius_m must be > 0");
  require(curve_.min_force_n() <= 0 && curve_.max_force_n() > 0,
          "control: the slip curve must contain zero net force (steady running) and positive "
          "forces; it spans [" +
              std::to_string(curve_.min_force_n()) + ", " + std::to_string(curve_.max_force_n()) +
              "] N");
  require(curve_.zero_force_slip() < params_.max_slip,
          "control: the curve's zero-force slip " + std::to_string(curve_.zero_force_slip()) +
              " is not below max_slip " + std::to_string(params_.max_slip));
}

double TrackSpeedController::clamp_integral(double integral_m) const {
  const double k = params_.model_mass_kg * params_.gains.k_v_i;  // N per m of integral
  if (k <= 0) return 0.0;  // no integral action: keep the state at zero
  const double lim = params_.integral_force_limit_n / k;
  return std::clamp(integral_m, -lim, lim);
}

ControlOutput TrackSpeedController::compute(const ControlInputs& in, double e_v, double e_psi,
                                            double edot_psi, double integral_m,
                                            int* sigma_limit_dir) const {
  const ControlGains& g = params_.gains;
  const double b = half_gauge_m_;
  const double r = sprocket_radius_m_;
  ControlOutput out;
  out.e_v_m_s = e_v;
  out.e_psi_rad = e_psi;

  // Eq. 18-19.
  const double f_sigma_raw = params_.model_mass_kg * (g.k_v_p * e_v + g.k_v_i * integral_m);
  const double f_delta_raw =
      -(params_.model_inertia_kg_m2 / b) * (g.k_psi_d * edot_psi + g.k_psi_p * e_psi);

  // Each track's net force must stay in [fmin, fmax]/2 (the curve is the total of two tracks).
  // Heading first: |F_delta| <= (fmax - fmin)/2, then F_sigma in [fmin + |F_delta|, fmax -
  // |F_delta|].
  const double fmin = curve_.min_force_n();
  const double fmax = curve_.max_force_n();
  const double delta_lim = 0.5 * (fmax - fmin);
  const double f_delta = std::clamp(f_delta_raw, -delta_lim, delta_lim);
  const double sigma_lo = fmin + std::abs(f_delta);
  const double sigma_hi = fmax - std::abs(f_delta);
  const double f_sigma = std::clamp(f_sigma_raw, sigma_lo, sigma_hi);
  *sigma_limit_dir = f_sigma_raw > sigma_hi ? 1 : (f_sigma_raw < sigma_lo ? -1 : 0);
  out.force_limited = f_delta != f_delta_raw || f_sigma != f_sigma_raw;
  out.f_sigma_n = f_sigma;
  out.f_delta_n = f_delta;

  // Eq. 20-21.
  out.f_left_n = 0.5 * (f_sigma + f_delta);
  out.f_right_n = 0.5 * (f_sigma - f_delta);

  // Desired slips from the curve, read at twice the per-track force; a track running backwards
  // needs the opposite slip sign for the same forward force.
  const double ground_left = in.v_d_m_s - b * in.psi_rate_d_rad_s;
  const double ground_right = in.v_d_m_s + b * in.psi_rate_d_rad_s;
  auto desired_slip = [&](double ground_m_s, double force_n) {
    const double dir = ground_m_s >= 0 ? 1.0 : -1.0;
    const SlipLookup s = curve_.slip_for_total_force(2.0 * dir * force_n);
    if (s.clamped || s.slip > params_.max_slip) out.slip_clamped = true;
    return std::min(s.slip, params_.max_slip);
  };
  out.slip_left_d = desired_slip(ground_left, out.f_left_n);
  out.slip_right_d = desired_slip(ground_right, out.f_right_n);

  // Eq. 24-25.
  double left = ground_left / (r * (1.0 - out.slip_left_d)) - g.k_psi * e_psi;
  double right = ground_right / (r * (1.0 - out.slip_right_d)) + g.k_psi * e_psi;
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > params_.max_sprocket_rad_s) {
    const double scale = params_.max_sprocket_rad_s / peak;
    left *= scale;
    right *= scale;
    out.speed_limited = true;
  }
  out.left_rad_s = left;
  out.right_rad_s = right;
  out.saturated = out.force_limited || out.slip_clamped || out.speed_limited;
  return out;
}

ControlOutput TrackSpeedController::update(const ControlInputs& in, double dt_s) {
  const std::string bad = check_inputs(in);
  if (!bad.empty()) return invalid(bad);
  if (!std::isfinite(dt_s) || dt_s <= 0) {
    std::ostringstream s;
    s << "control: dt_s " << dt_s << " must be finite and > 0";
    return invalid(s.str());
  }

  const double e_v = in.v_d_m_s - in.v_m_s;                        // Eq. 12
  const double e_psi = wrap_angle_rad(in.psi_d_rad - in.psi_rad);  // Eq. 13
  const double edot_psi = in.psi_rate_d_rad_s - in.yaw_rate_rad_s;

  // Conditional integration: the integral advances only if the output with the integral as it
  // stands is not already in a limit that this step's error would push further into.
  int sigma_dir = 0;
  ControlOutput out = compute(in, e_v, e_psi, edot_psi, integral_m_, &sigma_dir);
  const double forward = in.v_d_m_s >= 0 ? 1.0 : -1.0;
  const bool pushes_force = sigma_dir != 0 && sigma_dir * e_v > 0;
  const bool pushes_speed = out.speed_limited && forward * e_v > 0;
  if (!pushes_force && !pushes_speed) {
    const double advanced = clamp_integral(integral_m_ + e_v * dt_s);
    if (advanced != integral_m_) {
      integral_m_ = advanced;
      out = compute(in, e_v, e_psi, edot_psi, integral_m_, &sigma_dir);
    }
  }
  return out;
}

}  // namespace tp::control
