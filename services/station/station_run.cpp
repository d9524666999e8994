// tp-station run: upload, arm, start, follow the mission to its end, and ride out link losses.
#include <cmath>
#include <functional>
#include <iomanip>
#include <thread>

#include "guidance/path.hpp"
#include "station/station_impl.hpp"

namespace tp::station {

using namespace std::chrono_literals;
namespace msg = tp::msg;

namespace {

/// What the run loop does about the operator link: says when it is lost, reports the vehicle's
/// state when it is back, and with auto_resume resumes a mission that the vehicle paused because
/// of the loss (policy stop). Retries a refused or unanswered resume while the vehicle stays
/// paused, so a resume lost on a flapping tether does not strand the run.
class LinkResync {
 public:
  using TimePoint = LinkWatch::TimePoint;
  LinkResync(const StationParams& p, std::string vehicle_id,
             std::function<std::uint32_t(std::uint8_t)> send, TimePoint start)
      : p_(p),
        vehicle_id_(std::move(vehicle_id)),
        send_(std::move(send)),
        watch_(p.link_timeout_s, start) {}

  /// Once per loop pass with the status that arrived in it, if any.
  void update(const std::optional<msg::PathStatus>& arrived, TimePoint wall) {
    if (arrived) last_ = arrived;
    switch (watch_.update(arrived.has_value(), wall)) {
      case LinkWatch::Event::Lost:
        ++losses_;
        std::cerr << std::fixed << std::setprecision(1) << "station: link lost: no status from "
                  << "vehicle '" << vehicle_id_ << "' for " << watch_.silent_s(wall)
                  << " s; last known: " << (last_ ? describe(*last_) : "nothing") << "\n";
        break;
      case LinkWatch::Event::Back:
        longest_s_ = std::max(longest_s_, watch_.last_outage_s());
        std::cerr << std::fixed << std::setprecision(1) << "station: link back after "
                  << watch_.last_outage_s() << " s: " << describe(*last_) << "\n";
        break;
      case LinkWatch::Event::None:
        break;
    }
    if (last_ && !watch_.lost()) resync(*last_, wall);
  }

  bool lost() const { return watch_.lost(); }
  double silent_s(TimePoint wall) const { return watch_.silent_s(wall); }
  int losses() const { return losses_; }
  double longest_s() const { return longest_s_; }

 private:
  void resync(const msg::PathStatus& st, TimePoint wall) {
    if (resume_id_ != 0 && st.last_command_id() == resume_id_) {
      resume_id_ = 0;
      if (st.last_command_accepted()) {
        std::cerr << "station: resume accepted (state " << bus::mission_state_name(st.state())
                  << ")\n";
        next_resume_ = TimePoint{};  // a later pause may be resumed at once
      } else {
        std::cerr << "station: 'resume' refused: " << st.reason().to_string()
                  << "; trying again in 2 s\n";
        next_resume_ = wall + 2s;
      }
    }
    if (st.state() != msg::MS_PAUSED) {
      link_paused_ = false;
      return;
    }
    if (!link_paused_ && paused_by_link_loss(st)) {
      link_paused_ = true;
      std::cerr << "station: the vehicle paused itself (link-loss policy stop): "
                << st.reason().to_string() << "\n";
      if (!p_.auto_resume)
        std::cerr << "station: resume it with 'tp-station command resume', or run with "
                     "--resume-after-link-loss\n";
    }
    if (!link_paused_ || !p_.auto_resume || wall < next_resume_) return;
    std::cerr << (resume_id_ != 0 ? "station: no answer to resume; sending it again\n"
                                  : "station: sending resume (--resume-after-link-loss)\n");
    resume_id_ = send_(msg::CMD_RESUME);
    next_resume_ = wall + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(p_.answer_timeout_s));
  }

  const StationParams& p_;
  std::string vehicle_id_;
  std::function<std::uint32_t(std::uint8_t)> send_;
  LinkWatch watch_;
  std::optional<msg::PathStatus> last_;
  bool link_paused_ = false;
  std::uint32_t resume_id_ = 0;
  TimePoint next_resume_{};
  int losses_ = 0;
  double longest_s_ = 0;
};

}  // namespace

