// tp-guidance: LOS way-point guidance (Eq. 7-11) and the mission state machine.
// Each step: take uploaded missions and operator commands and answer them, take the newest
// navigation state, check it is fresh, run the executor, publish the reference and path status.
#include <cmath>
#include <iostream>

#include "bus/mission_convert.hpp"
#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"

namespace {

using GuidanceServiceParams = tp::config::GuidanceConfig;

std::optional<tp::guidance::Command> to_command(std::uint8_t c) {
  using tp::guidance::Command;
  switch (c) {
    case tp::msg::CMD_ARM:
      return Command::Arm;
    case tp::msg::CMD_DISARM:
      return Command::Disarm;
    case tp::msg::CMD_START:
      return Command::Start;
    case tp::msg::CMD_PAUSE:
      return Command::Pause;
    case tp::msg::CMD_RESUME:
      return Command::Resume;
    case tp::msg::CMD_ABORT:
      return Command::Abort;
    default:
      return std::nullopt;
  }
}

std::uint8_t to_msg_state(tp::guidance::State s) {
  using tp::guidance::State;
  switch (s) {
    case State::Idle:
      return tp::msg::MS_IDLE;
    case State::Loaded:
      return tp::msg::MS_LOADED;
    case State::Armed:
      return tp::msg::MS_ARMED;
    case State::Running:
      return tp::msg::MS_RUNNING;
    case State::Paused:
      return tp::msg::MS_PAUSED;
    case State::Completed:
      return tp::msg::MS_COMPLETED;
    case State::Aborted:
      return tp::msg::MS_ABORTED;
    case State::Failed:
      return tp::msg::MS_FAILED;
  }
  return tp::msg::MS_IDLE;
}

class GuidanceNode {
 public:
  GuidanceNode(tp::bus::ServiceContext& ctx, const GuidanceServiceParams& p)
      : ctx_(ctx), p_(p), exec_(p.guidance, p.executor), health_(ctx.bus, ctx.service) {
    auto& b = ctx.bus;
    mission_r_ =
        b.reader<tp::msg::Mission>(tp::bus::topic::kMission, tp::bus::qos::kMission, false);
    cmd_r_ = b.reader<tp::msg::MissionCommand>(tp::bus::topic::kMissionCommand,
                                               tp::bus::qos::kCommands, false);
    nav_r_ = b.reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState, false);
    ref_w_ = b.writer<tp::msg::GuidanceReference>(tp::bus::topic::kGuidanceReference,
                                                  tp::bus::qos::kState);
    status_w_ = b.writer<tp::msg::PathStatus>(tp::bus::topic::kPathStatus, tp::bus::qos::kState);
  }

  void run() {
    tp::bus::run_periodic(ctx_.clock, tp::time::from_seconds(1.0 / p_.rate_hz), ctx_.stop,
                          [&](tp::time::Nanos now) { step(now); });
  }

 private:
  bool mine(const std::string& vehicle_id) const { return vehicle_id == ctx_.bus.vehicle_id(); }

  bool nav_ok(tp::time::Nanos now) const {
    return nav_ && nav_->valid() && nav_age_.age_s(now) <= p_.nav_timeout_s;
  }

