// A mission run rebuilt from a bag: the mission (from the recorded Mission topic), its outcome
// (from PathStatus) and the samples tp::eval evaluates and plots, taken the way the station
// takes them live: the true pose from PlantTruth when it was recorded (simulation), else the
// navigation estimate, each paired with the newest guidance reference and navigation state at
// or before its bus stamp. Time runs from the first RUNNING PathStatus of the mission.
#pragma once

#include <string>
#include <vector>

#include "eval/run_eval.hpp"
#include "guidance/mission.hpp"
#include "recorder/bag.hpp"

namespace tp::recorder {

struct TimeSeries {
  std::vector<double> t_s;   ///< [s] since the mission started
  std::vector<double> a, b;  ///< two channels (left/right, measured/desired ...)
};

struct RunData {
  tp::guidance::Mission mission;
  std::string vehicle_id;
  std::string outcome;  ///< "completed", "aborted", "failed", "not finished", "not started"
  bool truth = false;   ///< samples come from PlantTruth (else NavState)
  std::vector<tp::eval::RunSample> samples;
  TimeSeries slip_est;     ///< NavState slip_left, slip_right [-]
  TimeSeries slip_true;    ///< PlantTruth slip_left, slip_right [-] (empty without truth)
  TimeSeries cross_track;  ///< a: PathStatus.cross_track_m (guidance, signed) [m]
  TimeSeries track_cmd;    ///< TrackSpeedCommand left_rad_s, right_rad_s [rad/s]
  TimeSeries track_meas;   ///< TrackOdometry left_rad_s, right_rad_s [rad/s]
};

/// Rebuilds the run of `mission_id` (empty: the mission that was started last, or the last one
/// uploaded) for the vehicle that mission was sent to. Throws BagError when the bag holds no
/// usable mission or no pose of the vehicle.
RunData load_run(const BagReader& bag, const std::string& mission_id = "");

/// Writes summary.json, trajectory.csv, trajectory.png and history.png (tp::eval), plus
/// slip.png (estimated vs true slip), cross_track.png and tracks.png into `dir`. Returns the
/// file names written.
std::vector<std::string> write_run_plots(const RunData& run, const std::string& dir);

}  // namespace tp::recorder
