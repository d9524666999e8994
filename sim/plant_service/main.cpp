// tp-plant: the simulated soft-soil tracked vehicle standing in for the motor drivers, encoders,
// rate gyro and pose-fix system. It subscribes and publishes exactly what the hardware side
// would (tp/hw/*, tp/nav/pose_fix), plus the bus clock and the truth, and integrates the
// vehicle model at plant.rate_hz, paced to plant.real_time_factor x wall time. With --clock system
// (hardware-in-the-loop and fault tests at 1x real time) its stamps are the host's monotonic clock,
// as a real drive's and gyro's would be, so the services can run on the system clock beside it.
// SIGUSR1 stops the pose fixes (a localisation outage, for fault tests), SIGUSR2 brings them back.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <random>
#include <thread>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "guidance/mission.hpp"
#include "sim/model/plant.hpp"
#include "sim/model/plant_config.hpp"
#include "sim/model/sensors.hpp"

namespace {

std::atomic<bool> g_fix_outage{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_fix_signal(int sig) {
  g_fix_outage.store(sig == SIGUSR1);
}

using PlantServiceParams = tp::sim::PlantConfig;

class PlantNode {
 public:
  PlantNode(tp::bus::ServiceContext& ctx, const PlantServiceParams& p)
      : ctx_(ctx), p_(p), plant_(p.plant), sensors_(p.sensors), health_(ctx.bus, ctx.service) {
    auto& b = ctx.bus;
    drive_r_ =
        b.reader<tp::msg::MotorDrive>(tp::bus::topic::kMotorDrive, tp::bus::qos::kCommands, false);
    clock_w_ = b.writer<tp::msg::Clock>(tp::bus::topic::kClock, tp::bus::qos::kClock);
    fb_w_ =
        b.writer<tp::msg::DriveFeedback>(tp::bus::topic::kDriveFeedback, tp::bus::qos::kSensors);
    gyro_w_ = b.writer<tp::msg::GyroSample>(tp::bus::topic::kGyroSample, tp::bus::qos::kSensors);
    fix_w_ = b.writer<tp::msg::PoseFix>(tp::bus::topic::kPoseFix, tp::bus::qos::kSensors);
    truth_w_ = b.writer<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth, tp::bus::qos::kState);
    if (p.drawbar_rate_hz > 0) {
      drawbar_w_ =
          b.writer<tp::msg::DrawbarPull>(tp::bus::topic::kDrawbarPull, tp::bus::qos::kSensors);
    }
    plant_.reset(p.start_x_m, p.start_y_m, p.start_yaw_rad);
  }

  void run() {
    const tp::time::Nanos dt = tp::time::from_seconds(1.0 / p_.rate_hz);
    const tp::time::Nanos clock_period = tp::time::from_seconds(p_.clock_period_s);
    const tp::time::Nanos truth_period = tp::time::from_seconds(1.0 / p_.truth_rate_hz);
    const tp::time::Nanos drawbar_period =
        p_.drawbar_rate_hz > 0 ? tp::time::from_seconds(1.0 / p_.drawbar_rate_hz) : 0;
    tp::time::Nanos t = 0, next_clock = 0, next_truth = 0, next_drawbar = 0;
    const auto wall0 = std::chrono::steady_clock::now();
    if (dynamic_cast<const tp::time::SystemClock*>(&ctx_.clock)) {
      if (p_.real_time_factor != 1.0)
        throw tp::params::ParamError("plant: --clock system runs at real time; --rtf must be 1");
      epoch_ = ctx_.clock.now();
    }
    std::cerr << "plant: start at (" << p_.start_x_m << ", " << p_.start_y_m << ", "
              << p_.start_yaw_rad << " rad), real-time factor " << p_.real_time_factor << "\n";
    health_.set(tp::msg::HEALTH_OK);
    while (!ctx_.stop.load()) {
      take_drive(t);
      plant_.step(tp::time::to_seconds(dt));
      t += dt;
      publish_sensors(t);
      if (t >= next_truth) {
        publish_truth(t);
        next_truth += truth_period;
      }
      if (drawbar_w_ && t >= next_drawbar) {
        publish_drawbar(t);
        next_drawbar += drawbar_period;
      }
      if (t >= next_clock) {
        tp::msg::Clock c;
        c.real_time_factor(p_.real_time_factor);
        c.paused(false);
        clock_w_->publish(c, epoch_ + t);
        health_.step(epoch_ + t);
        next_clock += clock_period;
        // Pace: simulated time t should be reached at wall0 + t / rtf.
        const auto target =
            wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(t / p_.real_time_factor));
        std::this_thread::sleep_until(target);
      }
    }
    health_.set(tp::msg::HEALTH_STOPPED);
    health_.step(epoch_ + t);
  }

 private:
  void take_drive(tp::time::Nanos t) {
    for (const auto& d : drive_r_->take()) {
      if (d.vehicle_id().to_string() != ctx_.bus.vehicle_id()) continue;
      if (!std::isfinite(d.left_rad_s()) || !std::isfinite(d.right_rad_s())) {
        ++bad_drive_;  // never let a NaN into the model: hold the motors instead
        if (bad_drive_ % 100 == 1)
          std::cerr << "plant: non-finite motor drive set-point rejected\n";
        enable_ = false;
        continue;
      }
      left_ = d.left_rad_s();
      right_ = d.right_rad_s();
      enable_ = d.enable();
      last_drive_ = t;
    }
    const bool fresh = tp::bus::age_s(t, last_drive_) <= p_.drive_timeout_s;
    plant_.set_drive(left_, right_, enable_ && fresh);
  }

