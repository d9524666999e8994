// tp::estimation — parameters of the track-odometry EKF (TrackEkf).
//
// Hong et al. list "an Extended Kalman filter algorithm to reduce sonar noise" as future work; this
// filter fuses the track encoders and the fibre-optic rate gyro with absolute pose fixes (vision on
// the test bed, USBL/LBL at sea). Noise terms are continuous-time densities so that they do not
// depend on the rate the inputs happen to arrive at; only the gyro noise is per sample.
#pragma once

#include <string>

#include "params/params.hpp"

namespace tp::estimation {

struct EkfParams {
  // --- process noise (continuous-time densities) -------------------------------------------
  /// White noise on each measured sprocket speed: encoder quantisation and the short-term slip
  /// fluctuation that the slip random walk is too slow to follow.
  double track_speed_noise_density = 0.02;  ///< (rad/s)/sqrt(Hz)
  /// Sideways velocity in the body frame: the riser/hose drags the vehicle across its tracks.
  double lateral_velocity_noise_density = 0.01;  ///< (m/s)/sqrt(Hz)
  /// Yaw disturbance the track kinematics do not explain (hose torque, soil berms).
  double yaw_rate_noise_density = 0.002;  ///< (rad/s)/sqrt(Hz)
  double slip_random_walk = 0.01;         ///< 1/sqrt(s): how fast the soil changes the slip
  double gyro_bias_random_walk = 1e-5;    ///< (rad/s)/sqrt(s)
  // --- measurement noise --------------------------------------------------------------------
  double gyro_noise_std_rad_s = 0.002;  ///< white noise of one gyro sample [rad/s]
  /// The gyro is fused as its mean over this window against the mean sprocket speeds over the
  /// same window (see gyro_update); 0 fuses every sample [s].
  double gyro_window_s = 0.1;
  // --- initial state and covariance ---------------------------------------------------------
  /// Fig. 11: the net track force is zero at about 3 % slip, so a vehicle that moves slips more.
  double initial_slip = 0.03;
  double initial_slip_std = 0.2;
  double initial_gyro_bias_std_rad_s = 0.02;
  bool estimate_slips = true;  ///< false: slips stay at initial_slip (no variance, never updated)
  double slip_min = -0.5;      ///< estimated slips are clamped to [slip_min, slip_max]
  double slip_max = 0.9;
  // --- gating -------------------------------------------------------------------------------
  /// Probability mass of the chi-square (3 dof) gate on the pose-fix NIS; 1 disables the gate.
  double gate_probability = 0.999;
  /// After this many consecutive gated fixes whose innovations agree with each other (the vehicle
  /// really is somewhere else), the pose is re-initialised at the latest fix.
  int gate_max_consecutive_rejects = 5;
  // --- history (late fixes are applied at their capture time) -------------------------------
  double history_s = 10.0;         ///< inputs older than this (behind the newest) are dropped [s]
  int history_max_events = 50000;  ///< hard bound on the stored inputs
  // --- integration and input sanity ---------------------------------------------------------
  double max_step_s = 0.02;              ///< longest single prediction step [s]
  double track_timeout_s = 0.5;          ///< held sprocket speeds older than this count as zero [s]
  double max_track_speed_rad_s = 200.0;  ///< larger sprocket speeds are rejected as invalid
  double max_gyro_rate_rad_s = 10.0;     ///< larger gyro rates are rejected as invalid
  // --- validity -----------------------------------------------------------------------------
  /// The estimate becomes invalid when no fix was accepted for fix_timeout_s OR the position
  /// standard deviation (largest axis) exceeds valid_max_position_std_m: dead reckoning on the
  /// tracks and gyro is trusted for fix_timeout_s at most (then guidance holds the vehicle).
  double fix_timeout_s = 5.0;
  double valid_max_position_std_m = 0.5;
  /// Position standard deviation is capped here so the covariance stays finite forever [m].
  double max_position_std_m = 1000.0;

  void declare(tp::params::Registry& r, const std::string& prefix = "fusion.");
  /// Throws tp::params::ParamError naming the contradiction.
  void validate() const;
  /// The NIS threshold of the pose-fix gate (chi-square, 3 dof, gate_probability); +inf when
  /// the gate is disabled.
  double gate_threshold() const;
};

/// Inverse CDF of the chi-square distribution with 3 degrees of freedom.
/// p in [0, 1); returns +inf for p >= 1 and 0 for p <= 0 (or NaN p).
double chi_square_3dof_quantile(double p);

}  // namespace tp::estimation