int Station::run_mission(const tp::guidance::Mission& m, const std::string& out_dir) {
  Impl& s = *impl_;
  // No watch_vehicle() here: run keeps off the sensor-rate topics (PoseFix, TrackOdometry at
  // 100 Hz) so it adds no load to the vehicle's loop; motor_io's failsafes reach it via Health
  // and a lost fix via NavState.since_fix_s.
  if (int rc = s.upload(m); rc != 0) return rc;
  if (!s.command_and_wait(msg::CMD_ARM, m.id)) return 3;
  // As an operator would: start only once the navigation solution has been valid for a while
  // (the first fixes of a localiser that is still starting up, filter slips still settling).
  if (!s.wait_nav_settled(2.0, s.p.discovery_timeout_s)) {
    std::cerr << "station: navigation not valid after " << s.p.discovery_timeout_s
              << " s; not starting\n";
    s.command_and_wait(msg::CMD_DISARM, m.id);
    return 3;
  }
  if (!s.command_and_wait(msg::CMD_START, m.id)) {
    s.send(msg::CMD_DISARM, m.id);
    return 3;
  }
  const tp::guidance::Path path(m.waypoints);
  double mean_speed = 0;
  for (const auto& w : m.waypoints) mean_speed += w.speed_m_s / m.waypoints.size();
  const double limit_s =
      s.p.run_timeout_factor * path.length_m() / std::max(mean_speed, 0.01) + 60.0;
  // t0 must be a time on the station's own clock: on the bus clock, commands can go out (stamped
  // from the vehicle's PathStatus) before the station's clock reader has its first sample, and a
  // t0 of 0 would put the run timeout behind it at once.
  const auto clock_wait =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(s.p.discovery_timeout_s);
  while (s.ctx.clock.now() < 0 && !s.ctx.stop.load() &&
         std::chrono::steady_clock::now() < clock_wait)
    std::this_thread::sleep_for(20ms);
  const time::Nanos t0 = s.now();
  time::Nanos next_progress = t0, next_heartbeat = t0;
  std::vector<tp::eval::RunSample> samples;
  std::optional<msg::NavState> nav;
  std::optional<msg::GuidanceReference> ref;
  std::optional<msg::PathStatus> status;
  std::string outcome = "stopped";
  auto last_clock_move = std::chrono::steady_clock::now();
  time::Nanos last_now = s.now();
  LinkResync link(
      s.p, s.ctx.bus.vehicle_id(), [&](std::uint8_t c) { return s.send(c, m.id); },
      last_clock_move);
  std::uint64_t seen = s.ctx.bus.notifier().generation();
  while (!s.ctx.stop.load()) {
    seen = s.ctx.bus.notifier().wait(seen, 50ms);
    const time::Nanos now = s.now();
    s.poll_health();
    // Only our vehicle's samples: another vehicle may share the domain.
    const std::string& me = s.ctx.bus.vehicle_id();
    for (auto& n : s.nav_r->take()) {
      if (n.vehicle_id().to_string() != me) continue;
      s.feed_nav(n);
      nav = n;
    }
    s.poll_vehicle();
    for (auto& r : s.ref_r->take())
      if (r.vehicle_id().to_string() == me) ref = r;
    const auto wall = std::chrono::steady_clock::now();
    const auto arrived = s.poll_status();
    if (arrived) status = arrived;
    link.update(arrived, wall);
    if (link.lost()) {
      // A station on the bus clock sees it stop with the link: that is not the plant stopping.
      last_clock_move = wall;
      if (link.silent_s(wall) > s.p.link_wait_s) {
        outcome = "link lost";
        std::cerr << "station: the link has been down for " << s.p.link_wait_s
                  << " s; giving up (the vehicle acts on its own link-loss policy)\n";
        break;
      }
    }
    const bool have_truth = s.truth_r->matched() > 0;
    auto record = [&](double x, double y, double yaw, double v, double sl, double sr,
                      time::Nanos stamp) {
      tp::eval::RunSample r;
      r.t_s = time::to_seconds(stamp - t0);
      r.x_m = x;
      r.y_m = y;
      r.yaw_rad = yaw;
      r.speed_m_s = v;
      r.slip_left = sl;
      r.slip_right = sr;
      r.desired_heading_rad = ref ? ref->heading_rad() : yaw;
      r.desired_speed_m_s = ref ? ref->speed_m_s() : 0;
      const bool paired = nav && std::abs(time::to_seconds(nav->hdr().stamp_ns() - stamp)) <=
                                     tp::eval::kNavPairing_s;
      r.est_x_m = paired ? nav->pose().x_m() : x;
      r.est_y_m = paired ? nav->pose().y_m() : y;
      if (r.t_s >= 0) samples.push_back(r);
    };
    if (have_truth) {
      for (auto& t : s.truth_r->take()) {
        if (t.vehicle_id().to_string() != me) continue;
        record(t.pose().x_m(), t.pose().y_m(), t.pose().yaw_rad(), t.vx_m_s(), t.slip_left(),
               t.slip_right(), t.hdr().stamp_ns());
      }
    } else if (nav) {
      record(nav->pose().x_m(), nav->pose().y_m(), nav->pose().yaw_rad(), nav->speed_m_s(),
             nav->slip_left(), nav->slip_right(), nav->hdr().stamp_ns());
    }
    if (now >= next_heartbeat) {
      s.send(msg::CMD_HEARTBEAT, m.id);
      next_heartbeat = now + time::from_seconds(s.p.heartbeat_period_s);
    }
    if (status && !link.lost() && now >= next_progress) {
      std::cerr << std::fixed << std::setprecision(1) << "station: t=" << time::to_seconds(now - t0)
                << " s  " << bus::mission_state_name(status->state()) << "  progress "
                << std::setprecision(0) << 100 * status->progress() << " %  segment "
                << status->segment() << "  cross-track " << std::setprecision(3)
                << status->cross_track_m() << " m  remaining " << std::setprecision(2)
                << status->remaining_m() << " m";
      const MonitorView v = s.monitor_view(link.lost(), link.silent_s(wall));
      if (v.eta_s) {
        std::cerr << "  ETA " << std::setprecision(0) << *v.eta_s << " s";
      } else {
        std::cerr << "  ETA --";
      }
      std::cerr << "\nstation:   " << v.lines.front() << "\nstation:   " << v.lines.back() << "\n";
      for (const auto& w : v.warnings) std::cerr << "station: WARNING: " << w << "\n";
      next_progress = now + time::from_seconds(s.p.progress_period_s);
    }
    if (status && status->mission_id().to_string() == m.id) {
      const auto st = status->state();
      if (st == msg::MS_COMPLETED || st == msg::MS_ABORTED || st == msg::MS_FAILED) {
        outcome = bus::mission_state_name(st);
        if (st != msg::MS_COMPLETED)
          std::cerr << "station: mission " << outcome << ": " << status->reason().to_string()
                    << "\n";
        break;
      }
    }
    if (time::to_seconds(now - t0) > limit_s) {
      outcome = "timeout";
      std::cerr << "station: mission not finished after " << limit_s << " s; aborting\n";
      s.send(msg::CMD_ABORT, m.id);
      break;
    }
    if (now != last_now) {
      last_now = now;
      last_clock_move = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_clock_move > 15s) {
      outcome = "clock stopped";
      std::cerr << "station: the bus clock has not moved for 15 s (is the plant running?)\n";
      break;
    }
  }
  if (link.losses() > 0)
    std::cerr << std::fixed << std::setprecision(1) << "station: the link was lost "
              << link.losses() << " time(s), longest " << link.longest_s() << " s\n";
  if (outcome != "link lost") s.command_and_wait(msg::CMD_DISARM, m.id);
  auto summary = tp::eval::evaluate(m, samples, outcome);
  // Reaching the end of the path is not success when the vehicle was far off it, or did not
  // know where it was: say so, with the figures.
  // The mission's own tolerance where it gives one, else the station's.
  const double xt_limit = m.tolerance.cross_track_m.value_or(s.p.degraded_cross_track_m);
  const double nav_limit = m.tolerance.nav_error_m.value_or(s.p.degraded_nav_error_m);
  if (summary.outcome == "completed" &&
      (summary.max_cross_track_m > xt_limit || summary.max_nav_error_m > nav_limit)) {
    summary.outcome = "degraded";
    std::cerr << std::fixed << std::setprecision(3)
              << "station: mission DEGRADED: reached the end with max cross-track "
              << summary.max_cross_track_m << " m (limit " << xt_limit << " m"
              << (m.tolerance.cross_track_m ? ", the mission's" : "")
              << ") and max navigation error " << summary.max_nav_error_m << " m (limit "
              << nav_limit << " m" << (m.tolerance.nav_error_m ? ", the mission's" : "") << ")\n";
  }
  std::cout << tp::eval::format_summary(summary) << std::endl;
  if (!out_dir.empty()) {
    tp::eval::write_run_files(out_dir, m, samples, summary);
    std::cout << "station: wrote " << out_dir
              << "/summary.json, trajectory.csv, trajectory.png, history.png" << std::endl;
  }
  if (summary.outcome == "degraded") return 5;
  return outcome == "completed" ? 0 : 4;
}

}  // namespace tp::station