  void publish_sensors(tp::time::Nanos t) {
    const auto out = sensors_.update(t, plant_.state());
    for (const auto& e : out.encoders) {
      tp::msg::DriveFeedback f;
      f.left_counts(e.left_counts);
      f.right_counts(e.right_counts);
      f.left_rad_s(e.left_rad_s);
      f.right_rad_s(e.right_rad_s);
      f.counts_per_rev(static_cast<std::uint32_t>(p_.sensors.encoder_counts_per_rev));
      fb_w_->publish(f, epoch_ + e.stamp_ns);
    }
    for (const auto& g : out.gyros) {
      tp::msg::GyroSample m;
      m.rate_rad_s(g.rate_rad_s);
      gyro_w_->publish(m, epoch_ + g.stamp_ns);
    }
    for (const auto& x : out.fixes) {
      if (!p_.publish_fixes || g_fix_outage.load()) break;
      tp::msg::PoseFix f;
      f.pose().x_m(x.x_m);
      f.pose().y_m(x.y_m);
      f.pose().yaw_rad(x.yaw_rad);
      std::copy(x.cov.begin(), x.cov.end(), f.cov().begin());
      f.source(tp::msg::FIX_SIMULATED);
      f.latency_s(tp::time::to_seconds(x.available_at_ns - x.capture_stamp_ns));
      fix_w_->publish(f, epoch_ + x.capture_stamp_ns);
    }
  }

  void publish_truth(tp::time::Nanos t) {
    const auto& s = plant_.state();
    tp::msg::PlantTruth m;
    m.pose().x_m(s.x_m);
    m.pose().y_m(s.y_m);
    m.pose().yaw_rad(s.yaw_rad);
    m.vx_m_s(s.vx_m_s);
    m.vy_m_s(s.vy_m_s);
    m.yaw_rate_rad_s(s.yaw_rate_rad_s);
    m.left_rad_s(s.left_rad_s);
    m.right_rad_s(s.right_rad_s);
    m.slip_left(s.slip_left);
    m.slip_right(s.slip_right);
    m.traction_left_n(s.traction_left_n);
    m.traction_right_n(s.traction_right_n);
    m.hose_fx_n(s.hose_fx_n);
    m.hose_fy_n(s.hose_fy_n);
    truth_w_->publish(m, epoch_ + t);
  }

  // The load cell: the hose pull of the plant's hose model, resolved in the body frame.
  void publish_drawbar(tp::time::Nanos t) {
    const auto& s = plant_.state();
    const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
    const double fx_body = c * s.hose_fx_n + sn * s.hose_fy_n;
    const double fy_body = -sn * s.hose_fx_n + c * s.hose_fy_n;
    tp::msg::DrawbarPull m;
    const double sd = p_.drawbar_noise_std_n;
    m.force_n(-fx_body + sd * unit_noise_(rng_));
    m.lateral_n(fy_body + sd * unit_noise_(rng_));
    drawbar_w_->publish(m, epoch_ + t);
  }

  tp::bus::ServiceContext& ctx_;
  PlantServiceParams p_;
  tp::sim::Plant plant_;
  tp::sim::SensorModel sensors_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Reader<tp::msg::MotorDrive>> drive_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::Clock>> clock_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::DriveFeedback>> fb_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::GyroSample>> gyro_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::PoseFix>> fix_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::PlantTruth>> truth_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::DrawbarPull>> drawbar_w_;
  std::mt19937 rng_{static_cast<std::mt19937::result_type>(p_.sensors.seed) + 7919u};
  std::normal_distribution<double> unit_noise_{0.0, 1.0};
  double left_ = 0, right_ = 0;
  bool enable_ = false;
  std::uint64_t bad_drive_ = 0;
  tp::time::Nanos last_drive_ = -1;
  // Added to every stamp: 0 on the simulation clock, the monotonic time at t = 0 on the system
  // clock.
  tp::time::Nanos epoch_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  PlantServiceParams p;
  tp::params::Registry reg;
  p.declare(reg);
  double rtf = 0;
  std::string start_from;
  tp::bus::ServiceSpec spec{
      "plant", "trackpilot simulated plant (motors, encoders, gyro, pose fixes)",
      [&] {
        if (rtf > 0) reg.set("plant.real_time_factor", std::to_string(rtf));
        if (!start_from.empty()) {
          const auto m = tp::guidance::load_mission_file(start_from);
          if (!m.start) throw tp::params::ParamError(start_from + ": mission has no start pose");
          p.start_x_m = m.start->x_m;
          p.start_y_m = m.start->y_m;
          p.start_yaw_rad = m.start->yaw_rad;
        }
        p.validate();
      },
      [&](CLI::App& app) {
        app.add_option("--rtf", rtf, "real-time factor (overrides plant.real_time_factor)");
        app.add_option("--start-from", start_from, "start at the start pose of this mission file")
            ->check(CLI::ExistingFile);
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    std::signal(SIGUSR1, on_fix_signal);
    std::signal(SIGUSR2, on_fix_signal);
    PlantNode node(ctx, p);
    node.run();
  });
}
