// Sensor model: encoder quantisation and rates, gyro bias and noise, fix rate/latency/noise and
// dropouts, determinism, bad parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/model/sensors.hpp"

using tp::sim::PlantState;
using tp::sim::SensorModel;
using tp::sim::SensorOutputs;
using tp::sim::SensorParams;
using tp::time::Nanos;

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr Nanos kMs = 1000000;

SensorParams quiet() {
  SensorParams p;
  p.gyro_noise_std_rad_s = 0;
  p.gyro_bias_rad_s = 0;
  p.gyro_bias_walk_rad_s_sqrt_s = 0;
  p.fix_position_std_m = 0;
  p.fix_yaw_std_rad = 0;
  return p;
}

// Feeds a state moving at constant sprocket speeds / yaw rate every millisecond for `seconds`.
std::vector<SensorOutputs> feed(SensorModel& m, double seconds, double left_rad_s = 0,
                                double right_rad_s = 0, double yaw_rate = 0) {
  std::vector<SensorOutputs> out;
  PlantState s;
  const int n = static_cast<int>(std::lround(seconds * 1000));
  for (int k = 0; k <= n; ++k) {
    const double t = k * 1e-3;
    s.left_angle_rad = left_rad_s * t;
    s.right_angle_rad = right_rad_s * t;
    s.yaw_rate_rad_s = yaw_rate;
    s.x_m = 0.1 * t;
    out.push_back(m.update(k * kMs, s));
  }
  return out;
}

}  // namespace

TEST(Encoder, CountsAreQuantisedByFloor) {
  SensorParams p = quiet();
  p.encoder_counts_per_rev = 100;
  p.encoder_rate_hz = 1000;
  SensorModel m(p);
  PlantState s;
  m.update(0, s);
  s.left_angle_rad = kTwoPi * 0.537;    // 53.7 counts
  s.right_angle_rad = -kTwoPi * 0.001;  // -0.1 counts
  const auto out = m.update(kMs, s);
  ASSERT_EQ(out.encoders.size(), 1u);
  EXPECT_EQ(out.encoders[0].left_counts, 53);
  EXPECT_EQ(out.encoders[0].right_counts, -1);
  // 53 counts in 1 ms: 53 * 2 pi / 100 / 0.001 rad/s.
  EXPECT_NEAR(out.encoders[0].left_rad_s, 53 * kTwoPi / 100 / 1e-3, 1e-9);
}

TEST(Encoder, RateAndSpeedFromCountDifferences) {
  SensorParams p = quiet();  // 81920 counts/rev, 100 Hz
  SensorModel m(p);
  const auto outs = feed(m, 1.0, 2.0, -1.0);
  std::vector<tp::sim::EncoderSample> e;
  for (const auto& o : outs) e.insert(e.end(), o.encoders.begin(), o.encoders.end());
  ASSERT_EQ(e.size(), 100u);
  const double res = kTwoPi / p.encoder_counts_per_rev / 0.01;  // speed of one count per sample
  for (std::size_t k = 0; k < e.size(); ++k) {
    EXPECT_EQ(e[k].stamp_ns, static_cast<Nanos>(k + 1) * 10 * kMs);
    EXPECT_NEAR(e[k].left_rad_s, 2.0, res);
    EXPECT_NEAR(e[k].right_rad_s, -1.0, res);
  }
  EXPECT_EQ(e.back().left_counts,
            static_cast<std::int64_t>(std::floor(2.0 / kTwoPi * p.encoder_counts_per_rev)));
}

TEST(Gyro, BiasIsVisibleInTheMeanAndNoiseInTheSpread) {
  SensorParams p = quiet();
  p.gyro_rate_hz = 1000;
  p.gyro_bias_rad_s = 0.01;
  p.gyro_noise_std_rad_s = 0.002;
  SensorModel m(p);
  const auto outs = feed(m, 4.0, 0, 0, 0.05);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& o : outs) {
    for (const auto& g : o.gyros) {
      sum += g.rate_rad_s;
      sum2 += g.rate_rad_s * g.rate_rad_s;
      ++n;
    }
  }
  ASSERT_EQ(n, 4000);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // Standard error 0.002 / sqrt(4000) = 3.2e-5; 5 sigma.
  EXPECT_NEAR(mean, 0.05 + 0.01, 1.6e-4);
  EXPECT_NEAR(sd, 0.002, 0.0002);
}

