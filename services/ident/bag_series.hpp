// A recorded run file (services/recorder, SQLite) as the time series the slip-curve
// identification needs (ident/straight_run.hpp), decoded with the recorder's own codecs. Only
// topics a real vehicle records are read: track angles from TrackOdometry (motor_io) or
// DriveFeedback (the drives' encoder counts), the position over ground from PoseFix (absolute
// fixes) or NavState (the fused estimate; its speed when there are no poses), the load from
// DrawbarPull (load cell). Times are the samples' bus stamps [s].
#pragma once

#include <string>

#include "ident/straight_run.hpp"

namespace tp::ident {

struct BagSeriesOptions {
  std::string vehicle_id;       ///< empty: the vehicle of the first track sample
  std::string tracks = "auto";  ///< "odometry", "feedback" or "auto" (odometry if recorded)
  std::string ground = "auto";  ///< "fix", "nav" or "auto" (fixes if recorded)
};

struct BagSeries {
  RunSeries series;
  std::string vehicle_id;
  std::string tracks_topic, ground_topic, load_topic;  ///< which topics were used
};

/// Throws tp::recorder::BagError for an unreadable file, tp::ident::IdentError when a needed
/// topic was not recorded (naming it and what would do instead).
BagSeries read_bag_series(const std::string& path, const BagSeriesOptions& o);

}  // namespace tp::ident
