// tp::eval — how well a run followed its mission: the figures of the paper's Sections 4-5
// (maximum and RMS tracking error, heading and speed error, time), a trajectory CSV and plots
// like Fig. 6-8 and 12-17. Used by the station (over the bus) and the in-process simulation, so
// both report the same numbers.
#pragma once

#include <string>
#include <vector>

#include "guidance/mission.hpp"
#include "guidance/path.hpp"

namespace tp::eval {

/// One instant of a run. Desired values are what guidance asked for at that instant.
/// A navigation estimate is compared with the truth only when their stamps are at most this far
/// apart [s, bus time]: after a link outage the first truth samples would otherwise be compared
/// with the estimate from before it, and the vehicle's motion in between counted as nav error.
/// A sample without a contemporary estimate takes the truth as its estimate (no error counted).
constexpr double kNavPairing_s = 0.5;

struct RunSample {
  double t_s = 0;           ///< [s] since the mission started
  double x_m = 0, y_m = 0;  ///< true (or, without truth, estimated) mass-centre position
  double yaw_rad = 0;       ///< heading
  double speed_m_s = 0;     ///< forward speed
  double desired_heading_rad = 0;
  double desired_speed_m_s = 0;
  double slip_left = 0, slip_right = 0;
  double est_x_m = 0, est_y_m = 0;  ///< the navigation estimate, for comparison
};

struct RunSummary {
  std::string mission_id;
  std::string outcome;  ///< "completed", "aborted", "failed", "timeout", ...
  double duration_s = 0;
  double max_cross_track_m = 0;  ///< max distance from the path polyline
  double rms_cross_track_m = 0;
  double max_heading_error_rad = 0;  ///< |psi_d - psi|, excluding the first settle_s
  double rms_heading_error_rad = 0;
  double rms_speed_error_m_s = 0;  ///< excluding the first settle_s
  double max_nav_error_m = 0;      ///< |estimate - truth|
  double path_length_m = 0;
  std::size_t samples = 0;
  double settle_s = 0;  ///< start transient excluded from heading and speed errors
};

/// Evaluates samples against the mission's path. Heading and speed errors skip the first
/// `settle_s` seconds (the start from rest); the cross-track error counts from the start.
RunSummary evaluate(const tp::guidance::Mission& mission, const std::vector<RunSample>& samples,
                    const std::string& outcome, double settle_s = 10.0);

/// One line for a terminal.
std::string format_summary(const RunSummary& s);
/// The summary as a JSON object.
std::string to_json(const RunSummary& s);

/// Writes <dir>/summary.json, <dir>/trajectory.csv, <dir>/trajectory.png (desired path vs actual,
/// like Fig. 6) and <dir>/history.png (heading, speed and cross-track error vs time, like
/// Fig. 7). Creates dir. Throws std::runtime_error when a file cannot be written.
void write_run_files(const std::string& dir, const tp::guidance::Mission& mission,
                     const std::vector<RunSample>& samples, const RunSummary& summary);

}  // namespace tp::eval
