// TrackEkf against a small truth simulation that uses the same slip kinematics (Eq. 4-5) with
// known slips, gyro bias, hose drag and sensor noise; the filter runs with its default parameters.
// Each bound is about 1.5-2 times the worst error measured over seeds 1-10 (each test prints its
// figures); vision fixes are 1 cm / 0.01 rad at 10 Hz, 200 ms late.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>
#include <iostream>
#include <random>

#include "estimation/track_ekf.hpp"

namespace te = tp::estimation;
using tp::time::Nanos;

namespace {
constexpr Nanos kMs = 1'000'000;

struct Scenario {
  double duration_s = 60;
  /// Sprocket speeds [rad/s] the motors turn at time t [s].
  std::function<void(double t, double& wl, double& wr)> tracks = [](double, double& l, double& r) {
    l = r = 2.0;
  };
  /// True slips at time t.
  std::function<void(double t, double& il, double& ir)> slips = [](double, double& l, double& r) {
    l = r = 0.15;
  };
  double bias_rad_s = 0.0;
  double lateral_m_s = 0.0;  ///< constant hose drag along body +y
  double encoder_noise_rad_s = 0.02;
  double gyro_noise_rad_s = 0.002;
  double fix_period_s = 0.1, fix_latency_s = 0.2;  ///< overhead vision
  double fix_pos_std_m = 0.01, fix_yaw_std_rad = 0.01;
  double settle_s = 20;  ///< errors are measured after this
  unsigned seed = 1;
  te::EkfParams params;
};

struct Outcome {
  te::NavEstimate last;
  double true_slip_left = 0, true_slip_right = 0;
  double pos_rms_m = 0, pos_max_m = 0, yaw_rms_rad = 0;
  double slip_left_max_err = 0, slip_right_max_err = 0, slip_diff_max_err = 0;
  double bias_max_err = 0;
  double mean_nis = 0;
  long gated = 0, accepted = 0;
};

Outcome run(const Scenario& sc) {
  const tp::vehicle::VehicleParams v;
  te::TrackEkf f(v, sc.params);
  std::mt19937 rng(sc.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  struct Pending {
    Nanos capture, deliver;
    double x, y, yaw;
  };
  std::deque<Pending> pending;
  const Nanos dt = 1 * kMs;
  const Nanos end = static_cast<Nanos>(sc.duration_s * 1000) * kMs;
  const Nanos fix_period = tp::time::from_seconds(sc.fix_period_s);
  const Nanos latency = tp::time::from_seconds(sc.fix_latency_s);
  const double fp = sc.fix_pos_std_m * sc.fix_pos_std_m,
               fy = sc.fix_yaw_std_rad * sc.fix_yaw_std_rad;
  const std::array<double, 9> fix_cov{fp, 0, 0, 0, fp, 0, 0, 0, fy};

  double x = 1.0, y = 1.0, yaw = 0.2;  // truth
  Outcome o;
  double pos_sq = 0, yaw_sq = 0, nis_sum = 0;
  long n_err = 0;
  for (Nanos t = 0; t <= end; t += dt) {
    const double ts = tp::time::to_seconds(t);
    double wl, wr, il, ir;
    sc.tracks(ts, wl, wr);
    sc.slips(ts, il, ir);
    const double r = v.sprocket_radius_m, b = v.half_gauge_m;
    const double vl = r * wl * (1 - il), vr = r * wr * (1 - ir);
    const double speed = 0.5 * (vl + vr), rate = (vr - vl) / (2 * b);
    if (t % (10 * kMs) == 0) {  // 100 Hz encoders and gyro
      f.on_tracks(t, wl + sc.encoder_noise_rad_s * n01(rng),
                  wr + sc.encoder_noise_rad_s * n01(rng));
      f.on_gyro(t, rate + sc.bias_rad_s + sc.gyro_noise_rad_s * n01(rng));
    }
    if (t % fix_period == 0) {
      pending.push_back({t, t + latency, x + sc.fix_pos_std_m * n01(rng),
                         y + sc.fix_pos_std_m * n01(rng),
                         te::wrap_angle(yaw + sc.fix_yaw_std_rad * n01(rng))});
    }
    while (!pending.empty() && pending.front().deliver <= t) {
      const Pending& p = pending.front();
      const te::FixResult res = f.on_fix(p.capture, p.x, p.y, p.yaw, fix_cov);
      if (res.status == te::FixStatus::Accepted) {
        ++o.accepted;
        if (ts > sc.settle_s) {
          nis_sum += res.nis;
        }
      }
      if (res.status == te::FixStatus::RejectedGate) {
        ++o.gated;
      }
      pending.pop_front();
    }
    if (ts > sc.settle_s && t % (100 * kMs) == 0) {
      const te::NavEstimate e = f.estimate_at(t);
      const double ep = std::hypot(e.x_m - x, e.y_m - y);
      pos_sq += ep * ep;
      o.pos_max_m = std::max(o.pos_max_m, ep);
      yaw_sq += std::pow(te::wrap_angle(e.yaw_rad - yaw), 2);
      o.slip_left_max_err = std::max(o.slip_left_max_err, std::abs(e.slip_left - il));
      o.slip_right_max_err = std::max(o.slip_right_max_err, std::abs(e.slip_right - ir));
      o.slip_diff_max_err =
          std::max(o.slip_diff_max_err, std::abs((e.slip_right - e.slip_left) - (ir - il)));
      o.bias_max_err = std::max(o.bias_max_err, std::abs(e.gyro_bias_rad_s - sc.bias_rad_s));
      ++n_err;
    }
    o.true_slip_left = il;
    o.true_slip_right = ir;
    // Truth: Euler at 1 ms, the body velocity plus the hose drag sideways.
    x += (speed * std::cos(yaw) - sc.lateral_m_s * std::sin(yaw)) * 1e-3;
    y += (speed * std::sin(yaw) + sc.lateral_m_s * std::cos(yaw)) * 1e-3;
    yaw = te::wrap_angle(yaw + rate * 1e-3);
  }
  o.last = f.estimate();
  o.pos_rms_m = std::sqrt(pos_sq / n_err);
  o.yaw_rms_rad = std::sqrt(yaw_sq / n_err);
  const long n_nis =
      std::max<long>(1, o.accepted - static_cast<long>(sc.settle_s / sc.fix_period_s));
  o.mean_nis = nis_sum / n_nis;
  return o;
}

void print(const char* name, const Outcome& o) {
  std::cout << name << ": pos rms " << o.pos_rms_m << " m, max " << o.pos_max_m << " m; yaw rms "
            << o.yaw_rms_rad << " rad; slip err L " << o.slip_left_max_err << " R "
            << o.slip_right_max_err << " diff " << o.slip_diff_max_err << "; bias err "
            << o.bias_max_err << " rad/s; mean NIS " << o.mean_nis << "; accepted " << o.accepted
            << " gated " << o.gated << "\n";
}
}  // namespace

TEST(TrackEkfSim, StraightLineEstimatesTheSlip) {
  Scenario sc;  // both tracks 2 rad/s at 15 % slip: 0.085 m/s
  sc.bias_rad_s = 0.004;
  const Outcome o = run(sc);
  print("straight", o);
  EXPECT_TRUE(o.last.valid);
  // Seeds 1-10: slip error <= 0.027, position rms <= 5.1 mm (the fixes alone: 14 mm radial),
  // max <= 14 mm, mean NIS 2.7-3.1, at most 3 of 600 fixes gated (0.999 gate: 0.6 expected).
  EXPECT_LT(o.slip_left_max_err, 0.05);
  EXPECT_LT(o.slip_right_max_err, 0.05);
  EXPECT_LT(o.slip_diff_max_err, 0.02);
  EXPECT_LT(o.pos_rms_m, 0.008);
  EXPECT_LT(o.pos_max_m, 0.025);
  EXPECT_GT(o.mean_nis, 2.0);  // consistent: chi-square with 3 dof has mean 3
  EXPECT_LT(o.mean_nis, 4.5);
  EXPECT_LE(o.gated, 6);
}

TEST(TrackEkfSim, TurningEstimatesTheSlipDifference) {
  Scenario sc;
  sc.tracks = [](double, double& l, double& r) {
    l = 1.6;
    r = 2.6;
  };
  sc.slips = [](double, double& l, double& r) {
    l = 0.08;  // the inner track slips less
    r = 0.18;
  };
  const Outcome o = run(sc);
  print("turning", o);
  // Seeds 1-10: slip difference error <= 0.013, slips <= 0.030, position rms <= 5.2 mm, yaw rms
  // <= 2.9 mrad.
  EXPECT_LT(o.slip_diff_max_err, 0.025);
  EXPECT_LT(o.slip_left_max_err, 0.05);
  EXPECT_LT(o.slip_right_max_err, 0.05);
  EXPECT_LT(o.pos_rms_m, 0.008);
  EXPECT_LT(o.yaw_rms_rad, 0.005);
  EXPECT_GT(o.mean_nis, 2.0);
  EXPECT_LT(o.mean_nis, 4.5);
}

TEST(TrackEkfSim, GyroBiasEstimated) {
  Scenario sc;
  // Stop and go along a lane change: the bias shows at the stops and in the heading fixes.
  sc.tracks = [](double t, double& l, double& r) {
    const double phase = std::fmod(t, 20.0);
    if (phase < 4) {
      l = r = 0;
    } else {
      l = 2.0 + 0.4 * std::sin(0.3 * t);
      r = 2.0 - 0.4 * std::sin(0.3 * t);
    }
  };
  sc.slips = [](double, double& l, double& r) {
    l = 0.1;
    r = 0.12;
  };
  sc.bias_rad_s = 0.01;
  sc.duration_s = 60;
  const Outcome o = run(sc);
  print("bias", o);
  // Seeds 1-10: bias error <= 3.3e-4 rad/s of a 0.01 rad/s bias; position rms <= 5.2 mm.
  EXPECT_LT(o.bias_max_err, 0.0007);
  EXPECT_LT(o.pos_rms_m, 0.008);
  EXPECT_LT(o.slip_left_max_err, 0.06);
}

TEST(TrackEkfSim, HoseDragStaysBounded) {
  Scenario sc;
  sc.lateral_m_s = 0.005;  // the hose pulls it 5 mm/s sideways
  const Outcome o = run(sc);
  print("hose drag", o);
  // Seeds 1-10: position rms <= 5.9 mm, max <= 17 mm, slips <= 0.027.
  EXPECT_LT(o.pos_rms_m, 0.009);
  EXPECT_LT(o.pos_max_m, 0.03);
  EXPECT_LT(o.slip_left_max_err, 0.05);
  EXPECT_LE(o.gated, 6);
}

TEST(TrackEkfSim, SlipChangeFollowed) {
  Scenario sc;
  sc.slips = [](double t, double& l, double& r) {
    l = r = t < 30 ? 0.1 : 0.25;  // the soil gets softer
  };
  sc.duration_s = 70;
  sc.settle_s = 50;  // measured 20 s after the step
  const Outcome o = run(sc);
  print("slip step", o);
  // Seeds 1-10: 20 s after a 0.15 step, slip error <= 0.022.
  EXPECT_LT(o.slip_left_max_err, 0.04);
  EXPECT_LT(o.slip_right_max_err, 0.04);
}

TEST(TrackEkfSim, AcousticFixesRareAndLate) {
  Scenario sc;  // USBL-like: 1 Hz, 2 s late, 10 cm
  sc.tracks = [](double, double& l, double& r) {
    l = 1.8;
    r = 2.4;
  };
  sc.slips = [](double, double& l, double& r) {
    l = 0.1;
    r = 0.16;
  };
  sc.bias_rad_s = 0.005;
  sc.fix_period_s = 1.0;
  sc.fix_latency_s = 2.0;
  sc.fix_pos_std_m = 0.1;
  sc.fix_yaw_std_rad = 0.05;
  sc.duration_s = 120;
  sc.settle_s = 40;
  const Outcome o = run(sc);
  print("acoustic", o);
  // Seeds 1-10: position rms <= 51 mm (the fixes alone: 141 mm radial), max <= 104 mm, slips
  // <= 0.055, slip difference <= 0.018, bias <= 1.6e-3 rad/s.
  EXPECT_TRUE(o.last.valid);
  EXPECT_LT(o.pos_rms_m, 0.08);
  EXPECT_LT(o.pos_max_m, 0.2);
  EXPECT_LT(o.slip_left_max_err, 0.09);
  EXPECT_LT(o.slip_diff_max_err, 0.03);
  EXPECT_LT(o.bias_max_err, 0.003);
  EXPECT_EQ(o.gated, 0);
}
