// tp-guidance: LOS way-point guidance (Eq. 7-11) and the mission state machine.
// Each step: take uploaded missions and operator commands and answer them, take the newest
// navigation state, check it is fresh, run the executor, publish the reference and path status.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>

#include "bus/mission_convert.hpp"
#include "bus/service.hpp"
#include "bus/topics.hpp"
#include "config/process_config.hpp"
#include "guidance/drive_watch.hpp"
#include "safety/input_check.hpp"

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

/// Causes that the vehicle chose itself (not the operator, not the end of the path): Health WARN.
bool self_stop(tp::guidance::Cause c) {
  using tp::guidance::Cause;
  return c == Cause::NavLost || c == Cause::LinkLost || c == Cause::Drive ||
         c == Cause::DriveSilent || c == Cause::Geofence || c == Cause::Immobilised;
}

class GuidanceNode {
 public:
  GuidanceNode(tp::bus::ServiceContext& ctx, const GuidanceServiceParams& p)
      : ctx_(ctx),
        p_(p),
        exec_(p.guidance, p.executor),
        health_(ctx.bus, ctx.service),
        drive_watch_(p.odometry_timeout_s),
        gate_(monitor_, ctx.bus.vehicle_id()) {
    auto& b = ctx.bus;
    mission_r_ =
        b.reader<tp::msg::Mission>(tp::bus::topic::kMission, tp::bus::qos::kMission, false);
    cmd_r_ = b.reader<tp::msg::MissionCommand>(tp::bus::topic::kMissionCommand,
                                               tp::bus::qos::kCommands, false);
    nav_r_ = b.reader<tp::msg::NavState>(tp::bus::topic::kNavState, tp::bus::qos::kState, false);
    odo_r_ = b.reader<tp::msg::TrackOdometry>(tp::bus::topic::kTrackOdometry,
                                              tp::bus::qos::kSensors, false);
    ref_w_ = b.writer<tp::msg::GuidanceReference>(tp::bus::topic::kGuidanceReference,
                                                  tp::bus::qos::kState);
    status_w_ = b.writer<tp::msg::PathStatus>(tp::bus::topic::kPathStatus, tp::bus::qos::kState);
  }

  void run() {
    tp::bus::run_periodic(ctx_.clock, tp::time::from_seconds(1.0 / p_.rate_hz), ctx_.stop,
                          [&](tp::time::Nanos now) { step(now); });
  }

 private:
  /// The operator command expiry in clock seconds: command_expiry_s of wall time (at N x real
  /// time in simulation, N times as many bus seconds).
  double expiry_s() const {
    return tp::bus::stamp_policy(ctx_.clock, p_.command_expiry_s).max_age_s;
  }

  /// A fresh operator command or heartbeat: the link is as old as the newest PathStatus of ours
  /// the station had heard when it issued it (its echo), so a tether that only carries the
  /// station's traffic to us still ages out. An echo from our future is forged and ignored.
  void contact(const tp::msg::MissionCommand& c, tp::time::Nanos now) {
    const auto echo = static_cast<tp::time::Nanos>(c.status_stamp_ns());
    if (echo <= 0 || echo <= last_echo_ ||
        echo > now + tp::time::from_seconds(ctx_.clock.future_tolerance_s()))
      return;
    last_echo_ = echo;
    link_age_.taken(now, echo);
  }

  tp::safety::StampPolicy policy(double max_age_s) const {
    return tp::bus::stamp_policy(ctx_.clock, max_age_s);
  }

  bool nav_ok(tp::time::Nanos now) const {
    return nav_ && nav_->valid() && nav_age_.fresh(now, p_.nav_timeout_s, ctx_.clock);
  }

