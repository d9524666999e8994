// tp::ident — one point of the net-force vs slip curve from one straight run under a load.
//
// In a steady straight run the tracks' total net force (thrust minus motion resistance, Eq. 1)
// balances the pull of the load, so the point is (slip, mean load): slip from Eq. 4-5 with the
// sprocket speeds of the encoders and the vehicle's speed over ground (absolute fixes or a
// navigation estimate), the load from a load cell. Only what a real vehicle records is used.
//
// The steady window: the track speed plateau (mean sprocket speed within `plateau_tol` of its
// level, the level being the median of the speeds above half the maximum), longest stretch,
// less `settle_s` after it starts (the vehicle accelerating, the motors lagging) and
// `end_margin_s` before it ends.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "ident/slip_fit.hpp"

namespace tp::ident {

/// What one run recorded, each series in time order (times [s] on one clock).
struct RunSeries {
  std::vector<double> track_t_s;
  std::vector<double> left_angle_rad, right_angle_rad;  ///< cumulative sprocket angles [rad]
  /// Position over ground (world frame [m]); used when it has >= 3 samples in the window.
  std::vector<double> pos_t_s, x_m, y_m;
  /// Heading [rad] at pos_t_s (same length as x_m) or empty: straightness check only.
  std::vector<double> yaw_rad;
  /// Forward speed [m/s] (navigation estimate); used when there are no positions.
  std::vector<double> speed_t_s, speed_m_s;
  std::vector<double> load_t_s, load_n;  ///< drawbar pull [N], positive holding back
};

struct RunOptions {
  double sprocket_radius_m = 0.05;
  double half_gauge_m = 0.275;  ///< b, for the per-track slips
  double settle_s = 2.0;
  double end_margin_s = 0.5;
  double plateau_tol = 0.03;
  double min_window_s = 3.0;
  /// Fixed load [N] instead of the recorded one (a dead weight with no load cell); NaN: recorded.
  double load_override_n = std::numeric_limits<double>::quiet_NaN();
  /// Window [s] given by hand (both finite): skips the plateau search.
  double window_t0_s = std::numeric_limits<double>::quiet_NaN();
  double window_t1_s = std::numeric_limits<double>::quiet_NaN();
};

struct RunPoint {
  SlipPoint point;                         ///< (mean slip of both tracks, mean load)
  double t0_s = 0, t1_s = 0;               ///< the steady window
  double left_rad_s = 0, right_rad_s = 0;  ///< mean sprocket speeds in it
  double speed_m_s = 0;                    ///< speed over ground in it
  double yaw_rate_rad_s = 0;               ///< from the heading (0 without one)
  double slip_left = 0, slip_right = 0;
  double load_std_n = 0;          ///< spread of the load cell in the window
  double heading_change_deg = 0;  ///< over the window (0 without a heading)
  std::string speed_source;       ///< "positions" or "speed"
  std::string load_source;        ///< "load cell" or "given"
};

/// Throws IdentError with the reason: too few samples, no plateau, window too short, no speed
/// or load samples in the window, the vehicle not moving forward.
RunPoint analyse_run(const RunSeries& s, const RunOptions& o);

}  // namespace tp::ident
