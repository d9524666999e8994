// tp-control: the paper's track-speed controller (Eq. 12-25) between guidance and motor I/O.
// Each step: take the newest navigation state and guidance reference, check both are fresh and
// active, run the controller, publish the sprocket speed command and health.
// Command authority: the command writer has control.ownership_strength, and motor_io follows the
// strongest live controller (bus/topics.hpp, authority), so a standby tp-control with a lower
// strength can run beside this one and takes over when it dies or its loop stalls.
#include <cmath>
#include <sstream>

#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "safety/input_check.hpp"

namespace {

using ControlServiceParams = tp::config::ControlConfig;

class ControlNode {
 public:
  ControlNode(tp::bus::ServiceContext& ctx, const ControlServiceParams& p)
      : ctx_(ctx),
        p_(p),
        controller_(p.controller, p.vehicle, p.curve()),
        health_(ctx.bus, ctx.service),
        gate_(monitor_, ctx.bus.vehicle_id()) {
    nav_r_ =
        ctx.bus.reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState, false);
    ref_r_ = ctx.bus.reader<tp::msg::GuidanceReference>(tp::bus::topic::kGuidanceReference,
                                                        tp::bus::qos::kState, false);
    cmd_w_ = ctx.bus.writer<tp::msg::TrackSpeedCommand>(
        tp::bus::topic::kTrackSpeedCommand, tp::bus::qos::kCommands, p.ownership_strength);
  }

  void run() {
    tp::bus::run_periodic(ctx_.clock, tp::time::from_seconds(1.0 / p_.rate_hz), ctx_.stop,
                          [&](tp::time::Nanos now) { step(now); });
  }

 private:
  void step(tp::time::Nanos now) {
    const double dt = last_ < 0 ? 1.0 / p_.rate_hz : tp::time::to_seconds(now - last_);
    last_ = now;
    namespace topic = tp::bus::topic;
    for (auto& n : nav_r_->take()) {
      if (!gate_.check(topic::kNavState, n.vehicle_id().to_string(), n.hdr().stamp_ns(), now,
                       tp::bus::stamp_policy(ctx_.clock, p_.nav_timeout_s)))
        continue;
      if (!tp::safety::all_finite({n.pose().yaw_rad(), n.speed_m_s(), n.yaw_rate_rad_s()})) {
        gate_.reject(topic::kNavState, tp::safety::Reject::NonFinite, now, "non-finite field");
        continue;
      }
      nav_ = n;
      nav_age_.taken(now, n.hdr().stamp_ns());
    }
    for (auto& r : ref_r_->take()) {
      if (!gate_.check(topic::kGuidanceReference, r.vehicle_id().to_string(), r.hdr().stamp_ns(),
                       now, tp::bus::stamp_policy(ctx_.clock, p_.reference_timeout_s)))
        continue;
      if (!tp::safety::all_finite({r.speed_m_s(), r.heading_rad(), r.heading_rate_rad_s()}) ||
          std::abs(r.speed_m_s()) > 10.0 || std::abs(r.heading_rate_rad_s()) > 10.0) {
        gate_.reject(topic::kGuidanceReference, tp::safety::Reject::OutOfRange, now,
                     "non-finite or out-of-range reference");
        continue;
      }
      ref_ = r;
      ref_age_.taken(now, r.hdr().stamp_ns());
    }
    std::string why_not;
    if (!nav_ || !nav_->valid()) {
      why_not = "no valid navigation";
    } else if (!nav_age_.fresh(now, p_.nav_timeout_s, ctx_.clock)) {
      why_not = "navigation stale";
    } else if (!ref_ || !ref_age_.fresh(now, p_.reference_timeout_s, ctx_.clock)) {
      why_not = "no fresh guidance reference";
    } else if (!ref_->active()) {
      why_not = "idle";
    }
    tp::msg::TrackSpeedCommand cmd;
    cmd.active(false);
    if (why_not.empty()) {
      tp::control::ControlInputs in;
      in.v_d_m_s = ref_->speed_m_s();
      in.psi_d_rad = ref_->heading_rad();
      in.psi_rate_d_rad_s = ref_->heading_rate_rad_s();
      in.v_m_s = nav_->speed_m_s();
      in.psi_rad = nav_->pose().yaw_rad();
      in.yaw_rate_rad_s = nav_->yaw_rate_rad_s();
      const auto out = controller_.update(in, dt > 0 ? dt : 1.0 / p_.rate_hz);
      if (out.valid) {
        cmd.active(true);
        cmd.left_rad_s(out.left_rad_s);
        cmd.right_rad_s(out.right_rad_s);
        cmd.slip_left(out.slip_left_d);
        cmd.slip_right(out.slip_right_d);
        health_.set(out.saturated ? tp::msg::HEALTH_WARN : tp::msg::HEALTH_OK,
                    out.saturated ? "controller saturated" : "");
      } else {
        why_not = "controller refused input: " + out.reason;
      }
    }
    if (!cmd.active()) {
      controller_.reset();
      const bool problem = why_not != "idle";
      health_.set(problem && was_active_ ? tp::msg::HEALTH_WARN : tp::msg::HEALTH_OK,
                  problem ? why_not : "");
    }
    if (const auto rejected = monitor_.recent(now)) health_.set(tp::msg::HEALTH_WARN, *rejected);
    was_active_ = cmd.active() || (was_active_ && why_not != "idle");
    cmd_w_->publish(cmd, now);
    health_.step(now);
  }

  tp::bus::ServiceContext& ctx_;
  ControlServiceParams p_;
  tp::control::TrackSpeedController controller_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Reader<tp::msg::NavState>> nav_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::GuidanceReference>> ref_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::TrackSpeedCommand>> cmd_w_;
  std::optional<tp::msg::NavState> nav_;
  std::optional<tp::msg::GuidanceReference> ref_;
  tp::bus::SampleAge nav_age_, ref_age_;  // timeouts that hold at any simulation speed
  tp::safety::InputMonitor monitor_;
  tp::safety::InputGate gate_;
  tp::time::Nanos last_ = -1;
  bool was_active_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ControlServiceParams p;
  tp::params::Registry reg;
  p.declare(reg);
  auto validate = [&] {
    p.validate(tp::bus::config_dir());
    // Each command asserts the writer's liveliness: with fewer than 3 a lease, a healthy primary
    // would lose the tracks to a standby between two of its commands.
    constexpr double kLease_s = tp::bus::authority::kLease_s;
    std::ostringstream why;
    why << "control.rate_hz: at least " << 3.0 / kLease_s
        << " Hz, 3 commands per command-authority lease of " << kLease_s << " s";
    tp::params::require(p.rate_hz * kLease_s >= 3.0 - 1e-9, why.str());
  };
  tp::bus::ServiceSpec spec{
      "control", "trackpilot track-speed controller (Eq. 12-25)", validate, {}};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    ControlNode node(ctx, p);
    node.run();
  });
}