  void step(tp::time::Nanos now) {
    const double dt = last_ < 0 ? 1.0 / p_.rate_hz : tp::time::to_seconds(now - last_);
    last_ = now;
    namespace topic = tp::bus::topic;
    for (auto& n : nav_r_->take()) {
      if (!gate_.check(topic::kNavState, n.vehicle_id().to_string(), n.hdr().stamp_ns(), now,
                       policy(p_.nav_timeout_s)))
        continue;
      if (!tp::safety::all_finite({n.pose().x_m(), n.pose().y_m(), n.pose().yaw_rad(),
                                   n.slip_left(), n.slip_right()})) {
        gate_.reject(topic::kNavState, tp::safety::Reject::NonFinite, now, "non-finite field");
        continue;
      }
      nav_ = n;
      nav_age_.taken(now, n.hdr().stamp_ns());
    }
    for (auto& o : odo_r_->take()) {
      if (!gate_.check(topic::kTrackOdometry, o.vehicle_id().to_string(), o.hdr().stamp_ns(), now,
                       policy(p_.odometry_timeout_s)))
        continue;
      drive_watch_.on_odometry(o.latched(), tp::time::to_seconds(now));
    }
    for (const auto& m : mission_r_->take()) {
      if (m.vehicle_id().to_string() != ctx_.bus.vehicle_id()) {
        gate_.reject(topic::kMission, tp::safety::Reject::Foreign, now, "from another vehicle");
        continue;
      }
      const std::string id = m.mission_id().to_string();
      // A mission is durable (transient local: no age limit) but never from the future.
      const auto stamp = tp::safety::judge_stamp(now, m.hdr().stamp_ns(), policy(0).future_only());
      if (stamp != tp::safety::Reject::None) {
        reason_ = "mission '" + id + "' rejected: stamped " +
                  std::to_string(tp::time::to_seconds(m.hdr().stamp_ns() - now)) +
                  " s in the future";
        gate_.reject(topic::kMission, stamp, now, reason_);
        std::cerr << "guidance: " << reason_ << "\n";
        continue;
      }
      try {
        // The vehicle's own limits, whatever the station checked (or was forced past).
        const auto mission = tp::bus::from_msg(m);
        auto limits = p_.limits;
        limits.region = p_.region;
        tp::guidance::validate_mission(mission, limits);
        const auto r = exec_.load(mission);
        reason_ = r.accepted ? "" : "mission '" + id + "' rejected: " + r.reason;
      } catch (const std::exception& e) {
        reason_ = "mission '" + id + "' rejected: " + e.what();
      }
      if (!reason_.empty()) std::cerr << "guidance: " << reason_ << "\n";
    }
    if (unmatched_since_ && unmatched_peers().empty()) unmatched_since_.reset();
    for (const auto& c : cmd_r_->take()) {
      // An operator command is judged by its issue time: one older than command_expiry_s (a
      // resume clicked during an outage, delivered when the link returns) is refused, and an
      // expired heartbeat does not count as contact.
      const bool fresh = gate_.check(topic::kMissionCommand, c.vehicle_id().to_string(),
                                     c.hdr().stamp_ns(), now, policy(p_.command_expiry_s));
      if (c.vehicle_id().to_string() != ctx_.bus.vehicle_id()) continue;
      if (c.command() == tp::msg::CMD_HEARTBEAT) {
        if (fresh) contact(c, now);
        continue;
      }
      const auto cmd = to_command(c.command());
      if (fresh && cmd && hold_for_peers(*cmd)) continue;
      last_command_id_ = c.command_id();
      const auto* loaded = exec_.mission();
      if (!fresh) {
        answer(false, "command expired or from the future: issued " +
                          std::to_string(tp::time::to_seconds(now - c.hdr().stamp_ns())) +
                          " s ago (limit " + std::to_string(expiry_s()) + " s)");
      } else if (!cmd) {
        answer(false, "unknown command value " + std::to_string(c.command()));
      } else if (!c.mission_id().to_string().empty() && loaded &&
                 c.mission_id().to_string() != loaded->id) {
        answer(false, std::string(tp::guidance::to_string(*cmd)) + ": for mission '" +
                          c.mission_id().to_string() + "' but '" + loaded->id + "' is loaded");
      } else {
        contact(c, now);
        const auto r = exec_.command(*cmd, nav_ok(now), unmatched_peers());
        answer(r.accepted, r.accepted ? "" : r.reason);
      }
    }
    const bool nav_valid = nav_ok(now);
    const double x = nav_ ? nav_->pose().x_m() : 0, y = nav_ ? nav_->pose().y_m() : 0,
                 yaw = nav_ ? nav_->pose().yaw_rad() : 0;
    const double link_age = link_age_.any() ? std::max(0.0, link_age_.age_s(now)) : 0.0;
    tp::guidance::StepExtras extras;
    extras.region = &p_.region;
    // motor_io latched or silent (the DDS-free rule tp-sil and the bench runner call).
    drive_watch_.set_wall_scale(ctx_.clock.real_time_factor());
    drive_watch_.judge(tp::time::to_seconds(now), exec_.state() == tp::guidance::State::Running,
                       extras);
    if (nav_) extras.slip = 0.5 * (std::abs(nav_->slip_left()) + std::abs(nav_->slip_right()));
    const auto out =
        exec_.step(x, y, yaw, nav_valid, dt > 0 ? dt : 1.0 / p_.rate_hz, link_age, extras);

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
    st.stop_cause(static_cast<std::uint8_t>(exec_.cause()));
    status_w_->publish(st, now);

    // Paused or failed by itself, not by the operator: warn with the typed cause.
    const bool self_stopped =
        (out.state == tp::guidance::State::Paused || out.state == tp::guidance::State::Failed) &&
        self_stop(exec_.cause());
    const auto rejected = monitor_.recent(now);
    if (self_stopped) {
      health_.set(tp::msg::HEALTH_WARN, exec_.reason());
    } else if (rejected) {
      health_.set(tp::msg::HEALTH_WARN, *rejected);
    } else {
      health_.set(tp::msg::HEALTH_OK, "");
    }
    health_.step(now);
  }