  void step(tp::time::Nanos now) {
    const double dt = last_ < 0 ? 1.0 / p_.rate_hz : tp::time::to_seconds(now - last_);
    last_ = now;
    for (auto& n : nav_r_->take()) {
      if (mine(n.vehicle_id().to_string())) {
        nav_ = n;
        nav_age_.taken(now, n.hdr().stamp_ns());
      }
    }
    for (const auto& m : mission_r_->take()) {
      if (!mine(m.vehicle_id().to_string())) continue;
      const std::string id = m.mission_id().to_string();
      try {
        const auto r = exec_.load(tp::bus::from_msg(m));
        reason_ = r.accepted ? "" : "mission '" + id + "' rejected: " + r.reason;
      } catch (const std::exception& e) {
        reason_ = "mission '" + id + "' rejected: " + e.what();
      }
      if (!reason_.empty()) std::cerr << "guidance: " << reason_ << "\n";
    }
    for (const auto& c : cmd_r_->take()) {
      if (!mine(c.vehicle_id().to_string())) continue;
      link_age_.taken(now, now);
      if (c.command() == tp::msg::CMD_HEARTBEAT) continue;
      last_command_id_ = c.command_id();
      const auto cmd = to_command(c.command());
      const auto* loaded = exec_.mission();
      if (!cmd) {
        answer(false, "unknown command value " + std::to_string(c.command()));
      } else if (!c.mission_id().to_string().empty() && loaded &&
                 c.mission_id().to_string() != loaded->id) {
        answer(false, std::string(tp::guidance::to_string(*cmd)) + ": for mission '" +
                          c.mission_id().to_string() + "' but '" + loaded->id + "' is loaded");
      } else {
        const auto r = exec_.command(*cmd, nav_ok(now));
        answer(r.accepted, r.accepted ? "" : r.reason);
      }
    }
    const bool nav_valid = nav_ok(now);
    const double x = nav_ ? nav_->pose().x_m() : 0, y = nav_ ? nav_->pose().y_m() : 0,
                 yaw = nav_ ? nav_->pose().yaw_rad() : 0;
    const double link_age = link_age_.any() ? link_age_.age_s(now) : 0.0;
    const auto out = exec_.step(x, y, yaw, nav_valid, dt > 0 ? dt : 1.0 / p_.rate_hz, link_age);

    tp::msg::GuidanceReference ref;
    ref.active(out.active);
    ref.speed_m_s(out.active ? out.reference.speed_m_s : 0.0);
    ref.heading_rad(out.reference.heading_rad);
    ref.heading_rate_rad_s(out.active ? out.reference.heading_rate_rad_s : 0.0);
    ref_w_->publish(ref, now);

    tp::msg::PathStatus st;
    st.mission_id(exec_.mission() ? exec_.mission()->id : "");
    st.state(to_msg_state(out.state));
    st.segment(static_cast<std::uint32_t>(out.status.segment));
    st.u(out.status.u);
    st.cross_track_m(out.status.cross_track_m);
    st.along_track_m(out.status.along_track_m);
    st.progress(out.status.progress);
    st.remaining_m(out.status.remaining_m);
    st.los_point().x_m(out.status.los.x_m);
    st.los_point().y_m(out.status.los.y_m);
    st.last_command_id(last_command_id_);
    st.last_command_accepted(last_accepted_);
    const std::string why =
        !reason_.empty() ? reason_
        : (out.state == tp::guidance::State::Failed || out.state == tp::guidance::State::Paused)
            ? exec_.reason()
            : "";
    st.reason(why.substr(0, 127));
    status_w_->publish(st, now);

    // Paused or failed by itself (navigation or link lost), not by the operator: warn.
    const std::string& why_state = exec_.reason();
    const bool self_stopped =
        (out.state == tp::guidance::State::Paused || out.state == tp::guidance::State::Failed) &&
        (why_state.rfind("nav lost", 0) == 0 || why_state.rfind("link lost", 0) == 0);
    health_.set(self_stopped ? tp::msg::HEALTH_WARN : tp::msg::HEALTH_OK,
                self_stopped ? why_state : "");
    health_.step(now);
  }

  void answer(bool accepted, const std::string& reason) {
    last_accepted_ = accepted;
    reason_ = reason;
    if (!accepted) std::cerr << "guidance: command refused: " << reason << "\n";
  }

  tp::bus::ServiceContext& ctx_;
  GuidanceServiceParams p_;
  tp::guidance::MissionExecutor exec_;
  tp::bus::HealthReporter health_;
  std::unique_ptr<tp::bus::Reader<tp::msg::Mission>> mission_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::MissionCommand>> cmd_r_;
  std::unique_ptr<tp::bus::Reader<tp::msg::NavState>> nav_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::GuidanceReference>> ref_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::PathStatus>> status_w_;
  std::optional<tp::msg::NavState> nav_;
  tp::bus::SampleAge nav_age_, link_age_;  // timeouts that hold at any simulation speed
  std::uint32_t last_command_id_ = 0;
  bool last_accepted_ = false;
  std::string reason_;
  tp::time::Nanos last_ = -1;
};

}  // namespace

int main(int argc, char** argv) {
  GuidanceServiceParams p;
  tp::params::Registry reg;
  p.declare(reg);
  tp::bus::ServiceSpec spec{
      "guidance", "trackpilot LOS guidance and mission state machine", [&] { p.validate(); }, {}};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    GuidanceNode node(ctx, p);
    node.run();
  });
}
