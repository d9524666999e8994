#include "estimation/ekf_params.hpp"

#include <cmath>
#include <limits>

namespace tp::estimation {

void EkfParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "track_speed_noise_density", &track_speed_noise_density, "(rad/s)/sqrt(Hz)", 0.0, 100.0,
        "white noise on each measured sprocket speed")
      .add(p + "lateral_velocity_noise_density", &lateral_velocity_noise_density, "(m/s)/sqrt(Hz)",
           0.0, 10.0, "sideways body velocity noise (hose drag)")
      .add(p + "yaw_rate_noise_density", &yaw_rate_noise_density, "(rad/s)/sqrt(Hz)", 0.0, 10.0,
           "yaw disturbance not explained by the track kinematics")
      .add(p + "slip_random_walk", &slip_random_walk, "1/sqrt(s)", 0.0, 10.0,
           "random walk of each track slip")
      .add(p + "gyro_bias_random_walk", &gyro_bias_random_walk, "(rad/s)/sqrt(s)", 0.0, 1.0,
           "random walk of the gyro bias")
      .add(p + "gyro_noise_std_rad_s", &gyro_noise_std_rad_s, "rad/s", 1e-9, 10.0,
           "white noise of one gyro sample")
      .add(p + "gyro_window_s", &gyro_window_s, "s", 0.0, 5.0,
           "the gyro is fused as its mean over this window (0: every sample)")
      .add(p + "initial_slip", &initial_slip, "-", -1.0, 0.99,
           "slip of both tracks before any estimate")
      .add(p + "initial_slip_std", &initial_slip_std, "-", 0.0, 2.0,
           "initial standard deviation of each slip")
      .add(p + "initial_gyro_bias_std_rad_s", &initial_gyro_bias_std_rad_s, "rad/s", 0.0, 1.0,
           "initial standard deviation of the gyro bias")
      .add(p + "estimate_slips", &estimate_slips, "estimate the track slips (else fixed)")
      .add(p + "slip_min", &slip_min, "-", -1.0, 0.99, "lower clamp of the estimated slips")
      .add(p + "slip_max", &slip_max, "-", -1.0, 0.99, "upper clamp of the estimated slips")
      .add(p + "gate_probability", &gate_probability, "-", 0.5, 1.0,
           "chi-square (3 dof) gate on the pose-fix NIS; 1 disables it")
      .add(p + "gate_max_consecutive_rejects", &gate_max_consecutive_rejects, "-", 1, 20,
           "consistent consecutive gated fixes that re-initialise the pose")
      .add(p + "history_s", &history_s, "s", 0.1, 120.0,
           "how far back a late input is still applied")
      .add(p + "history_max_events", &history_max_events, "-", 10, 1000000,
           "hard bound on the stored inputs")
      .add(p + "max_step_s", &max_step_s, "s", 1e-4, 1.0, "longest single prediction step")
      .add(p + "track_timeout_s", &track_timeout_s, "s", 0.01, 60.0,
           "held sprocket speeds older than this count as zero")
      .add(p + "max_track_speed_rad_s", &max_track_speed_rad_s, "rad/s", 1.0, 1e4,
           "sprocket speeds above this are rejected")
      .add(p + "max_gyro_rate_rad_s", &max_gyro_rate_rad_s, "rad/s", 0.1, 100.0,
           "gyro rates above this are rejected")
      .add(p + "fix_timeout_s", &fix_timeout_s, "s", 0.0, 3600.0,
           "time without fixes after which the estimate is invalid (dead reckoning limit)")
      .add(p + "valid_max_position_std_m", &valid_max_position_std_m, "m", 1e-3, 1e4,
           "position std beyond which the estimate is invalid")
      .add(p + "max_position_std_m", &max_position_std_m, "m", 1.0, 1e6,
           "cap on the position standard deviation");
}

void EkfParams::validate() const {
  using tp::params::require;
  require(slip_min < slip_max, "fusion: slip_min must be below slip_max");
  require(slip_max < 1.0, "fusion: slip_max must be below 1 (a track at slip 1 does not move)");
  require(initial_slip >= slip_min && initial_slip <= slip_max,
          "fusion: initial_slip lies outside [slip_min, slip_max]");
  require(valid_max_position_std_m < max_position_std_m,
          "fusion: valid_max_position_std_m must be below max_position_std_m (the cap), or the "
          "estimate could never become invalid");
  require(max_step_s < history_s, "fusion: max_step_s must be shorter than history_s");
  require(gyro_window_s < history_s, "fusion: gyro_window_s must be shorter than history_s");
  require(gyro_noise_std_rad_s > 0, "fusion: gyro_noise_std_rad_s must be positive");
}

double EkfParams::gate_threshold() const {
  return chi_square_3dof_quantile(gate_probability);
}

namespace {
// CDF of chi-square with 3 dof: erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2).
double chi_square_3dof_cdf(double x) {
  if (x <= 0) {
    return 0.0;
  }
  constexpr double kPi = 3.14159265358979323846;
  return std::erf(std::sqrt(0.5 * x)) - std::sqrt(2.0 * x / kPi) * std::exp(-0.5 * x);
}
}  // namespace

double chi_square_3dof_quantile(double p) {
  if (!(p > 0)) {
    return 0.0;
  }
  if (p >= 1) {
    return std::numeric_limits<double>::infinity();
  }
  // The CDF is monotone; bisection to machine precision is fast enough for a parameter.
  double lo = 0, hi = 1;
  while (chi_square_3dof_cdf(hi) < p && hi < 1e4) {
    hi *= 2;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_3dof_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace tp::estimation
