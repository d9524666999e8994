// tp-fusion: the odometry-fusion EKF (track encoders + rate gyro + absolute pose fixes).
// Each step: take every encoder, gyro and fix sample since the last step, check each, feed them
// to the DDS-free core (tp::estimation::FusionStep, the one tp-sil and the bench runner call) in
// stamp order (late fixes are replayed inside the filter), publish the state predicted to now
// and health.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <variant>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "estimation/fusion_step.hpp"
#include "safety/input_check.hpp"

namespace {

using FusionServiceParams = tp::config::FusionConfig;

class FusionNode {
 public:
  FusionNode(tp::bus::ServiceContext& ctx, const FusionServiceParams& p)
      : ctx_(ctx),
        p_(p),
        core_(p.vehicle, p.ekf, p.valid_after_fixes),
        health_(ctx.bus, ctx.service),
        gate_(monitor_, ctx.bus.vehicle_id()) {
    auto& b = ctx.bus;
    odo_r_ = b.reader<tp::msg::TrackOdometry>(tp::bus::topic::kTrackOdometry,
                                              tp::bus::qos::kSensors, false);
    gyro_r_ = b.reader<tp::msg::YawRate>(tp::bus::topic::kYawRate, tp::bus::qos::kSensors, false);
    fix_r_ = b.reader<tp::msg::PoseFix>(tp::bus::topic::kPoseFix, tp::bus::qos::kSensors, false);
    nav_w_ = b.writer<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState);
    health_.set(tp::msg::HEALTH_STARTING, "waiting for the first pose fix");
  }

  void run() {
    tp::bus::run_periodic(ctx_.clock, tp::time::from_seconds(1.0 / p_.rate_hz), ctx_.stop,
                          [&](tp::time::Nanos now) { step(now); });
  }

 private:
  using Sample = std::variant<tp::msg::TrackOdometry, tp::msg::YawRate, tp::msg::PoseFix>;

  static tp::time::Nanos stamp_of(const Sample& s) {
    return std::visit([](const auto& m) { return m.hdr().stamp_ns(); }, s);
  }

  /// A sensor stream that went silent (a stopped driver, an unplugged gyro, a pair of DDS
  /// endpoints that matched but never delivered): the estimate goes on without it, so say so.
  std::optional<std::string> silent_sensor(tp::time::Nanos now) const {
    const auto quiet = [&](const tp::bus::SampleAge& a, const char* what,
                           const char* effect) -> std::optional<std::string> {
      if (a.fresh(now, p_.sensor_warn_s, ctx_.clock)) return std::nullopt;
      if (!a.any()) return std::string("no ") + what + " yet" + effect;
      char s[32];
      std::snprintf(s, sizeof s, "%.1f", a.age_s(now) / ctx_.clock.real_time_factor());
      return std::string("no ") + what + " for " + s + " s" + effect;
    };
    if (auto t = quiet(odo_age_, "track odometry", "")) return t;
    return quiet(gyro_age_, "gyro sample", ": yaw rate from the tracks, which slip");
  }

