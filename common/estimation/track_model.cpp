#include "estimation/track_model.hpp"
#include "math/angle.hpp"

#include <algorithm>
#include <cmath>

namespace tp::estimation {

namespace {
constexpr double kPi = 3.14159265358979323846;

template <int M>
void joseph_update(StateVector& x, StateMatrix& P, const Eigen::Matrix<double, M, kStateSize>& H,
                   const Eigen::Matrix<double, M, 1>& nu, const Eigen::Matrix<double, M, M>& S,
                   const Eigen::Matrix<double, M, M>& R, const EkfParams& p) {
  // K = P H^T S^-1, through a Cholesky solve (S is symmetric positive definite).
  const Eigen::Matrix<double, kStateSize, M> PHt = P * H.transpose();
  const Eigen::Matrix<double, kStateSize, M> K = S.llt().solve(PHt.transpose()).transpose();
  x += K * nu;
  const StateMatrix IKH = StateMatrix::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  x(kYaw) = wrap_angle(x(kYaw));
  x(kSlipLeft) = std::clamp(x(kSlipLeft), p.slip_min, p.slip_max);
  x(kSlipRight) = std::clamp(x(kSlipRight), p.slip_min, p.slip_max);
}
}  // namespace

double wrap_angle(double a) {
  if (!std::isfinite(a)) {
    return 0.0;
  }
  return tp::math::wrap_angle_rad(a);
}

double kinematic_speed(const StateVector& x, double wl, double wr,
                       const tp::vehicle::VehicleParams& v) {
  const double r = v.sprocket_radius_m;
  return 0.5 * r * (wl * (1.0 - x(kSlipLeft)) + wr * (1.0 - x(kSlipRight)));
}

double kinematic_yaw_rate(const StateVector& x, double wl, double wr,
                          const tp::vehicle::VehicleParams& v) {
  const double r = v.sprocket_radius_m;
  return r * (wr * (1.0 - x(kSlipRight)) - wl * (1.0 - x(kSlipLeft))) / (2.0 * v.half_gauge_m);
}

StateVector propagate(const StateVector& x, double wl, double wr, double dt,
                      const tp::vehicle::VehicleParams& v, StateMatrix* F) {
  const double r = v.sprocket_radius_m, b = v.half_gauge_m;
  const double speed = kinematic_speed(x, wl, wr, v);
  const double rate = kinematic_yaw_rate(x, wl, wr, v);
  const double yaw_mid = x(kYaw) + 0.5 * rate * dt;
  const double c = std::cos(yaw_mid), s = std::sin(yaw_mid);

  StateVector xn = x;
  xn(kX) += speed * dt * c;
  xn(kY) += speed * dt * s;
  xn(kYaw) = wrap_angle(x(kYaw) + rate * dt);

  if (F) {
    const double dv_dil = -0.5 * r * wl, dv_dir = -0.5 * r * wr;
    const double dw_dil = r * wl / (2.0 * b), dw_dir = -r * wr / (2.0 * b);
    F->setIdentity();
    (*F)(kX, kYaw) = -speed * dt * s;
    (*F)(kY, kYaw) = speed * dt * c;
    (*F)(kX, kSlipLeft) = dt * (dv_dil * c - speed * s * 0.5 * dt * dw_dil);
    (*F)(kX, kSlipRight) = dt * (dv_dir * c - speed * s * 0.5 * dt * dw_dir);
    (*F)(kY, kSlipLeft) = dt * (dv_dil * s + speed * c * 0.5 * dt * dw_dil);
    (*F)(kY, kSlipRight) = dt * (dv_dir * s + speed * c * 0.5 * dt * dw_dir);
    (*F)(kYaw, kSlipLeft) = dt * dw_dil;
    (*F)(kYaw, kSlipRight) = dt * dw_dir;
  }
  return xn;
}

StateMatrix process_noise(const StateVector& x, double dt, const tp::vehicle::VehicleParams& v,
                          const EkfParams& p) {
  const double r = v.sprocket_radius_m, b = v.half_gauge_m;
  const double c = std::cos(x(kYaw)), s = std::sin(x(kYaw));
  // Continuous-time input map of the two sprocket speeds.
  Eigen::Matrix<double, kStateSize, 2> G = Eigen::Matrix<double, kStateSize, 2>::Zero();
  const double dv_dwl = 0.5 * r * (1.0 - x(kSlipLeft)), dv_dwr = 0.5 * r * (1.0 - x(kSlipRight));
  G(kX, 0) = dv_dwl * c;
  G(kX, 1) = dv_dwr * c;
  G(kY, 0) = dv_dwl * s;
  G(kY, 1) = dv_dwr * s;
  G(kYaw, 0) = -r * (1.0 - x(kSlipLeft)) / (2.0 * b);
  G(kYaw, 1) = r * (1.0 - x(kSlipRight)) / (2.0 * b);
  const double qw = p.track_speed_noise_density * p.track_speed_noise_density;
  StateMatrix Q = qw * dt * G * G.transpose();

  // Lateral velocity along the body y axis (world direction [-sin, cos]).
  const double ql = p.lateral_velocity_noise_density * p.lateral_velocity_noise_density * dt;
  Q(kX, kX) += ql * s * s;
  Q(kY, kY) += ql * c * c;
  Q(kX, kY) -= ql * s * c;
  Q(kY, kX) -= ql * s * c;

  Q(kYaw, kYaw) += p.yaw_rate_noise_density * p.yaw_rate_noise_density * dt;
  if (p.estimate_slips) {
    Q(kSlipLeft, kSlipLeft) += p.slip_random_walk * p.slip_random_walk * dt;
    Q(kSlipRight, kSlipRight) += p.slip_random_walk * p.slip_random_walk * dt;
  }
  Q(kGyroBias, kGyroBias) += p.gyro_bias_random_walk * p.gyro_bias_random_walk * dt;
  return Q;
}

void predict(StateVector& x, StateMatrix& P, double wl, double wr, double dt,
             const tp::vehicle::VehicleParams& v, const EkfParams& p) {
  StateMatrix F;
  const StateMatrix Q = process_noise(x, dt, v, p);
  x = propagate(x, wl, wr, dt, v, &F);
  P = F * P * F.transpose() + Q;
  P = 0.5 * (P + P.transpose()).eval();
  cap_covariance(P, p);
}

PoseInnovation pose_innovation(const StateVector& x, const StateMatrix& P, const Eigen::Vector3d& z,
                               const Eigen::Matrix3d& R) {
  PoseInnovation in;
  in.nu = z - x.head<3>();
  in.nu(2) = wrap_angle(in.nu(2));
  in.S = P.topLeftCorner<3, 3>() + R;
  in.S = 0.5 * (in.S + in.S.transpose()).eval();
  in.nis = in.nu.dot(in.S.llt().solve(in.nu));
  return in;
}

void pose_update(StateVector& x, StateMatrix& P, const PoseInnovation& innov,
                 const Eigen::Matrix3d& R, const EkfParams& p) {
  Eigen::Matrix<double, 3, kStateSize> H = Eigen::Matrix<double, 3, kStateSize>::Zero();
  H.leftCols<3>().setIdentity();
  joseph_update<3>(x, P, H, innov.nu, innov.S, R, p);
}

double gyro_update(StateVector& x, StateMatrix& P, double rate, double wl, double wr,
                   double variance, const tp::vehicle::VehicleParams& v, const EkfParams& p) {
  const double r = v.sprocket_radius_m, b = v.half_gauge_m;
  Eigen::Matrix<double, 1, kStateSize> H = Eigen::Matrix<double, 1, kStateSize>::Zero();
  H(kSlipLeft) = r * wl / (2.0 * b);
  H(kSlipRight) = -r * wr / (2.0 * b);
  H(kGyroBias) = 1.0;
  Eigen::Matrix<double, 1, 1> nu, R, S;
  nu(0) = rate - (kinematic_yaw_rate(x, wl, wr, v) + x(kGyroBias));
  R(0) = variance;
  S = H * P * H.transpose() + R;
  joseph_update<1>(x, P, H, nu, S, R, p);
  return nu(0);
}

double gyro_variance(const StateVector& x, int samples, double window_s,
                     const tp::vehicle::VehicleParams& v, const EkfParams& p) {
  const double g = p.gyro_noise_std_rad_s * p.gyro_noise_std_rad_s / std::max(1, samples);
  if (!(window_s > 0)) {
    return g;
  }
  const double k = v.sprocket_radius_m / (2.0 * v.half_gauge_m);
  const double q = p.track_speed_noise_density * p.track_speed_noise_density / window_s;
  const double al = 1.0 - x(kSlipLeft), ar = 1.0 - x(kSlipRight);
  return g + q * k * k * (al * al + ar * ar);
}

StateMatrix initial_covariance(const Eigen::Matrix3d& R, const EkfParams& p) {
  StateMatrix P = StateMatrix::Zero();
  P.topLeftCorner<3, 3>() = 0.5 * (R + R.transpose());
  const double slip_var = p.estimate_slips ? p.initial_slip_std * p.initial_slip_std : 0.0;
  P(kSlipLeft, kSlipLeft) = slip_var;
  P(kSlipRight, kSlipRight) = slip_var;
  P(kGyroBias, kGyroBias) = p.initial_gyro_bias_std_rad_s * p.initial_gyro_bias_std_rad_s;
  return P;
}

void cap_covariance(StateMatrix& P, const EkfParams& p) {
  const double caps[kStateSize] = {
      p.max_position_std_m, p.max_position_std_m, kPi,
      p.initial_slip_std,   p.initial_slip_std,   p.initial_gyro_bias_std_rad_s};
  Eigen::Matrix<double, kStateSize, 1> d = Eigen::Matrix<double, kStateSize, 1>::Ones();
  bool any = false;
  for (int i = 0; i < kStateSize; ++i) {
    const double var = P(i, i), cap_var = caps[i] * caps[i];
    if (var > cap_var && var > 0) {
      d(i) = std::sqrt(cap_var / var);
      any = true;
    }
  }
  if (any) {
    P = d.asDiagonal() * P * d.asDiagonal();
  }
}

}  // namespace tp::estimation
