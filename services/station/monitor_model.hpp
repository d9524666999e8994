// What the operator's terminal monitor shows (tp-station monitor, and run's progress lines),
// computed from the samples the station received and the time they arrived — no DDS here, so
// the logic is unit-tested on its own (tests/unit/station_monitor).
//
// Lines: the vehicle (pose, speed, heading, navigation and fix age), the path (state, progress,
// cross-track error, remaining length, ETA), and one compact health line of every service seen
// (name=OK/WARN/ERROR/STARTING/STOPPED, or STALE when its Health stopped coming).
// Warnings, each one line: a stale topic (NavState, PathStatus, a service's Health not seen for
// more than stale_after_s), a lost fix (NavState.since_fix_s above fix_lost_s, or no PoseFix for
// fix_lost_s once fixes were seen), invalid navigation, failsafes (motor_io's gate holding the
// tracks because commands went stale, a service in WARN/ERROR with its reason, the mission
// paused by the vehicle for link loss, or failed), and the station's own link lost.
//
// Times: `t_s` is the station's monotonic wall time [s] (the bus clock stops with the link, so
// staleness is judged on the wall clock). ETA = remaining / mean NavState speed over the last
// eta_window_s, in vehicle (bus) seconds — equal to wall seconds on a real vehicle.
#pragma once

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tp::station {

struct MonitorConfig {
  double stale_after_s = 3.0;        ///< a topic not seen for longer is stale [s, wall]
  double fix_lost_s = 5.0;           ///< fix older than this (since_fix_s, or no PoseFix) [s]
  double eta_window_s = 10.0;        ///< mean speed over this window for the ETA [s, wall]
  double min_eta_speed_m_s = 0.005;  ///< slower: no ETA (the vehicle is stopped) [m/s]
};

enum class HealthLevel { Starting, Ok, Warn, Error, Stopped };
const char* to_string(HealthLevel h);

struct NavSample {
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double speed_m_s = 0;
  double since_fix_s = 0;
  bool valid = false;
};

struct PathSample {
  std::string mission_id;
  std::string state;    ///< "running", "paused", ... (bus::mission_state_name)
  double progress = 0;  ///< [0, 1]
  double cross_track_m = 0;
  double remaining_m = 0;
  std::string reason;
  bool paused_by_link_loss = false;
};

struct HealthSample {
  std::string service;
  HealthLevel level = HealthLevel::Starting;
  std::string error;
};

/// motor_io's command gate (TrackOdometry.gate_state).
enum class GateState { Disarmed, Idle, Active, Stale, Stopping };

struct MonitorView {
  std::vector<std::string> lines;     ///< "vehicle: ...", "path: ...", "health: ..."
  std::vector<std::string> warnings;  ///< without a "WARNING:" prefix
  std::optional<double> eta_s;        ///< when the mission runs and the vehicle moves
};

class MonitorModel {
 public:
  MonitorModel(const MonitorConfig& config, double start_s);

  void nav(const NavSample& s, double t_s);
  void path(const PathSample& s, double t_s);
  void health(const HealthSample& s, double t_s);
  void fix(double t_s);  ///< a PoseFix of our vehicle arrived
  void gate(GateState g, double t_s);
  /// The station's link watch: lost and for how long nothing came.
  void link(bool lost, double silent_s);

  MonitorView view(double t_s) const;

 private:
  template <class T>
  struct Seen {
    std::optional<T> value;
    double at_s = 0;
  };
  std::optional<double> eta(double t_s) const;
  void stale(std::vector<std::string>& w, const char* topic, double at_s, bool seen,
             double t_s) const;

  MonitorConfig c_;
  double start_s_;
  Seen<NavSample> nav_;
  Seen<PathSample> path_;
  std::map<std::string, Seen<HealthSample>> health_;
  Seen<bool> fix_;
  Seen<GateState> gate_;
  std::deque<std::pair<double, double>> speeds_;  // (t_s, speed)
  bool link_lost_ = false;
  double link_silent_s_ = 0;
};

}  // namespace tp::station