TEST(Gyro, BiasRandomWalkGrowsLikeSqrtTime) {
  // Across seeds, the walk after T has standard deviation sigma_w sqrt(T).
  double sum2 = 0;
  const int runs = 200;
  for (int seed = 0; seed < runs; ++seed) {
    SensorParams p = quiet();
    p.gyro_bias_walk_rad_s_sqrt_s = 0.01;
    p.seed = seed;
    SensorModel m(p);
    const auto outs = feed(m, 4.0);
    const double last = outs.back().gyros.back().rate_rad_s;
    sum2 += last * last;
  }
  // Expected sd 0.01 * sqrt(4) = 0.02; the estimate from 200 runs is within ~15 %.
  EXPECT_NEAR(std::sqrt(sum2 / runs), 0.02, 0.004);
}

TEST(Fix, RateLatencyAndRelease) {
  SensorParams p = quiet();
  p.fix_rate_hz = 10;
  p.fix_latency_s = 0.25;
  SensorModel m(p);
  const auto outs = feed(m, 3.0);
  std::vector<tp::sim::FixSample> f;
  for (std::size_t k = 0; k < outs.size(); ++k) {
    for (const auto& x : outs[k].fixes) {
      // Released at the first feed at or after availability (feeds are every 1 ms from 0).
      EXPECT_EQ(static_cast<Nanos>(k) * kMs, x.available_at_ns);
      f.push_back(x);
    }
  }
  // Captures at 0.1, 0.2, ... 2.7 s are available by 3.0 s; 2.8 s would be at 3.05 s.
  ASSERT_EQ(f.size(), 27u);
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_EQ(f[k].capture_stamp_ns, static_cast<Nanos>(k + 1) * 100 * kMs);
    EXPECT_EQ(f[k].available_at_ns - f[k].capture_stamp_ns, 250 * kMs);
    // The pose is the one at capture (x = 0.1 t), not at release.
    EXPECT_NEAR(f[k].x_m, 0.1 * tp::time::to_seconds(f[k].capture_stamp_ns), 1e-12);
  }
}

TEST(Fix, NoiseMatchesTheCovariance) {
  SensorParams p = quiet();
  p.fix_rate_hz = 100;
  p.fix_latency_s = 0;
  p.fix_position_std_m = 0.02;
  p.fix_yaw_std_rad = 0.05;
  SensorModel m(p);
  const auto outs = feed(m, 20.0);
  double sx2 = 0, syaw2 = 0, sxy = 0;
  int n = 0;
  for (const auto& o : outs) {
    for (const auto& f : o.fixes) {
      const double ex = f.x_m - 0.1 * tp::time::to_seconds(f.capture_stamp_ns);
      sx2 += ex * ex;
      sxy += ex * f.y_m;
      syaw2 += f.yaw_rad * f.yaw_rad;
      ++n;
      EXPECT_DOUBLE_EQ(f.cov[0], 0.02 * 0.02);
      EXPECT_DOUBLE_EQ(f.cov[4], 0.02 * 0.02);
      EXPECT_DOUBLE_EQ(f.cov[8], 0.05 * 0.05);
      EXPECT_EQ(f.cov[1], 0.0);
    }
  }
  ASSERT_EQ(n, 2000);
  EXPECT_NEAR(std::sqrt(sx2 / n), 0.02, 0.002);
  EXPECT_NEAR(std::sqrt(syaw2 / n), 0.05, 0.005);
  EXPECT_NEAR(sxy / n, 0.0, 0.0002 * 0.02 * 10);  // x and y noise independent
}

