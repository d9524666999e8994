// Behaviour of TrackEkf: initialisation, late fixes, gating, invalid and stale inputs, long gaps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "estimation/track_ekf.hpp"

namespace te = tp::estimation;
using te::FixStatus;
using te::InputStatus;
using tp::time::Nanos;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr Nanos kMs = 1'000'000;
constexpr Nanos kSec = 1'000'000'000;

std::array<double, 9> diag_cov(double pos_std_m, double yaw_std_rad) {
  const double p = pos_std_m * pos_std_m, y = yaw_std_rad * yaw_std_rad;
  return {p, 0, 0, 0, p, 0, 0, 0, y};
}

tp::vehicle::VehicleParams vehicle() {
  return tp::vehicle::VehicleParams{};
}

/// Drives straight at `w` rad/s with a gyro reading `gyro`, 100 Hz, from `t0` for `n` samples.
Nanos drive(te::TrackEkf& f, Nanos t0, int n, double wl, double wr, double gyro) {
  Nanos t = t0;
  for (int i = 0; i < n; ++i) {
    t += 10 * kMs;
    f.on_tracks(t, wl, wr);
    f.on_gyro(t + 5 * kMs, gyro);
  }
  return t;
}

void expect_same(const te::NavEstimate& a, const te::NavEstimate& b, double tol) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_NEAR(a.x_m, b.x_m, tol);
  EXPECT_NEAR(a.y_m, b.y_m, tol);
  EXPECT_NEAR(a.yaw_rad, b.yaw_rad, tol);
  EXPECT_NEAR(a.slip_left, b.slip_left, tol);
  EXPECT_NEAR(a.slip_right, b.slip_right, tol);
  EXPECT_NEAR(a.gyro_bias_rad_s, b.gyro_bias_rad_s, tol);
  for (int i = 0; i < 36; ++i) {
    EXPECT_NEAR(a.covariance[i], b.covariance[i], tol) << i;
  }
}

bool all_finite(const te::NavEstimate& e) {
  bool ok = std::isfinite(e.x_m) && std::isfinite(e.y_m) && std::isfinite(e.yaw_rad) &&
            std::isfinite(e.speed_m_s) && std::isfinite(e.slip_left) &&
            std::isfinite(e.gyro_bias_rad_s) && std::isfinite(e.position_std_m);
  for (double c : e.covariance) {
    ok = ok && std::isfinite(c);
  }
  return ok;
}
}  // namespace

TEST(TrackEkf, BadParametersThrow) {
  te::EkfParams p;
  p.slip_max = 1.2;
  EXPECT_THROW(te::TrackEkf(vehicle(), p), tp::params::ParamError);
}

TEST(TrackEkf, NotInitialisedUntilTheFirstFix) {
  te::TrackEkf f(vehicle(), te::EkfParams{});
  EXPECT_EQ(f.on_tracks(1 * kSec, 2, 2), InputStatus::Accepted);
  EXPECT_EQ(f.on_gyro(1 * kSec, 0.01), InputStatus::Accepted);
  te::NavEstimate e = f.estimate();
  EXPECT_FALSE(e.initialised);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.x_m, 0.0);

  const auto r = f.on_fix(1 * kSec, 1.5, 2.0, 0.3, diag_cov(0.02, 0.01));
  EXPECT_EQ(r.status, FixStatus::Initialised);
  e = f.estimate();
  EXPECT_TRUE(e.initialised);
  EXPECT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.x_m, 1.5);
  EXPECT_DOUBLE_EQ(e.y_m, 2.0);
  EXPECT_DOUBLE_EQ(e.yaw_rad, 0.3);
  EXPECT_DOUBLE_EQ(e.slip_left, 0.03);  // initial_slip
  EXPECT_DOUBLE_EQ(e.covariance[0], 4e-4);
  EXPECT_DOUBLE_EQ(e.covariance[14], 1e-4);  // yaw variance
  EXPECT_DOUBLE_EQ(e.covariance[21], 0.04);  // slip_left variance: initial_slip_std^2
  EXPECT_NEAR(e.position_std_m, 0.02, 1e-12);
}

