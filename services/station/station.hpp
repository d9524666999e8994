// The operator's side of the bus (the seed of the surface station): upload a mission, arm,
// start, follow progress, and report how well the vehicle tracked the path.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus/service.hpp"
#include "eval/run_eval.hpp"
#include "guidance/mission.hpp"

namespace tp::station {

struct StationParams {
  double progress_period_s = 10.0;    ///< bus time between progress lines
  double heartbeat_period_s = 1.0;    ///< bus time between heartbeats (link-loss policy)
  double answer_timeout_s = 20.0;     ///< wall time to wait for the vehicle to answer
  double run_timeout_factor = 3.0;    ///< give up after this x (path length / mean speed) + 60 s
  double discovery_timeout_s = 20.0;  ///< wall time to wait for guidance to appear on the bus

  void declare(tp::params::Registry& r, const std::string& prefix = "station.");
  void validate() const;
};

class Station {
 public:
  Station(bus::ServiceContext& ctx, const StationParams& params);
  ~Station();

  /// Upload, arm, start, follow to the end, disarm; write the run files into out_dir (if not
  /// empty). Returns 0 when the mission completed, non-zero otherwise (reason printed).
  int run_mission(const tp::guidance::Mission& mission, const std::string& out_dir);
  /// Upload only; returns 0 when guidance accepted it.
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
