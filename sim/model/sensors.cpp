#include "sim/model/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tp::sim {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

using tp::params::require;

// Distinct, well-mixed seeds per sensor from one user seed (splitmix64 finaliser).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

tp::time::Nanos period_ns(double rate_hz) {
  return std::max<tp::time::Nanos>(1, std::llround(1e9 / rate_hz));
}

// Standard normal from two uniforms (Box-Muller), so the sequence does not depend on a standard
// library's normal_distribution and is the same on every toolchain for the same seed.
double gaussian(std::mt19937_64& g) {
  const double u1 = (static_cast<double>(g() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(g() >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

double uniform01(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

}  // namespace

void SensorParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "encoder.counts_per_rev", &encoder_counts_per_rev, "counts", 1, 1 << 30,
        "encoder counts per sprocket revolution")
      .add(p + "encoder.rate_hz", &encoder_rate_hz, "Hz", 0.1, 10000.0, "encoder sample rate")
      .add(p + "gyro.rate_hz", &gyro_rate_hz, "Hz", 0.1, 10000.0, "rate gyro sample rate")
      .add(p + "gyro.noise_std_rad_s", &gyro_noise_std_rad_s, "rad/s", 0.0, 1.0,
           "gyro white noise, standard deviation of one sample")
      .add(p + "gyro.bias_rad_s", &gyro_bias_rad_s, "rad/s", -1.0, 1.0, "gyro constant bias")
      .add(p + "gyro.bias_walk_rad_s_sqrt_s", &gyro_bias_walk_rad_s_sqrt_s, "rad/s/sqrt(s)", 0.0,
           1.0, "gyro bias random walk density")
      .add(p + "fix.rate_hz", &fix_rate_hz, "Hz", 0.01, 1000.0, "absolute pose fix rate")
      .add(p + "fix.latency_s", &fix_latency_s, "s", 0.0, 60.0,
           "delay from capture to availability of a fix")
      .add(p + "fix.position_std_m", &fix_position_std_m, "m", 0.0, 100.0,
           "fix position noise per axis (standard deviation)")
      .add(p + "fix.yaw_std_rad", &fix_yaw_std_rad, "rad", 0.0, 3.0,
           "fix yaw noise (standard deviation)")
      .add(p + "fix.dropout_probability", &fix_dropout_probability, "-", 0.0, 1.0,
           "chance that any one fix is lost")
      .add(p + "fix.dropout_start_s", &fix_dropout_start_s, "s", 0.0, 1e9,
           "start of a window without fixes (stamp clock)")
      .add(p + "fix.dropout_duration_s", &fix_dropout_duration_s, "s", 0.0, 1e9,
           "length of that window (0 = none)")
      .add(p + "seed", &seed, "-", 0, 2147483647, "random seed of all sensor noise");
}

void SensorParams::validate() const {
  require(encoder_counts_per_rev > 0, "sensors: encoder.counts_per_rev must be > 0");
  require(std::isfinite(encoder_rate_hz) && encoder_rate_hz > 0,
          "sensors: encoder.rate_hz must be > 0");
  require(std::isfinite(gyro_rate_hz) && gyro_rate_hz > 0, "sensors: gyro.rate_hz must be > 0");
  require(std::isfinite(gyro_noise_std_rad_s) && gyro_noise_std_rad_s >= 0,
          "sensors: gyro.noise_std_rad_s must be >= 0");
  require(std::isfinite(gyro_bias_rad_s), "sensors: gyro.bias_rad_s must be finite");
  require(std::isfinite(gyro_bias_walk_rad_s_sqrt_s) && gyro_bias_walk_rad_s_sqrt_s >= 0,
          "sensors: gyro.bias_walk_rad_s_sqrt_s must be >= 0");
  require(std::isfinite(fix_rate_hz) && fix_rate_hz > 0, "sensors: fix.rate_hz must be > 0");
  require(std::isfinite(fix_latency_s) && fix_latency_s >= 0,
          "sensors: fix.latency_s must be >= 0");
  require(std::isfinite(fix_position_std_m) && fix_position_std_m >= 0,
          "sensors: fix.position_std_m must be >= 0");
  require(std::isfinite(fix_yaw_std_rad) && fix_yaw_std_rad >= 0,
          "sensors: fix.yaw_std_rad must be >= 0");
  require(std::isfinite(fix_dropout_probability) && fix_dropout_probability >= 0 &&
              fix_dropout_probability < 1,
          "sensors: fix.dropout_probability must be in [0, 1): at 1 no fix would ever arrive");
  require(std::isfinite(fix_dropout_start_s) && fix_dropout_start_s >= 0 &&
              std::isfinite(fix_dropout_duration_s) && fix_dropout_duration_s >= 0,
          "sensors: fix.dropout_start_s and fix.dropout_duration_s must be >= 0");
  require(seed >= 0, "sensors: seed must be >= 0");
}

SensorModel::SensorModel(const SensorParams& p) : p_(p) {
  p_.validate();
  enc_period_ = period_ns(p_.encoder_rate_hz);
  gyro_period_ = period_ns(p_.gyro_rate_hz);
  fix_period_ = period_ns(p_.fix_rate_hz);
  reset();
}

void SensorModel::reset() {
  const auto s = static_cast<std::uint64_t>(p_.seed);
  gyro_rng_.seed(mix(2 * s + 1));
  fix_rng_.seed(mix(2 * s + 2));
  started_ = false;
  gyro_walk_rad_s_ = 0;
  pending_.clear();
}

std::int64_t SensorModel::counts(double angle_rad) const {
  return static_cast<std::int64_t>(std::floor(angle_rad / kTwoPi * p_.encoder_counts_per_rev));
}

SensorOutputs SensorModel::update(tp::time::Nanos t_ns, const PlantState& s) {
  SensorOutputs out;
  if (started_ && t_ns < last_t_) {
    throw std::invalid_argument("SensorModel::update: time went backwards");
  }
  if (!started_) {
    started_ = true;
    last_t_ = enc_last_t_ = gyro_last_t_ = t_ns;
    enc_due_ = t_ns + enc_period_;
    gyro_due_ = t_ns + gyro_period_;
    fix_due_ = t_ns + fix_period_;
    enc_last_l_ = counts(s.left_angle_rad);
    enc_last_r_ = counts(s.right_angle_rad);
    return out;
  }
  last_t_ = t_ns;
  // A late feed gives one sample stamped at the feed, then the schedule resumes on its grid.
  auto advance = [t_ns](tp::time::Nanos& due, tp::time::Nanos period) {
    while (due <= t_ns) due += period;
  };

  if (t_ns >= enc_due_) {
    EncoderSample e;
    e.stamp_ns = t_ns;
    e.left_counts = counts(s.left_angle_rad);
    e.right_counts = counts(s.right_angle_rad);
    const double dt = tp::time::to_seconds(t_ns - enc_last_t_);
    const double rad_per_count = kTwoPi / p_.encoder_counts_per_rev;
    e.left_rad_s = static_cast<double>(e.left_counts - enc_last_l_) * rad_per_count / dt;
    e.right_rad_s = static_cast<double>(e.right_counts - enc_last_r_) * rad_per_count / dt;
    enc_last_t_ = t_ns;
    enc_last_l_ = e.left_counts;
    enc_last_r_ = e.right_counts;
    out.encoders.push_back(e);
    advance(enc_due_, enc_period_);
  }

  if (t_ns >= gyro_due_) {
    const double dt = tp::time::to_seconds(t_ns - gyro_last_t_);
    gyro_walk_rad_s_ += p_.gyro_bias_walk_rad_s_sqrt_s * std::sqrt(dt) * gaussian(gyro_rng_);
    GyroSample g;
    g.stamp_ns = t_ns;
    g.rate_rad_s = s.yaw_rate_rad_s + p_.gyro_bias_rad_s + gyro_walk_rad_s_ +
                   p_.gyro_noise_std_rad_s * gaussian(gyro_rng_);
    gyro_last_t_ = t_ns;
    out.gyros.push_back(g);
    advance(gyro_due_, gyro_period_);
  }

  if (t_ns >= fix_due_) {
    // Draw every number whether or not the fix is dropped, so dropouts do not shift the noise.
    const double nx = gaussian(fix_rng_), ny = gaussian(fix_rng_), nyaw = gaussian(fix_rng_);
    const double u = uniform01(fix_rng_);
    const double t_s = tp::time::to_seconds(t_ns);
    const bool in_window = p_.fix_dropout_duration_s > 0 && t_s >= p_.fix_dropout_start_s &&
                           t_s < p_.fix_dropout_start_s + p_.fix_dropout_duration_s;
    if (!in_window && u >= p_.fix_dropout_probability) {
      FixSample f;
      f.capture_stamp_ns = t_ns;
      f.available_at_ns = t_ns + tp::time::from_seconds(p_.fix_latency_s);
      f.x_m = s.x_m + p_.fix_position_std_m * nx;
      f.y_m = s.y_m + p_.fix_position_std_m * ny;
      f.yaw_rad = wrap_angle_rad(s.yaw_rad + p_.fix_yaw_std_rad * nyaw);
      const double vp = p_.fix_position_std_m * p_.fix_position_std_m;
      f.cov = {vp, 0, 0, 0, vp, 0, 0, 0, p_.fix_yaw_std_rad * p_.fix_yaw_std_rad};
      pending_.push_back(f);
    }
    advance(fix_due_, fix_period_);
  }
  while (!pending_.empty() && pending_.front().available_at_ns <= t_ns) {
    out.fixes.push_back(pending_.front());
    pending_.pop_front();
  }
  return out;
}

}  // namespace tp::sim