TEST(TrackEkf, DeadReckonsWithFixedSlip) {
  te::EkfParams p;
  p.estimate_slips = false;
  p.initial_slip = 0.1;
  te::TrackEkf f(vehicle(), p);
  ASSERT_EQ(f.init(0, 1.0, 1.0, 0.0, diag_cov(0.01, 0.01)).status, FixStatus::Initialised);
  // 2 rad/s * 0.05 m * 0.9 = 0.09 m/s for 1 s (the last sample only opens the next interval).
  for (int i = 0; i <= 100; ++i) {
    f.on_tracks(kMs * 10 * i, 2, 2);
  }
  const te::NavEstimate e = f.estimate();
  EXPECT_EQ(e.stamp_ns, 1 * kSec);
  EXPECT_NEAR(e.x_m, 1.09, 1e-12);
  EXPECT_NEAR(e.y_m, 1.0, 1e-12);
  EXPECT_NEAR(e.speed_m_s, 0.09, 1e-12);
  EXPECT_DOUBLE_EQ(e.slip_left, 0.1);
  EXPECT_EQ(e.covariance[3 * 6 + 3], 0.0);  // no slip variance when slips are not estimated
  // Extrapolation with the held speeds, without changing the filter.
  EXPECT_NEAR(f.estimate_at(1 * kSec + 200 * kMs).x_m, 1.09 + 0.018, 1e-12);
  EXPECT_NEAR(f.estimate().x_m, 1.09, 1e-12);
  // After track_timeout_s (0.5 s) held speeds count as zero: the vehicle stops in the model.
  EXPECT_NEAR(f.estimate_at(5 * kSec).x_m, 1.09 + 0.045, 1e-12);
  EXPECT_EQ(f.estimate_at(5 * kSec).speed_m_s, 0.0);
}

TEST(TrackEkf, LateFixEqualsOnTimeFix) {
  te::EkfParams p;
  te::TrackEkf on_time(vehicle(), p), late(vehicle(), p);
  for (auto* f : {&on_time, &late}) {
    f->on_fix(0, 0, 0, 0, diag_cov(0.02, 0.02));
  }
  const Nanos capture = 3 * kSec + 3 * kMs;  // between two inputs
  const auto fix = diag_cov(0.01, 0.01);
  te::FixResult r_on{}, r_late{};
  for (int i = 1; i <= 400; ++i) {
    const Nanos t = kMs * 10 * i;
    for (auto* f : {&on_time, &late}) {
      f->on_tracks(t, 2.2, 2.0);
    }
    // The on-time filter sees the fix in stamp order (before the gyro at t + 4 ms).
    if (t == capture - 3 * kMs) {
      r_on = on_time.on_fix(capture, 0.33, 0.02, -0.05, fix);
    }
    for (auto* f : {&on_time, &late}) {
      f->on_gyro(t + 4 * kMs, -0.012);
    }
    // The late one gets it 250 ms after its capture.
    if (t == capture - 3 * kMs + 250 * kMs) {
      r_late = late.on_fix(capture, 0.33, 0.02, -0.05, fix);
    }
  }
  EXPECT_EQ(r_on.status, FixStatus::Accepted);
  EXPECT_EQ(r_late.status, FixStatus::Accepted);
  EXPECT_NEAR(r_on.nis, r_late.nis, 1e-12);
  EXPECT_EQ(on_time.stats().replays, 0);
  EXPECT_EQ(late.stats().replays, 1);
  expect_same(on_time.estimate(), late.estimate(), 1e-12);
  // The fix did something: a filter without it ends elsewhere.
  te::TrackEkf none(vehicle(), p);
  none.on_fix(0, 0, 0, 0, diag_cov(0.02, 0.02));
  for (int i = 1; i <= 400; ++i) {
    none.on_tracks(kMs * 10 * i, 2.2, 2.0);
    none.on_gyro(kMs * 10 * i + 4 * kMs, -0.012);
  }
  EXPECT_GT(std::abs(none.estimate().x_m - late.estimate().x_m), 1e-3);
}

TEST(TrackEkf, OutOfOrderOdometryEqualsInOrder) {
  te::EkfParams p;
  te::TrackEkf a(vehicle(), p), b(vehicle(), p);
  for (auto* f : {&a, &b}) {
    f->on_fix(0, 0, 0, 0, diag_cov(0.02, 0.02));
  }
  for (int i = 1; i <= 50; ++i) {
    a.on_tracks(kMs * 10 * i, 2, 2.5);
    a.on_gyro(kMs * 10 * i, 0.05);
  }
  // b gets each pair swapped and the gyro stream one sample late.
  for (int i = 1; i <= 50; ++i) {
    b.on_tracks(kMs * 10 * i, 2, 2.5);
    if (i > 1) {
      b.on_gyro(kMs * 10 * (i - 1), 0.05);
    }
  }
  b.on_gyro(500 * kMs, 0.05);
  EXPECT_GT(b.stats().replays, 40);
  expect_same(a.estimate(), b.estimate(), 1e-12);
}

