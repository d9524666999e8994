// tp::drive — the interface to the two track motor drivers.
//
// motor_io is the only process that holds a MotorDriver. Backends: the simulation one (talks to
// the plant over DDS, written in services/) and, later, the real BLDC drivers. Everything a driver
// is told has already passed tp::drive::CommandGate (limits, ramps, failsafe).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "time/clock.hpp"

namespace tp::drive {

/// One reading of the drivers' encoders.
struct Feedback {
  tp::time::Nanos stamp_ns = 0;   ///< bus-clock time of the reading [ns]
  std::int64_t left_counts = 0;   ///< left sprocket encoder, accumulated, forward positive [counts]
  std::int64_t right_counts = 0;  ///< right sprocket encoder [counts]
  double left_rad_s = 0.0;        ///< left sprocket speed, forward positive [rad/s]
  double right_rad_s = 0.0;       ///< right sprocket speed [rad/s]
  std::string fault;              ///< driver fault text; empty when healthy
};

class MotorDriver {
 public:
  virtual ~MotorDriver() = default;
  /// Commands the sprocket speeds [rad/s], forward positive. `enable` false means power the
  /// drivers down (coast/brake per hardware); the speeds are then ignored.
  virtual void command(double left_rad_s, double right_rad_s, bool enable) = 0;
  /// Every feedback reading since the last call, oldest first (empty if none arrived): each
  /// becomes one TrackOdometry sample, so the odometry keeps the encoders' rate whatever the
  /// phase between the drive loop and the drive.
  virtual std::vector<Feedback> read() = 0;
  /// Backend name for logs and health ("sim", "bldc-can", ...).
  virtual std::string name() const = 0;
  /// Encoder resolution at the sprocket [counts/rev]; 0 until known.
  virtual std::uint32_t counts_per_rev() const = 0;
  /// The drive's own command timeout [s] (> 0): the drive stops by itself when motor_io has
  /// not commanded it for this long (motor_io hung, killed or its cable pulled). Every backend
  /// must have one; motor_io refuses a driver without it.
  virtual double command_timeout_s() const = 0;
};

}  // namespace tp::drive