TEST(Fix, DropoutsByProbabilityAndWindow) {
  SensorParams p = quiet();
  p.fix_rate_hz = 100;
  p.fix_latency_s = 0;
  p.fix_dropout_probability = 0.3;
  p.fix_dropout_start_s = 2.0;
  p.fix_dropout_duration_s = 1.0;
  SensorModel m(p);
  const auto outs = feed(m, 10.0);
  int n = 0;
  for (const auto& o : outs) {
    for (const auto& f : o.fixes) {
      const double t = tp::time::to_seconds(f.capture_stamp_ns);
      EXPECT_FALSE(t >= 2.0 && t < 3.0) << "fix inside the dropout window at " << t;
      ++n;
    }
  }
  // 1000 captures, 100 in the window, 30 % of the other 900 lost: 630 +- 3 sigma (41).
  EXPECT_NEAR(n, 630, 45);
}

TEST(SensorModel, SameSeedSameOutputAndResetReplays) {
  SensorParams p;  // noisy defaults
  p.fix_dropout_probability = 0.2;
  SensorModel a(p), b(p);
  const auto oa = feed(a, 2.0, 1.0, 1.0, 0.1);
  const auto ob = feed(b, 2.0, 1.0, 1.0, 0.1);
  a.reset();
  const auto oc = feed(a, 2.0, 1.0, 1.0, 0.1);
  ASSERT_EQ(oa.size(), ob.size());
  int gyros = 0;
  for (std::size_t k = 0; k < oa.size(); ++k) {
    ASSERT_EQ(oa[k].gyros.size(), ob[k].gyros.size());
    ASSERT_EQ(oa[k].fixes.size(), oc[k].fixes.size());
    for (std::size_t j = 0; j < oa[k].gyros.size(); ++j) {
      EXPECT_EQ(oa[k].gyros[j].rate_rad_s, ob[k].gyros[j].rate_rad_s);
      EXPECT_EQ(oa[k].gyros[j].rate_rad_s, oc[k].gyros[j].rate_rad_s);
      ++gyros;
    }
    for (std::size_t j = 0; j < oa[k].fixes.size(); ++j) {
      EXPECT_EQ(oa[k].fixes[j].x_m, ob[k].fixes[j].x_m);
      EXPECT_EQ(oa[k].fixes[j].yaw_rad, oc[k].fixes[j].yaw_rad);
    }
  }
  EXPECT_EQ(gyros, 200);
  p.seed = 2;
  SensorModel d(p);
  const auto od = feed(d, 0.02, 1.0, 1.0, 0.1);
  EXPECT_NE(od[10].gyros.at(0).rate_rad_s, oa[10].gyros.at(0).rate_rad_s);
}

TEST(SensorModel, TimeMustNotGoBackwards) {
  SensorModel m(quiet());
  PlantState s;
  m.update(10 * kMs, s);
  EXPECT_THROW(m.update(5 * kMs, s), std::invalid_argument);
}

TEST(SensorModel, FirstFeedStartsTheSchedules) {
  SensorModel m(quiet());
  PlantState s;
  EXPECT_TRUE(m.update(123 * kMs, s).empty());
  EXPECT_EQ(m.update(133 * kMs, s).encoders.size(), 1u);  // 100 Hz after the start
}

TEST(SensorParams, BadValuesRejected) {
  auto rejects = [](auto mutate) {
    SensorParams p;
    mutate(p);
    EXPECT_THROW(SensorModel{p}, tp::params::ParamError);
  };
  rejects([](SensorParams& p) { p.encoder_rate_hz = 0; });
  rejects([](SensorParams& p) { p.encoder_counts_per_rev = 0; });
  rejects([](SensorParams& p) { p.gyro_noise_std_rad_s = -1; });
  rejects([](SensorParams& p) { p.fix_latency_s = std::nan(""); });
  rejects([](SensorParams& p) { p.fix_dropout_probability = 1.0; });
  rejects([](SensorParams& p) { p.seed = -3; });
  tp::params::Registry r;
  SensorParams p;
  p.declare(r);
  EXPECT_TRUE(r.has("sensors.fix.latency_s"));
  EXPECT_THROW(r.set("sensors.gyro.rate_hz", "0"), tp::params::ParamError);
}
