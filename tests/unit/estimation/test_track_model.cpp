#include <gtest/gtest.h>

#include <cmath>

#include "estimation/track_model.hpp"
#include "vehicle/kinematics.hpp"

namespace te = tp::estimation;
using te::StateMatrix;
using te::StateVector;

namespace {
constexpr double kPi = 3.14159265358979323846;

tp::vehicle::VehicleParams vehicle() {
  tp::vehicle::VehicleParams v;  // r = 0.05 m, b = 0.275 m
  return v;
}

StateVector state(double x, double y, double yaw, double il, double ir, double bias = 0) {
  StateVector s;
  s << x, y, yaw, il, ir, bias;
  return s;
}
}  // namespace

TEST(TrackModel, WrapAngle) {
  EXPECT_NEAR(te::wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(te::wrap_angle(-1.5 * kPi), 0.5 * kPi, 1e-12);
  EXPECT_DOUBLE_EQ(te::wrap_angle(-kPi), kPi);  // (-pi, pi]
  EXPECT_DOUBLE_EQ(te::wrap_angle(kPi), kPi);
  EXPECT_NEAR(te::wrap_angle(7.0), 7.0 - 2 * kPi, 1e-12);
  EXPECT_EQ(te::wrap_angle(std::nan("")), 0.0);
}

TEST(TrackModel, KinematicRatesMatchEq4And5) {
  const auto v = vehicle();
  const StateVector x = state(0, 0, 0, 0.1, 0.2);
  // v = 0.05 (2*0.9 + 2*0.8)/2 = 0.085; yaw rate = 0.05 (1.6 - 1.8) / 0.55 = -0.0181818...
  EXPECT_NEAR(te::kinematic_speed(x, 2.0, 2.0, v), 0.085, 1e-12);
  EXPECT_NEAR(te::kinematic_yaw_rate(x, 2.0, 2.0, v), -0.01 / 0.55, 1e-12);
  const auto rates = tp::vehicle::rates_from_tracks(1.3, 2.7, 0.05, 0.3, v);
  const StateVector x2 = state(0, 0, 0, 0.05, 0.3);
  EXPECT_NEAR(te::kinematic_speed(x2, 1.3, 2.7, v), rates.v_m_s, 1e-12);
  EXPECT_NEAR(te::kinematic_yaw_rate(x2, 1.3, 2.7, v), rates.yaw_rate_rad_s, 1e-12);
}

TEST(TrackModel, PropagateStraightNorth) {
  // yaw pi/2, both tracks 2 rad/s at 10 % slip: v = 0.09 m/s, 0.5 s -> +0.045 m along y.
  const StateVector xn = te::propagate(state(1, 2, kPi / 2, 0.1, 0.1, 0.01), 2, 2, 0.5, vehicle());
  EXPECT_NEAR(xn(te::kX), 1.0, 1e-12);
  EXPECT_NEAR(xn(te::kY), 2.045, 1e-12);
  EXPECT_NEAR(xn(te::kYaw), kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(xn(te::kGyroBias), 0.01);  // random walk: unchanged in the mean
}

TEST(TrackModel, PropagateTurnUsesMidStepHeading) {
  // Left 1, right 3 rad/s, no slip: v = 0.1 m/s, yaw rate = 0.05*2/0.55 = 0.181818 rad/s.
  const double dt = 0.2, w = 0.1 / 0.55;
  const StateVector xn = te::propagate(state(0, 0, 0, 0, 0), 1, 3, dt, vehicle());
  EXPECT_NEAR(xn(te::kYaw), w * dt, 1e-12);
  EXPECT_NEAR(xn(te::kX), 0.1 * dt * std::cos(0.5 * w * dt), 1e-12);
  EXPECT_NEAR(xn(te::kY), 0.1 * dt * std::sin(0.5 * w * dt), 1e-12);
}

TEST(TrackModel, JacobianMatchesFiniteDifferences) {
  const auto v = vehicle();
  const StateVector x = state(0.3, -0.2, 2.5, 0.12, 0.2, 0.003);
  StateMatrix F;
  const double dt = 0.05, wl = 1.7, wr = 2.9;
  te::propagate(x, wl, wr, dt, v, &F);
  for (int j = 0; j < te::kStateSize; ++j) {
    const double h = 1e-6;
    StateVector xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    const StateVector d = (te::propagate(xp, wl, wr, dt, v) - te::propagate(xm, wl, wr, dt, v));
    for (int i = 0; i < te::kStateSize; ++i) {
      EXPECT_NEAR(F(i, j), d(i) / (2 * h), 1e-8) << "F(" << i << "," << j << ")";
    }
  }
}

TEST(TrackModel, ProcessNoiseHandComputed) {
  const auto v = vehicle();
  te::EkfParams p;
  p.track_speed_noise_density = 0;
  p.lateral_velocity_noise_density = 0.1;
  p.yaw_rate_noise_density = 0;
  p.slip_random_walk = 0.2;
  p.gyro_bias_random_walk = 0.01;
  // Heading +x: the lateral (body y) noise goes into world y only: 0.1^2 * 0.5 = 0.005.
  StateMatrix Q = te::process_noise(state(0, 0, 0, 0, 0), 0.5, v, p);
  EXPECT_NEAR(Q(te::kY, te::kY), 0.005, 1e-15);
  EXPECT_NEAR(Q(te::kX, te::kX), 0.0, 1e-15);
  EXPECT_NEAR(Q(te::kSlipLeft, te::kSlipLeft), 0.02, 1e-15);
  EXPECT_NEAR(Q(te::kGyroBias, te::kGyroBias), 5e-5, 1e-15);
  // Heading +y: it goes into world x.
  Q = te::process_noise(state(0, 0, kPi / 2, 0, 0), 0.5, v, p);
  EXPECT_NEAR(Q(te::kX, te::kX), 0.005, 1e-15);
  EXPECT_NEAR(Q(te::kY, te::kY), 0.0, 1e-15);
  // Slips not estimated: no slip noise.
  p.estimate_slips = false;
  Q = te::process_noise(state(0, 0, 0, 0, 0), 0.5, v, p);
  EXPECT_EQ(Q(te::kSlipLeft, te::kSlipLeft), 0.0);

  // Sprocket-speed noise 0.1 (rad/s)/sqrt(Hz), zero slip, dt 1 s:
  //   Q_xx = 0.01 * ((r/2)^2 + (r/2)^2) = 1.25e-5, Q_yawyaw = 0.01 * 2 (r/2b)^2 = 1.6529e-4,
  //   Q_x,yaw = 0.01 * (r/2 * -r/2b + r/2 * r/2b) = 0.
  te::EkfParams q;
  q.track_speed_noise_density = 0.1;
  q.lateral_velocity_noise_density = 0;
  q.yaw_rate_noise_density = 0;
  Q = te::process_noise(state(0, 0, 0, 0, 0), 1.0, v, q);
  EXPECT_NEAR(Q(te::kX, te::kX), 1.25e-5, 1e-15);
  EXPECT_NEAR(Q(te::kYaw, te::kYaw), 0.02 * std::pow(0.05 / 0.55, 2), 1e-15);
  EXPECT_NEAR(Q(te::kX, te::kYaw), 0.0, 1e-15);
  EXPECT_NEAR(Q(te::kY, te::kY), 0.0, 1e-15);
}

TEST(TrackModel, PoseUpdateHandComputed) {
  te::EkfParams p;
  StateVector x = state(0, 0, 0, 0.1, 0.1);
  StateMatrix P = StateMatrix::Identity();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const auto in = te::pose_innovation(x, P, Eigen::Vector3d(2, 0, 0), R);
  EXPECT_DOUBLE_EQ(in.nis, 2.0);  // 2^2 / (1 + 1)
  te::pose_update(x, P, in, R, p);
  EXPECT_NEAR(x(te::kX), 1.0, 1e-12);  // gain 1/2
  EXPECT_NEAR(P(te::kX, te::kX), 0.5, 1e-12);
  EXPECT_NEAR(P(te::kSlipLeft, te::kSlipLeft), 1.0, 1e-12);  // uncorrelated: untouched
  EXPECT_TRUE(P.isApprox(P.transpose(), 0));
}

TEST(TrackModel, PoseUpdateWrapsTheYawInnovation) {
  te::EkfParams p;
  StateVector x = state(0, 0, 3.0, 0, 0);
  StateMatrix P = StateMatrix::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(2, 2) = 3.0;  // gain 1/4 on yaw
  const auto in = te::pose_innovation(x, P, Eigen::Vector3d(0, 0, -3.0), R);
  EXPECT_NEAR(in.nu(2), 2 * kPi - 6.0, 1e-12);  // +0.283 rad across pi, not -6 rad
  te::pose_update(x, P, in, R, p);
  EXPECT_NEAR(x(te::kYaw), 3.0 + 0.25 * (2 * kPi - 6.0), 1e-12);
}

TEST(TrackModel, PoseUpdateClampsSlips) {
  te::EkfParams p;  // slips clamped to [-0.5, 0.9]
  StateVector x = state(0, 0, 0, 0.85, 0.85);
  StateMatrix P = StateMatrix::Identity();
  P(te::kX, te::kSlipLeft) = P(te::kSlipLeft, te::kX) = 0.9;  // slip strongly tied to x
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const auto in = te::pose_innovation(x, P, Eigen::Vector3d(1, 0, 0), R);
  te::pose_update(x, P, in, R, p);  // would move slip_left by +0.45
  EXPECT_DOUBLE_EQ(x(te::kSlipLeft), 0.9);
  EXPECT_DOUBLE_EQ(x(te::kSlipRight), 0.85);
}

TEST(TrackModel, GyroUpdateStandingStillObservesTheBias) {
  te::EkfParams p;
  StateVector x = state(0, 0, 0, 0.1, 0.1, 0);
  StateMatrix P = StateMatrix::Zero();
  P(te::kGyroBias, te::kGyroBias) = 1e-4;
  P(te::kSlipLeft, te::kSlipLeft) = P(te::kSlipRight, te::kSlipRight) = 0.04;
  const double nu = te::gyro_update(x, P, 0.01, 0, 0, 4e-6, vehicle(), p);
  EXPECT_DOUBLE_EQ(nu, 0.01);
  EXPECT_NEAR(x(te::kGyroBias), 0.01 * 1e-4 / 1.04e-4, 1e-12);
  EXPECT_NEAR(P(te::kGyroBias, te::kGyroBias), 1e-4 * 4e-6 / 1.04e-4, 1e-15);
  EXPECT_DOUBLE_EQ(x(te::kSlipLeft), 0.1);  // tracks still: the gyro says nothing of slip
}

TEST(TrackModel, GyroUpdateDrivingObservesTheSlipDifference) {
  te::EkfParams p;
  // Straight at 2 rad/s with both slips 0.1 predicted: kinematic yaw rate 0. The gyro reads
  // 0.01 rad/s, so the right track must slip less than the left.
  StateVector x = state(0, 0, 0, 0.1, 0.1, 0);
  StateMatrix P = StateMatrix::Zero();
  P(te::kSlipLeft, te::kSlipLeft) = P(te::kSlipRight, te::kSlipRight) = 0.04;
  te::gyro_update(x, P, 0.01, 2, 2, 4e-6, vehicle(), p);
  // H = [r wl/2b, -r wr/2b] = [0.1818, -0.1818]; S = 2*0.04*0.03306 + 4e-6.
  const double h = 0.1 / 0.55, S = 2 * 0.04 * h * h + 4e-6;
  EXPECT_NEAR(x(te::kSlipLeft), 0.1 + 0.04 * h / S * 0.01, 1e-12);
  EXPECT_NEAR(x(te::kSlipRight), 0.1 - 0.04 * h / S * 0.01, 1e-12);
  EXPECT_GT(P(te::kSlipLeft, te::kSlipRight), 0.0);  // the sum stays unknown: correlated
}

TEST(TrackModel, GyroVarianceHandComputed) {
  te::EkfParams p;
  p.gyro_noise_std_rad_s = 0.002;
  p.track_speed_noise_density = 0.02;
  const StateVector x = state(0, 0, 0, 0.1, 0.2);
  // Gyro: 0.002^2 / 10 = 4e-7. Sprocket mean over 0.1 s: 0.02^2 / 0.1 = 4e-3 (rad/s)^2, through
  // (r / 2b)^2 ((1 - 0.1)^2 + (1 - 0.2)^2) = (0.05 / 0.55)^2 * 1.45.
  const double k2 = std::pow(0.05 / 0.55, 2);
  EXPECT_NEAR(te::gyro_variance(x, 10, 0.1, vehicle(), p), 4e-7 + 4e-3 * k2 * 1.45, 1e-15);
  EXPECT_NEAR(te::gyro_variance(x, 1, 0.0, vehicle(), p), 4e-6, 1e-18);  // no window: gyro only
  EXPECT_NEAR(te::gyro_variance(x, 0, 0.0, vehicle(), p), 4e-6, 1e-18);  // never divides by 0
}

TEST(TrackModel, CovarianceCapKeepsCorrelation) {
  te::EkfParams p;  // position cap 1000 m
  StateMatrix P = StateMatrix::Identity() * 1e-4;
  P(te::kX, te::kX) = 4e6;  // 2000 m
  P(te::kY, te::kY) = 1.0;
  P(te::kX, te::kY) = P(te::kY, te::kX) = 1000.0;  // correlation 0.5
  te::cap_covariance(P, p);
  EXPECT_NEAR(P(te::kX, te::kX), 1e6, 1e-6);
  EXPECT_NEAR(P(te::kX, te::kY), 500.0, 1e-9);
  EXPECT_NEAR(P(te::kY, te::kY), 1.0, 1e-12);
  EXPECT_EQ(P.llt().info(), Eigen::Success);
}
