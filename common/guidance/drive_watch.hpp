// tp::guidance — how guidance judges motor_io from its TrackOdometry, for StepExtras: the drive
// has latched a fault stop (drive_stopped), or has gone silent (drive_silent).
//
// A latch counts only once it has held for latch_grace_s since the later of the latch and the
// start of running: motor_io stays latched (Startup, or the previous stop) until the operator's
// Start or Resume reaches it, one status cycle after guidance went to Running. No clocks inside:
// the caller passes its clock's seconds.
#pragma once

#include <limits>

#include "guidance/executor.hpp"

namespace tp::guidance {

class DriveWatch {
 public:
  /// odometry_timeout_s [s]: no odometry for longer than this while running is drive_silent.
  /// latch_grace_s [s]: see above (0.5 s in the guidance service).
  explicit DriveWatch(double odometry_timeout_s, double latch_grace_s = 0.5)
      : odometry_timeout_s_(odometry_timeout_s), grace_s_(latch_grace_s) {}

  /// A fresh TrackOdometry taken at now_s [s], with its latched flag.
  void on_odometry(bool latched, double now_s) {
    odometry_s_ = now_s;
    if (!latched) {
      latched_ = false;
    } else if (!latched_) {
      latched_ = true;
      latched_s_ = now_s;
    }
  }

  /// Free-running simulation at N x real time: the timeout and the grace hold in wall time, N x
  /// as many clock seconds (MotorIoStep::set_wall_scale's rule). 1 on a vehicle.
  void set_wall_scale(double k) { scale_ = k >= 1.0 ? k : 1.0; }

  /// Sets extras.drive_stopped and extras.drive_silent for a step at now_s [s]; `running`: the
  /// executor is in state Running before this step.
  void judge(double now_s, bool running, StepExtras& extras) {
    if (running && !was_running_) latched_s_ = now_s;
    was_running_ = running;
    extras.drive_stopped = latched_ && now_s - latched_s_ > grace_s_ * scale_;
    extras.drive_silent = !(now_s - odometry_s_ <= odometry_timeout_s_ * scale_);
  }

 private:
  double odometry_timeout_s_, grace_s_;
  double scale_ = 1.0;
  double odometry_s_ = -std::numeric_limits<double>::infinity();
  double latched_s_ = 0;
  bool latched_ = false, was_running_ = false;
};

}  // namespace tp::guidance