TEST(TrackEkf, StaleInputsRejected) {
  te::EkfParams p;
  p.history_s = 2.0;
  te::TrackEkf f(vehicle(), p);
  f.on_fix(0, 0, 0, 0, diag_cov(0.02, 0.02));
  const Nanos t_end = drive(f, 0, 500, 2, 2, 0);  // 5 s
  const te::NavEstimate before = f.estimate();
  const auto r = f.on_fix(t_end - 2100 * kMs, 0.1, 0, 0, diag_cov(0.01, 0.01));
  EXPECT_EQ(r.status, FixStatus::RejectedStale);
  EXPECT_EQ(f.on_tracks(t_end - 3 * kSec, 1, 1), InputStatus::RejectedStale);
  EXPECT_EQ(f.on_gyro(t_end - 3 * kSec, 0.1), InputStatus::RejectedStale);
  expect_same(before, f.estimate(), 0.0);
  // Just inside the history it is applied.
  EXPECT_EQ(f.on_fix(t_end - 1900 * kMs, 0.33, 0, 0, diag_cov(0.01, 0.01)).status,
            FixStatus::Accepted);
  EXPECT_EQ(f.stats().rejected_stale, 3);
}

TEST(TrackEkf, OutlierGatedAndStateUnchanged) {
  te::EkfParams p;
  te::TrackEkf f(vehicle(), p), twin(vehicle(), p);
  for (auto* g : {&f, &twin}) {
    g->on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
    drive(*g, 0, 100, 2, 2, 0);
  }
  // 1 m off with a 1 cm claimed std: NIS about 1e4, far above the 16.27 gate.
  const auto r = f.on_fix(995 * kMs, 2.09, 1.0, 0.0, diag_cov(0.01, 0.01));
  EXPECT_EQ(r.status, FixStatus::RejectedGate);
  EXPECT_GT(r.nis, 1000.0);
  expect_same(f.estimate(), twin.estimate(), 0.0);
  EXPECT_EQ(f.stats().fixes_gated, 1);
  // A good fix right after is accepted.
  EXPECT_EQ(f.on_fix(1000 * kMs, 1.09, 1.0, 0.0, diag_cov(0.01, 0.01)).status, FixStatus::Accepted);
}

TEST(TrackEkf, GenuineJumpAcceptedAfterConsistentRejections) {
  te::EkfParams p;  // gate_max_consecutive_rejects = 5
  te::TrackEkf f(vehicle(), p);
  f.on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
  Nanos t = drive(f, 0, 100, 0, 0, 0);  // standing still
  // The vehicle really is 0.8 m further in y (it was dragged, or the old fix was wrong).
  for (int k = 1; k <= 4; ++k) {
    t = drive(f, t, 10, 0, 0, 0);
    const double jitter = 0.005 * ((k % 2) ? 1 : -1);
    EXPECT_EQ(f.on_fix(t, 1.0 + jitter, 1.8, 0, diag_cov(0.01, 0.01)).status,
              FixStatus::RejectedGate)
        << k;
    EXPECT_NEAR(f.estimate().y_m, 1.0, 1e-6);
  }
  t = drive(f, t, 10, 0, 0, 0);
  const auto r = f.on_fix(t, 1.0, 1.8, 0, diag_cov(0.01, 0.01));
  EXPECT_EQ(r.status, FixStatus::Reinitialised);
  EXPECT_DOUBLE_EQ(f.estimate().y_m, 1.8);
  t = drive(f, t, 10, 0, 0, 0);
  EXPECT_EQ(f.on_fix(t, 1.0, 1.8, 0, diag_cov(0.01, 0.01)).status, FixStatus::Accepted);
}

TEST(TrackEkf, ScatteredOutliersNeverReinitialise) {
  te::EkfParams p;
  te::TrackEkf f(vehicle(), p);
  f.on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
  Nanos t = 0;
  // Twenty wild fixes, each somewhere else on the bed: inconsistent with each other.
  for (int k = 0; k < 20; ++k) {
    t = drive(f, t, 10, 0, 0, 0);
    const double x = 0.5 + 0.25 * ((k * 7) % 20), y = 0.3 + 0.17 * ((k * 3) % 20);
    EXPECT_EQ(f.on_fix(t, x, y, 0, diag_cov(0.01, 0.01)).status, FixStatus::RejectedGate) << k;
  }
  EXPECT_NEAR(f.estimate().x_m, 1.0, 1e-6);
  EXPECT_NEAR(f.estimate().y_m, 1.0, 1e-6);
}

