// The operator's side of the bus (the seed of the surface station): upload a mission, arm,
// start, follow progress, and report how well the vehicle tracked the path.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus/service.hpp"
#include "eval/run_eval.hpp"
#include "guidance/feasibility.hpp"
#include "guidance/mission.hpp"
#include "station/monitor_model.hpp"

namespace tp::station {

struct StationParams {
  double progress_period_s = 10.0;    ///< bus time between progress lines
  double heartbeat_period_s = 1.0;    ///< bus time between heartbeats (link-loss policy)
  double answer_timeout_s = 20.0;     ///< wall time to wait for the vehicle to answer
  double run_timeout_factor = 3.0;    ///< give up after this x (path length / mean speed) + 60 s
  double discovery_timeout_s = 20.0;  ///< wall time to wait for guidance to appear on the bus
  /// A wait for guidance that has lasted this wall time, or a wait for the vehicle's endpoints
  /// whose missing list has not changed for it, ends the participant and joins again as a new
  /// one (bus::RejoinBus), at most `rejoins` times; 0: never.
  double rejoin_after_s = 10.0;
  int rejoins = 1;
  double link_timeout_s = 3.0;  ///< wall time without PathStatus: the link counts as lost
  double link_wait_s = 300.0;   ///< run: wall time to wait for a lost link to come back
  /// run: a completed mission whose max cross-track or navigation error (estimate vs truth, in
  /// simulation) exceeds these is reported "degraded" with the figure (exit 5), not "completed".
  double degraded_cross_track_m = 0.5;
  double degraded_nav_error_m = 0.5;
  bool auto_resume = false;  ///< run: resume a mission the vehicle paused for link loss, once back
  /// Pre-upload checks: the vehicle and soil (vehicle.*, soil.*, deploy/config/vehicle.yaml),
  /// station.feasibility.* (the model's thresholds) and the mission limits, mission.* and the
  /// operating region region.* (feasibility.limits), named as on the vehicle.
  tp::guidance::FeasibilityParams feasibility;
  MonitorConfig monitor;  ///< station.monitor.*: stale/fix/ETA thresholds of the monitor

  void declare(tp::params::Registry& r, const std::string& prefix = "station.");
  void validate() const;
};

/// tp-station validate: reads the mission file (YAML or CSV), prints every feasibility finding
/// to `out` and a verdict line. Returns 0 when feasible (warnings allowed), 1 with errors, 2 when
/// the file cannot be read or parsed.
int validate_mission_file(const std::string& path, const StationParams& p, std::ostream& out);

/// The check upload and run make first: prints the findings (stderr) and returns 0 when the
/// mission may be sent, 2 when not. `force` sends a mission with feasibility errors anyway (its
/// findings printed), but never one outside the mission limits or malformed (validate_mission
/// with effective_limits: region, speed, K*L, link loss, NaN, repeated points, ...).
int check_before_upload(const std::string& path, const StationParams& p, bool force);

class Station {
 public:
  Station(bus::ServiceContext& ctx, const StationParams& params);
  ~Station();

  /// Upload, arm, start, follow to the end, disarm; write the run files into out_dir (if not
  /// empty). Returns 0 when the mission completed, non-zero otherwise (reason printed).
  /// A link loss (no PathStatus for link_timeout_s) is reported, and so is the vehicle's state
  /// when the link is back; with auto_resume a mission paused by the vehicle's link-loss policy
  /// is resumed. Gives up (code 4) when the link stays down for link_wait_s.
  int run_mission(const tp::guidance::Mission& mission, const std::string& out_dir);
  /// Upload only; returns 0 when guidance accepted it, 2 when the mission is outside the
  /// mission limits (validate_mission with effective_limits; not sent), 3 when not accepted.
  int upload(const tp::guidance::Mission& mission);
  /// Send one command (arm, disarm, start, pause, resume, abort) and wait for the answer.
  int command(const std::string& name);
  /// Print state lines until stopped.
  int monitor();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tp::station