  void step(tp::time::Nanos now) {
    std::vector<Sample> in;
    namespace topic = tp::bus::topic;
    using tp::safety::Reject;
    // Sensors may arrive late (fixes are replayed at their capture time, up to the EKF's replay
    // window); from the future (beyond the clock's tolerance) they are never believed: one fix
    // stamped a day ahead would otherwise hold the filter there and invalidate it for good.
    const auto pol = tp::bus::stamp_policy(ctx_.clock, kMaxSensorAge_s);
    for (auto& m : odo_r_->take()) {
      if (!gate_.check(topic::kTrackOdometry, m.vehicle_id().to_string(), m.hdr().stamp_ns(), now,
                       pol))
        continue;
      if (!tp::safety::all_finite({m.left_rad_s(), m.right_rad_s()})) {
        gate_.reject(topic::kTrackOdometry, Reject::NonFinite, now, "non-finite speed");
        continue;
      }
      odo_age_.taken(now, m.hdr().stamp_ns());
      in.emplace_back(m);
    }
    for (auto& m : gyro_r_->take()) {
      if (!gate_.check(topic::kYawRate, m.vehicle_id().to_string(), m.hdr().stamp_ns(), now, pol))
        continue;
      if (!tp::safety::all_finite({m.rate_rad_s()}) || std::abs(m.rate_rad_s()) > 20.0) {
        gate_.reject(topic::kYawRate, Reject::OutOfRange, now, "non-finite or beyond 20 rad/s");
        continue;
      }
      gyro_age_.taken(now, m.hdr().stamp_ns());
      in.emplace_back(m);
    }
    for (auto& m : fix_r_->take()) {
      if (!gate_.check(topic::kPoseFix, m.vehicle_id().to_string(), m.hdr().stamp_ns(), now, pol))
        continue;
      bool finite = tp::safety::all_finite({m.pose().x_m(), m.pose().y_m(), m.pose().yaw_rad()});
      for (double c : m.cov()) finite = finite && std::isfinite(c);
      if (!finite) {
        gate_.reject(topic::kPoseFix, Reject::NonFinite, now, "non-finite pose or covariance");
        continue;
      }
      in.emplace_back(m);
    }
    std::stable_sort(in.begin(), in.end(),
                     [](const Sample& a, const Sample& b) { return stamp_of(a) < stamp_of(b); });
    std::string problem;
    for (const auto& s : in) {
      if (const auto* o = std::get_if<tp::msg::TrackOdometry>(&s)) {
        core_.on_tracks(o->hdr().stamp_ns(), o->left_rad_s(), o->right_rad_s());
      } else if (const auto* g = std::get_if<tp::msg::YawRate>(&s)) {
        core_.on_gyro(g->hdr().stamp_ns(), g->rate_rad_s());
      } else if (const auto* f = std::get_if<tp::msg::PoseFix>(&s)) {
        std::array<double, 9> cov;
        std::copy(f->cov().begin(), f->cov().end(), cov.begin());
        const auto r = core_.on_fix(f->hdr().stamp_ns(), f->pose().x_m(), f->pose().y_m(),
                                    f->pose().yaw_rad(), cov);
        if (r.status == tp::estimation::FixStatus::RejectedGate ||
            r.status == tp::estimation::FixStatus::RejectedInvalid ||
            r.status == tp::estimation::FixStatus::RejectedStale) {
          problem = std::string("pose fix rejected: ") + r.reason;
        }
      }
    }
    const auto sol = core_.publish_at(now);
    if (!sol) {
      health_.step(now);
      return;
    }
    const auto& e = sol->estimate;
    tp::msg::NavState n;
    n.pose().x_m(e.x_m);
    n.pose().y_m(e.y_m);
    n.pose().yaw_rad(e.yaw_rad);
    n.speed_m_s(e.speed_m_s);
    n.yaw_rate_rad_s(sol->yaw_rate_rad_s);
    n.slip_left(e.slip_left);
    n.slip_right(e.slip_right);
    n.gyro_bias_rad_s(e.gyro_bias_rad_s);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) n.cov()[r * 3 + c] = e.covariance[r * 6 + c];
    }
    n.since_fix_s(e.time_since_fix_s);
    const bool valid = sol->valid;
    n.valid(valid);
    nav_w_->publish(n, now);
    if (!e.valid) {
      health_.set(tp::msg::HEALTH_ERROR, "estimate invalid: no fix for too long");
    } else if (!valid) {
      health_.set(tp::msg::HEALTH_WARN,
                  "navigation not yet valid: " + std::to_string(core_.validity().accepted_run()) +
                      " of " + std::to_string(core_.validity().required()) +
                      " consecutive fixes accepted");
    } else if (const auto silent = silent_sensor(now)) {
      health_.set(tp::msg::HEALTH_WARN, *silent);
    } else if (e.time_since_fix_s > p_.fix_warn_s) {
      health_.set(tp::msg::HEALTH_WARN, "no pose fix accepted for " +
                                            std::to_string(static_cast<int>(e.time_since_fix_s)) +
                                            " s");
    } else if (!problem.empty()) {
      health_.set(tp::msg::HEALTH_WARN, problem);
    } else if (const auto rejected = monitor_.recent(now)) {
      health_.set(tp::msg::HEALTH_WARN, *rejected);
    } else {
      health_.set(tp::msg::HEALTH_OK, "");
    }
    health_.step(now);
  }

  tp::bus::ServiceContext& ctx_;
  FusionServiceParams p_;
  tp::estimation::FusionStep core_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Reader<tp::msg::TrackOdometry>> odo_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::YawRate>> gyro_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::PoseFix>> fix_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::NavState>> nav_w_;
  tp::bus::SampleAge odo_age_, gyro_age_;          ///< the last accepted encoder and gyro samples
  static constexpr double kMaxSensorAge_s = 10.0;  ///< older on arrival: stale, not replayed
  tp::safety::InputMonitor monitor_;
  tp::safety::InputGate gate_;
};

}  // namespace

int main(int argc, char** argv) {
  FusionServiceParams p;
  tp::params::Registry reg;
  p.declare(reg);
  tp::bus::ServiceSpec spec{"fusion", "trackpilot odometry fusion EKF", [&] { p.validate(); }, {}};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    FusionNode node(ctx, p);
    node.run();
  });
}
