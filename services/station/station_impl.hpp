// The station's bus side, shared by its commands (station.cpp) and the run loop (station_run.cpp).
#pragma once

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "bus/bus_clock.hpp"
#include "bus/mission_convert.hpp"
#include "bus/topics.hpp"
#include "station/station.hpp"

namespace tp::station {

/// Watches the vehicle's PathStatus stream in wall time: the link counts as lost when none came
/// for `timeout_s` (PathStatus is published at guidance's loop rate, so silence means the tether,
/// or the whole vehicle host, is gone). Wall time because a station on the bus clock sees that
/// clock stop with the link.
class LinkWatch {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;
  enum class Event { None, Lost, Back };

  LinkWatch(double timeout_s, TimePoint start) : timeout_s_(timeout_s), last_heard_(start) {}
  /// Call once per loop with whether a status of ours arrived since the last call.
  Event update(bool heard, TimePoint now) {
    if (heard) {
      const bool was_lost = lost_;
      if (was_lost) outage_s_ = seconds(now - last_heard_);
      lost_ = false;
      last_heard_ = now;
      return was_lost ? Event::Back : Event::None;
    }
    if (!lost_ && seconds(now - last_heard_) > timeout_s_) {
      lost_ = true;
      return Event::Lost;
    }
    return Event::None;
  }
  bool lost() const { return lost_; }
  /// Seconds [s, wall] since the last status.
  double silent_s(TimePoint now) const { return seconds(now - last_heard_); }
  /// Length [s, wall] of the outage that the last Back event ended.
  double last_outage_s() const { return outage_s_; }

 private:
  static double seconds(std::chrono::steady_clock::duration d) {
    return std::chrono::duration<double>(d).count();
  }
  double timeout_s_;
  TimePoint last_heard_;
  bool lost_ = false;
  double outage_s_ = 0;
};

/// One line describing a PathStatus: "mission 'x' running, progress 40 %, cross-track 0.008 m".
std::string describe(const msg::PathStatus& s);
/// Whether guidance paused the mission by itself because the operator link went silent.
bool paused_by_link_loss(const msg::PathStatus& s);

struct Station::Impl {
  bus::ServiceContext& ctx;
  StationParams p;
  std::unique_ptr<bus::Writer<msg::Mission>> mission_w;
  std::unique_ptr<bus::Writer<msg::MissionCommand>> cmd_w;
  std::unique_ptr<bus::Reader<msg::PathStatus>> status_r;
  std::unique_ptr<bus::Reader<msg::Health>> health_r;
  std::unique_ptr<bus::Reader<msg::NavState>> nav_r;
  std::unique_ptr<bus::Reader<msg::GuidanceReference>> ref_r;
  std::unique_ptr<bus::Reader<msg::PlantTruth>> truth_r;
  // Only for the monitor's warnings (lost fix, motor_io failsafe); made by watch_vehicle().
  std::unique_ptr<bus::Reader<msg::PoseFix>> fix_r;
  std::unique_ptr<bus::Reader<msg::TrackOdometry>> odo_r;
  /// motor_io's latch, for confirming that an arming command reached the drive.
  std::unique_ptr<bus::Reader<msg::TrackOdometry>> drive_r;
  std::map<std::string, msg::Health> health;
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  MonitorModel model;
  bus::VehicleTime vehicle_time;  ///< the vehicle's clock, for stamping commands
  // Ids differ between station runs (several may talk to one vehicle over a mission), so an
  // answer to an earlier run's command is never taken for ours.
  std::uint32_t next_command_id =
      static_cast<std::uint32_t>(
          (std::chrono::system_clock::now().time_since_epoch().count() ^ (::getpid() << 16)) &
          0x3fffffff) |
      1u;

  Impl(bus::ServiceContext& c, const StationParams& params);

  time::Nanos now() const { return std::max<time::Nanos>(ctx.clock.now(), 0); }
  /// Wall seconds since the station started: the monitor model's time base.
  double wall_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }
  /// Subscribes to PoseFix and TrackOdometry as well (monitor and run).
  void watch_vehicle();
  /// Feeds the monitor model: a NavState of any vehicle (others are skipped).
  void feed_nav(const msg::NavState& n);
  /// Takes PoseFix and TrackOdometry (if watched) into the monitor model.
  void poll_vehicle();
  /// The monitor model's view now, the link state given.
  MonitorView monitor_view(bool link_lost, double silent_s) {
    model.link(link_lost, silent_s);
    return model.view(wall_s());
  }
  void poll_health();
  /// Newest PathStatus of our vehicle seen during this call, if any.
  std::optional<msg::PathStatus> poll_status();
  /// Sends a command (id 0 for heartbeats) and returns its id.
  /// `resend_id` (not 0): the same command again, with that id and a fresh issue time.
  std::uint32_t send(std::uint8_t command, const std::string& mission_id,
                     std::uint32_t resend_id = 0);
  /// Waits (discovery_timeout_s) until guidance's Mission and MissionCommand readers match.
  /// Throws bus::RejoinBus when it has lasted rejoin_after_s() (StalledWait).
  bool wait_guidance();
  /// station.rejoin_after_s while this run may still join the bus again (ServiceContext::rejoins
  /// below station.rejoins), else 0 (never).
  double rejoin_after_s() const;
  /// What of the vehicle this station has not matched or heard yet (empty: all of it): the
  /// MissionCommand readers of guidance and motor_io, guidance's Mission reader and PathStatus,
  /// fusion's NavState, motor_io's TrackOdometry, and the Health of every vehicle service.
  std::vector<std::string> missing_vehicle_endpoints();
  /// Before a command that moves the vehicle: waits (discovery_timeout_s) until nothing is
  /// missing, printing what is each time that changes ("arm refused: ..."). False on timeout;
  /// throws bus::RejoinBus when the list stops changing (StalledWait) and a rejoin is left.
  bool wait_vehicle_endpoints(std::uint8_t command);
  /// Sends a command and waits for guidance to answer it; prints the refusal reason.
  bool command_and_wait(std::uint8_t command, const std::string& mission_id);
  /// After guidance accepted Arm/Start/Resume `id`: re-sends it until motor_io's odometry shows
  /// the tracks no longer latched (true), or answer_timeout_s passes (false, with the cause).
  bool wait_drive_armed(std::uint8_t command, const std::string& mission_id, std::uint32_t id);
  int upload(const tp::guidance::Mission& m);

  /// Waits (wall limit `timeout_s`) until NavState has been valid for `settle_s` of bus time.
  bool wait_nav_settled(double settle_s, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    time::Nanos valid_since = -1;
    std::uint64_t seen = ctx.bus.notifier().generation();
    while (!ctx.stop.load() && std::chrono::steady_clock::now() < until) {
      for (const auto& n : nav_r->take()) {
        if (n.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
        if (!n.valid()) {
          valid_since = -1;
        } else if (valid_since < 0) {
          valid_since = n.hdr().stamp_ns();
        } else if (time::to_seconds(n.hdr().stamp_ns() - valid_since) >= settle_s) {
          return true;
        }
      }
      seen = ctx.bus.notifier().wait(seen, std::chrono::milliseconds(100));
    }
    return false;
  }

  template <class Pred>
  std::optional<msg::PathStatus> wait_status(Pred pred, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::uint64_t seen = ctx.bus.notifier().generation();
    while (!ctx.stop.load() && std::chrono::steady_clock::now() < until) {
      poll_health();
      if (auto s = poll_status(); s && pred(*s)) return s;
      seen = ctx.bus.notifier().wait(seen, std::chrono::milliseconds(100));
    }
    return std::nullopt;
  }
};

}  // namespace tp::station
