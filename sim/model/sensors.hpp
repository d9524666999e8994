// tp::sim::SensorModel — the vehicle's sensors as the plant would be seen by the hardware side:
// two sprocket encoders (quantised counts), a fibre-optic rate gyro (white noise, constant bias,
// bias random walk) and an absolute pose fix (overhead camera at the test bed, acoustic USBL/LBL
// at sea) with noise, latency and dropouts. Deterministic for a given seed: each sensor draws from
// its own generator seeded from `seed`, so changing one sensor's rate leaves the others' noise.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "params/params.hpp"
#include "sim/model/plant.hpp"
#include "time/clock.hpp"

namespace tp::sim {

struct SensorParams {
  int encoder_counts_per_rev = 81920;  ///< counts per sprocket revolution (1024 lines x4 x20:1)
  double encoder_rate_hz = 100.0;
  double gyro_rate_hz = 100.0;
  double gyro_noise_std_rad_s = 1e-3;         ///< white noise, standard deviation per sample
  double gyro_bias_rad_s = 5e-4;              ///< constant bias
  double gyro_bias_walk_rad_s_sqrt_s = 1e-5;  ///< bias random walk density
  double fix_rate_hz = 10.0;
  double fix_latency_s = 0.1;        ///< capture to availability
  double fix_position_std_m = 0.01;  ///< per axis
  double fix_yaw_std_rad = 0.02;
  double fix_dropout_probability = 0.0;  ///< each fix is lost independently with this chance
  double fix_dropout_start_s = 0.0;      ///< a window of lost fixes, on the stamp clock
  double fix_dropout_duration_s = 0.0;   ///< 0 = no window
  int seed = 1;

  void declare(tp::params::Registry& r, const std::string& prefix = "sensors.");
  void validate() const;
};

struct EncoderSample {
  tp::time::Nanos stamp_ns = 0;
  std::int64_t left_counts = 0, right_counts = 0;  ///< cumulative, quantised
  double left_rad_s = 0, right_rad_s = 0;          ///< from count differences over the interval
};

struct GyroSample {
  tp::time::Nanos stamp_ns = 0;
  double rate_rad_s = 0;  ///< measured yaw rate, CCW positive
};

struct FixSample {
  tp::time::Nanos capture_stamp_ns = 0;  ///< when the pose was true
  tp::time::Nanos available_at_ns = 0;   ///< capture + latency: when a consumer may see it
  double x_m = 0, y_m = 0, yaw_rad = 0;  ///< world frame; yaw wrapped to (-pi, pi]
  std::array<double, 9> cov{};           ///< 3x3 row-major covariance of (x, y, yaw)
};

struct SensorOutputs {
  std::vector<EncoderSample> encoders;
  std::vector<GyroSample> gyros;
  std::vector<FixSample> fixes;  ///< those whose available_at_ns has been reached
  bool empty() const { return encoders.empty() && gyros.empty() && fixes.empty(); }
};

class SensorModel {
 public:
  /// Validates `p` (throws tp::params::ParamError).
  explicit SensorModel(const SensorParams& p);

  /// Feed the plant state valid at `t_ns`, after each plant step; t_ns must not decrease
  /// (throws std::invalid_argument). The first call only starts the schedules. Returns the
  /// samples that fell due; each is stamped with t_ns (its sampling instant).
  SensorOutputs update(tp::time::Nanos t_ns, const PlantState& s);

  /// Back to the state after construction (same seed, same sequence).
  void reset();

  const SensorParams& params() const { return p_; }

 private:
  std::int64_t counts(double angle_rad) const;

  SensorParams p_;
  std::mt19937_64 gyro_rng_, fix_rng_;
  bool started_ = false;
  tp::time::Nanos last_t_ = 0;
  tp::time::Nanos enc_period_ = 0, gyro_period_ = 0, fix_period_ = 0;
  tp::time::Nanos enc_due_ = 0, gyro_due_ = 0, fix_due_ = 0;
  tp::time::Nanos enc_last_t_ = 0;
  tp::time::Nanos gyro_last_t_ = 0;
  std::int64_t enc_last_l_ = 0, enc_last_r_ = 0;
  double gyro_walk_rad_s_ = 0;
  std::deque<FixSample> pending_;
};

}  // namespace tp::sim