TEST(TrackEkf, NonFiniteAndBadInputsRejected) {
  te::EkfParams p;
  te::TrackEkf f(vehicle(), p);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Not even the first fix may be NaN.
  EXPECT_EQ(f.on_fix(0, nan, 0, 0, diag_cov(0.01, 0.01)).status, FixStatus::RejectedInvalid);
  EXPECT_FALSE(f.initialised());
  f.on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
  drive(f, 0, 50, 2, 2, 0);
  const te::NavEstimate before = f.estimate();
  const Nanos t = before.stamp_ns + 10 * kMs;
  EXPECT_EQ(f.on_tracks(t, nan, 2), InputStatus::RejectedInvalid);
  EXPECT_EQ(f.on_tracks(t, 2, inf), InputStatus::RejectedInvalid);
  EXPECT_EQ(f.on_tracks(t, 2, 1e6), InputStatus::RejectedInvalid);  // above max_track_speed
  EXPECT_EQ(f.on_tracks(-5, 2, 2), InputStatus::RejectedInvalid);   // bus clock not started
  EXPECT_EQ(f.on_gyro(t, nan), InputStatus::RejectedInvalid);
  EXPECT_EQ(f.on_gyro(t, -inf), InputStatus::RejectedInvalid);
  EXPECT_EQ(f.on_fix(t, 1, nan, 0, diag_cov(0.01, 0.01)).status, FixStatus::RejectedInvalid);
  EXPECT_EQ(f.on_fix(t, 1, 1, inf, diag_cov(0.01, 0.01)).status, FixStatus::RejectedInvalid);
  auto cov = diag_cov(0.01, 0.01);
  cov[4] = nan;
  EXPECT_EQ(f.on_fix(t, 1, 1, 0, cov).status, FixStatus::RejectedInvalid);
  cov = diag_cov(0.01, 0.01);
  cov[8] = -1e-4;  // negative yaw variance
  EXPECT_EQ(f.on_fix(t, 1, 1, 0, cov).status, FixStatus::RejectedInvalid);
  cov = {1, 2, 0, 2, 1, 0, 0, 0, 1};  // symmetric, eigenvalues 3 and -1: not definite
  EXPECT_EQ(f.on_fix(t, 1, 1, 0, cov).status, FixStatus::RejectedInvalid);
  cov = {1, 0.5, 0, 0, 1, 0, 0, 0, 1};  // not symmetric
  const auto r = f.on_fix(t, 1, 1, 0, cov);
  EXPECT_EQ(r.status, FixStatus::RejectedInvalid);
  EXPECT_STREQ(r.reason, "covariance not symmetric");
  EXPECT_EQ(f.init(t, nan, 0, 0, diag_cov(0.01, 0.01)).status, FixStatus::RejectedInvalid);
  EXPECT_EQ(f.stats().rejected_invalid, 14);
  expect_same(before, f.estimate(), 0.0);
  EXPECT_TRUE(all_finite(f.estimate()));
}

TEST(TrackEkf, SixtySecondsWithoutFixes) {
  te::EkfParams p;
  p.fix_timeout_s = 5.0;
  p.valid_max_position_std_m = 0.3;
  te::TrackEkf f(vehicle(), p);
  f.on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
  Nanos t = 0;
  double last_std = 0;
  bool went_invalid = false;
  for (int s = 1; s <= 60; ++s) {
    t = drive(f, t, 100, 2.0, 2.05, 0.003);
    const te::NavEstimate e = f.estimate();
    ASSERT_TRUE(all_finite(e)) << s;
    ASSERT_GT(e.position_std_m, last_std) << s;  // grows every second
    last_std = e.position_std_m;
    EXPECT_NEAR(e.time_since_fix_s, s + 0.005, 1e-9);
    // Dead reckoning: valid within fix_timeout_s while the std is small, never after it.
    EXPECT_EQ(e.valid, s < 5 && e.position_std_m <= 0.3) << s;
    if (s < 3) {
      EXPECT_TRUE(e.valid) << s;
    }
    went_invalid = went_invalid || !e.valid;
  }
  EXPECT_TRUE(went_invalid);
  EXPECT_GT(last_std, 0.3);
  EXPECT_LT(last_std, 1000.0);
  // A fix brings it back.
  const auto r = f.on_fix(t, f.estimate().x_m + 0.1, f.estimate().y_m, f.estimate().yaw_rad,
                          diag_cov(0.01, 0.01));
  EXPECT_EQ(r.status, FixStatus::Accepted);
  EXPECT_TRUE(f.estimate().valid);
  EXPECT_LT(f.estimate().position_std_m, 0.02);
}