  /// A fresh Arm, Start or Resume while a vehicle peer is unmatched is held, not answered, for
  /// up to kPeerWait_s of wall time: the station sends an unanswered command again each second
  /// (same id, fresh issue time), and the repeat is answered once the peers have matched. The
  /// station's view of the vehicle can be complete a moment before guidance's own (under loss,
  /// each pair matches in its own time). Still unmatched after that, the command is refused,
  /// naming the peers (MissionExecutor::command).
  bool hold_for_peers(tp::guidance::Command cmd) {
    using tp::guidance::Command;
    if (cmd != Command::Arm && cmd != Command::Start && cmd != Command::Resume) return false;
    const std::string missing = unmatched_peers();
    const auto wall = std::chrono::steady_clock::now();
    if (missing.empty()) return false;
    if (!unmatched_since_) {
      unmatched_since_ = wall;
      std::cerr << "guidance: " << tp::guidance::to_string(cmd)
                << " held: not yet matched on the vehicle: " << missing << "\n";
    }
    return wall - *unmatched_since_ < std::chrono::duration<double>(kPeerWait_s);
  }
  static constexpr double kPeerWait_s = 5.0;

  /// The vehicle peers a mission needs that guidance has not matched: it arms and starts only
  /// once fusion's navigation, control's reader of the reference and motor_io's odometry are
  /// connected (secured: their key exchange done).
  std::string unmatched_peers() const {
    std::string m;
    const auto add = [&](int matched, const char* what) {
      if (matched >= 1) return;
      m += (m.empty() ? "" : "; ") + std::string(what);
    };
    add(nav_r_->matched(), "NavState writer (fusion)");
    add(ref_w_->matched(), "GuidanceReference reader (control)");
    add(odo_r_->matched(), "TrackOdometry writer (motor_io)");
    return m;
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
  std::unique_ptr<tp::bus::Reader<tp::msg::TrackOdometry>> odo_r_;
  std::unique_ptr<tp::bus::Writer<tp::msg::GuidanceReference>> ref_w_;
  std::unique_ptr<tp::bus::Writer<tp::msg::PathStatus>> status_w_;
  std::optional<tp::msg::NavState> nav_;
  tp::time::Nanos last_echo_ = 0;          // newest PathStatus stamp a station echoed back
  tp::bus::SampleAge nav_age_, link_age_;  // timeouts that hold at any sim speed
  tp::guidance::DriveWatch drive_watch_;
  tp::safety::InputMonitor monitor_;
  tp::safety::InputGate gate_;
  std::optional<std::chrono::steady_clock::time_point> unmatched_since_;  // hold_for_peers()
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
