// tp::estimation — process and measurement models of the track-odometry EKF.
//
// Hong et al., Eq. 4-5 solved for the body rates (tp::vehicle::rates_from_tracks):
//   v   = r (w_L (1 - i_L) + w_R (1 - i_R)) / 2,
//   psidot = r (w_R (1 - i_R) - w_L (1 - i_L)) / (2 b),
// with the measured sprocket speeds w_L, w_R as inputs and the slips i_L, i_R as states, so the
// rate gyro (z = psidot + bias) observes the slip difference and the pose fixes the slip sum.
// State x = [x_m, y_m, yaw_rad, slip_left, slip_right, gyro_bias_rad_s] in the world frame
// (x along the bed, y across, yaw CCW from +x, wrapped to (-pi, pi]).
#pragma once

#include <Eigen/Dense>

#include "estimation/ekf_params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::estimation {

enum StateIndex : int { kX = 0, kY = 1, kYaw = 2, kSlipLeft = 3, kSlipRight = 4, kGyroBias = 5 };
inline constexpr int kStateSize = 6;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;
using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;

/// Angle wrapped to (-pi, pi] [rad]; non-finite input gives 0 (never propagated).
double wrap_angle(double a_rad);

/// Body forward speed [m/s] and yaw rate [rad/s] of state `x` driven by sprocket speeds [rad/s].
double kinematic_speed(const StateVector& x, double left_rad_s, double right_rad_s,
                       const tp::vehicle::VehicleParams& v);
double kinematic_yaw_rate(const StateVector& x, double left_rad_s, double right_rad_s,
                          const tp::vehicle::VehicleParams& v);

/// One prediction step of length dt_s [s] with sprocket speeds held constant. The position is
/// advanced along the mid-step heading (second order in dt). Returns the new state and sets
/// `*jacobian` (d x_new / d x) when not null.
StateVector propagate(const StateVector& x, double left_rad_s, double right_rad_s, double dt_s,
                      const tp::vehicle::VehicleParams& v, StateMatrix* jacobian = nullptr);

/// Discrete process noise of one step (first order in dt): sprocket-speed noise through the
/// kinematics, lateral (hose) velocity, yaw disturbance, slip and bias random walks. Slip terms
/// are zero when p.estimate_slips is false.
StateMatrix process_noise(const StateVector& x, double dt_s, const tp::vehicle::VehicleParams& v,
                          const EkfParams& p);

/// EKF prediction of (x, P) over dt_s [s]; P stays symmetric.
void predict(StateVector& x, StateMatrix& P, double left_rad_s, double right_rad_s, double dt_s,
             const tp::vehicle::VehicleParams& v, const EkfParams& p);

/// Innovation of an absolute pose fix z = [x_m, y_m, yaw_rad] with covariance R (yaw wrapped).
struct PoseInnovation {
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();     ///< z - h(x), yaw component wrapped [m, m, rad]
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();  ///< H P H^T + R
  double nis = 0;                                   ///< nu^T S^-1 nu (chi-square, 3 dof)
};
PoseInnovation pose_innovation(const StateVector& x, const StateMatrix& P, const Eigen::Vector3d& z,
                               const Eigen::Matrix3d& R);

/// Joseph-form update with a pose fix; slips are clamped to [slip_min, slip_max] and the yaw
/// wrapped afterwards. `innov` must come from pose_innovation on the same (x, P).
void pose_update(StateVector& x, StateMatrix& P, const PoseInnovation& innov,
                 const Eigen::Matrix3d& R, const EkfParams& p);

/// Joseph-form update with the gyro averaged over a window: z = mean gyro rate [rad/s] against
/// psidot(x, mean sprocket speeds) + bias, with variance `variance_rad2_s2` (gyro_variance()).
/// Averaging matters: the Jacobian d psidot / d slip is proportional to the sprocket speeds, so
/// with single noisy samples the encoder noise in H correlates with the same noise in the
/// innovation and pumps both slips upwards (bias ~ noise variance / innovation variance).
/// Returns the innovation [rad/s].
double gyro_update(StateVector& x, StateMatrix& P, double rate_rad_s, double left_rad_s,
                   double right_rad_s, double variance_rad2_s2, const tp::vehicle::VehicleParams& v,
                   const EkfParams& p);

/// Variance [(rad/s)^2] of the mean of `samples` gyro samples against the kinematic yaw rate of
/// sprocket speeds averaged over `window_s` [s]: gyro_noise_std^2 / samples plus the sprocket
/// noise density^2 / window through d psidot / d w. window_s <= 0 counts the held speeds as
/// exact (only the gyro noise).
double gyro_variance(const StateVector& x, int samples, double window_s,
                     const tp::vehicle::VehicleParams& v, const EkfParams& p);

/// Initial covariance: pose block R, slips initial_slip_std^2 (0 when not estimated), bias
/// initial_gyro_bias_std_rad_s^2.
StateMatrix initial_covariance(const Eigen::Matrix3d& R, const EkfParams& p);

/// Scales rows/columns of P (P <- D P D, so P stays positive definite) so that no standard
/// deviation exceeds its cap: position max_position_std_m, yaw pi, slips initial_slip_std,
/// bias initial_gyro_bias_std_rad_s.
void cap_covariance(StateMatrix& P, const EkfParams& p);

}  // namespace tp::estimation