TEST(TrackEkf, HoursWithoutInputsStayFinite) {
  te::TrackEkf f(vehicle(), te::EkfParams{});
  f.on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
  f.on_tracks(0, 2, 2);
  // One input after ten hours: the held speeds time out, the rest is one linear step.
  EXPECT_EQ(f.on_gyro(36000 * kSec, 0.0), InputStatus::Accepted);
  const te::NavEstimate e = f.estimate();
  EXPECT_TRUE(all_finite(e));
  EXPECT_LE(e.position_std_m, 1000.0 + 1e-9);     // capped
  EXPECT_LE(e.covariance[14], kPi * kPi + 1e-9);  // yaw std capped at pi
  EXPECT_FALSE(e.valid);
}

TEST(TrackEkf, YawWrapsAcrossPi) {
  te::EkfParams p;
  te::TrackEkf f(vehicle(), p);
  // Turning left (CCW) at yaw 3.0 rad: r(wR - wL)(1-i)/2b = 0.05*1*0.97/0.55 = 0.0882 rad/s.
  f.on_fix(0, 2, 2, 3.0, diag_cov(0.01, 0.01));
  Nanos t = 0;
  int accepted = 0;
  for (int k = 1; k <= 40; ++k) {  // 8 s: about 0.7 rad, through pi
    t = drive(f, t, 20, 1.5, 2.5, 0.05 * 1.0 * 0.97 / 0.55);
    const auto r =
        f.on_fix(t, f.estimate().x_m, f.estimate().y_m,
                 te::wrap_angle(3.0 + 0.05 * 0.97 / 0.55 * (t * 1e-9)), diag_cov(0.01, 0.01));
    accepted += r.status == FixStatus::Accepted;
    const double yaw = f.estimate().yaw_rad;
    EXPECT_GT(yaw, -kPi);
    EXPECT_LE(yaw, kPi);
  }
  EXPECT_EQ(accepted, 40);  // no fix gated when the yaw crosses pi
  const double expected = te::wrap_angle(3.0 + 0.05 * 0.97 / 0.55 * 8.0);
  EXPECT_LT(expected, -2.5);  // really crossed
  EXPECT_NEAR(te::wrap_angle(f.estimate().yaw_rad - expected), 0.0, 0.01);
}

TEST(TrackEkf, FixAcrossPiIsASmallInnovation) {
  te::TrackEkf f(vehicle(), te::EkfParams{});
  f.on_fix(0, 2, 2, kPi - 0.01, diag_cov(0.01, 0.01));
  drive(f, 0, 10, 0, 0, 0);
  // 0.02 rad further CCW, written on the other side of the cut: equal weights -> half way, at pi.
  const auto r = f.on_fix(100 * kMs, 2, 2, -kPi + 0.01, diag_cov(0.01, 0.01));
  EXPECT_EQ(r.status, FixStatus::Accepted);
  EXPECT_LT(r.nis, 3.0);  // 0.02^2 / (2e-4 + ...) ~ 2, not 6.26^2 / 2e-4
  const double yaw = f.estimate().yaw_rad;
  EXPECT_GT(yaw, -kPi);
  EXPECT_LE(yaw, kPi);
  EXPECT_NEAR(std::abs(yaw), kPi, 2e-3);
}

TEST(TrackEkf, InitKeepsSlipsAndBias) {
  te::EkfParams p;
  te::TrackEkf f(vehicle(), p);
  f.on_fix(0, 1, 1, 0, diag_cov(0.01, 0.01));
  Nanos t = drive(f, 0, 300, 0, 0, 0.01);  // standing: the gyro shows its bias
  const double bias = f.estimate().gyro_bias_rad_s;
  EXPECT_NEAR(bias, 0.01, 1e-3);
  t += 5 * kMs;  // the newest input (the last gyro sample), so nothing is replayed
  ASSERT_EQ(f.init(t, 3, 2, 1.0, diag_cov(0.05, 0.05)).status, FixStatus::Initialised);
  const te::NavEstimate e = f.estimate();
  EXPECT_DOUBLE_EQ(e.x_m, 3.0);
  EXPECT_DOUBLE_EQ(e.yaw_rad, 1.0);
  EXPECT_DOUBLE_EQ(e.gyro_bias_rad_s, bias);
  EXPECT_DOUBLE_EQ(e.covariance[0], 0.0025);
  EXPECT_DOUBLE_EQ(e.covariance[0 * 6 + 5], 0.0);  // pose decorrelated from the rest
}
