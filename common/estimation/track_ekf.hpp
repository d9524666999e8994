// tp::estimation::TrackEkf — track-odometry EKF with late-fix replay.
//
// The future work of Hong et al. ("an Extended Kalman filter algorithm to reduce sonar noise"):
// sprocket speeds drive the slip kinematics of Eq. 4-5 (see track_model.hpp), the fibre-optic
// rate gyro corrects the slip difference and its own bias, and absolute pose fixes (overhead
// vision on the test bed, USBL/LBL at sea) correct the pose and the slip sum.
//
// Inputs may arrive in any order of their stamps: every input is kept, with the filter state after
// it, for `history_s`; an input stamped in the past (a vision fix 100-300 ms late, an acoustic fix
// seconds late) is applied at its stamp and the later inputs are replayed, so the result equals
// that of the same input delivered on time. Inputs older than the history are rejected as stale.
// Time passes only through the stamps; the filter reads no clock. Not thread-safe: the fusion
// service calls it from one thread.
#pragma once

#include <array>
#include <deque>
#include <vector>

#include "estimation/ekf_params.hpp"
#include "estimation/track_model.hpp"
#include "time/clock.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::estimation {

using tp::time::Nanos;

enum class InputStatus { Accepted, RejectedInvalid, RejectedStale };

enum class FixStatus {
  Accepted,         ///< fused
  Initialised,      ///< first fix (or init()): the pose was set from it
  Reinitialised,    ///< gated repeatedly but self-consistent: a genuine jump, the pose was reset
  RejectedGate,     ///< NIS above the chi-square gate; the state is unchanged
  RejectedStale,    ///< stamped before the history
  RejectedInvalid,  ///< non-finite value or covariance not symmetric positive definite
};

struct FixResult {
  FixStatus status = FixStatus::RejectedInvalid;
  double nis = 0;           ///< normalised innovation squared (0 when not computed)
  const char* reason = "";  ///< why, for logs (static string)
};

/// The fused navigation state. World frame (x along the bed, y across, yaw CCW from +x in
/// (-pi, pi]); SI units. All fields are finite; they are zero while not initialised.
struct NavEstimate {
  Nanos stamp_ns = 0;        ///< time the estimate refers to [ns, bus clock]
  bool initialised = false;  ///< a fix (or init()) has set the pose
  bool valid = false;        ///< initialised and not (fix-starved and too uncertain)
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double speed_m_s = 0;                  ///< body forward speed from the tracks and estimated slips
  double yaw_rate_rad_s = 0;             ///< kinematic yaw rate from the tracks and estimated slips
  double slip_left = 0, slip_right = 0;  ///< [-]
  double gyro_bias_rad_s = 0;
  /// Row-major 6x6, order [x_m, y_m, yaw_rad, slip_left, slip_right, gyro_bias_rad_s].
  std::array<double, 36> covariance{};
  double position_std_m = 0;    ///< standard deviation along the worst horizontal axis [m]
  double time_since_fix_s = 0;  ///< since the last accepted (or initialising) fix [s]
  double tracks_age_s = 0;      ///< since the last sprocket speeds [s] (0 when none yet)
};

/// Counters of what happened to inputs when they arrived (replays do not count again).
struct EkfStats {
  long tracks = 0, gyros = 0, fixes_accepted = 0, fixes_initialised = 0, fixes_gated = 0;
  long rejected_stale = 0, rejected_invalid = 0;
  long replays = 0;  ///< inputs that arrived out of stamp order and caused a replay
};

class TrackEkf {
 public:
  /// Validates both parameter sets; throws tp::params::ParamError on a bad one.
  TrackEkf(const tp::vehicle::VehicleParams& vehicle, const EkfParams& params);

  /// Measured sprocket speeds [rad/s] (positive drives forward) at `stamp` [ns]; held until the
  /// next ones, or until track_timeout_s after which they count as zero.
  InputStatus on_tracks(Nanos stamp, double left_rad_s, double right_rad_s);
  /// Rate gyro sample [rad/s], CCW positive (yaw rate plus bias) at `stamp` [ns].
  InputStatus on_gyro(Nanos stamp, double rate_rad_s);
  /// Absolute pose fix captured at `capture_stamp` [ns]: world position [m], yaw [rad], and its
  /// 3x3 covariance (row-major, order x, y, yaw; [m^2, rad^2]). The first fix initialises.
  FixResult on_fix(Nanos capture_stamp, double x_m, double y_m, double yaw_rad,
                   const std::array<double, 9>& cov);
  /// Sets the pose at `stamp` as a fix that is never gated. Slip and bias estimates (and their
  /// covariance) are kept when already initialised: they describe the vehicle, not its pose.
  FixResult init(Nanos stamp, double x_m, double y_m, double yaw_rad,
                 const std::array<double, 9>& cov);
  /// Forgets everything (history, state, statistics).
  void reset();

  bool initialised() const { return current_.initialised; }
  /// State after the newest input.
  NavEstimate estimate() const;
  /// State at `stamp` [ns]: predicted forward from the newest input with the held sprocket
  /// speeds, or taken from the history when earlier. Not initialised (all zero) when `stamp` is
  /// before the history. Does not change the filter.
  NavEstimate estimate_at(Nanos stamp) const;
  const EkfStats& stats() const { return stats_; }
  const EkfParams& params() const { return p_; }

 private:
  struct Rejected {
    Eigen::Vector3d nu;
    Eigen::Matrix3d S;
  };
  /// Everything an input changes; a copy is kept after every input for replay.
  struct Filter {
    bool initialised = false;
    Nanos t = 0;  // time the state refers to
    StateVector x = StateVector::Zero();
    StateMatrix P = StateMatrix::Zero();
    double left_rad_s = 0, right_rad_s = 0;
    bool have_tracks = false;
    Nanos tracks_stamp = 0;
    Nanos last_fix_stamp = 0;
    // Gyro window: samples since window_start, and the sprocket angles turned since then.
    Nanos window_start = 0;
    int gyro_samples = 0;
    double gyro_sum_rad_s = 0, left_angle_rad = 0, right_angle_rad = 0;
    std::vector<Rejected> rejected;  // innovations of the current run of gated fixes
  };
  enum class Kind { Tracks, Gyro, Fix, Init };
  struct Event {
    Nanos stamp = 0;
    Kind kind = Kind::Tracks;
    double a = 0, b = 0, c = 0;  // tracks: left, right; gyro: rate; fix: x, y, yaw
    Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
    Filter after;
  };

  FixResult insert(Event e);
  /// insert() for a sensor input; counts it in `accepted_counter` when accepted.
  InputStatus insert_input(Event e, long& accepted_counter);
  FixResult apply(Filter& f, const Event& e) const;
  FixResult apply_fix(Filter& f, const Event& e) const;
  void predict_to(Filter& f, Nanos t) const;
  void set_pose(Filter& f, const Event& e) const;
  bool apply_gyro(Filter& f, const Event& e) const;
  bool consistent(const std::vector<Rejected>& runs) const;
  NavEstimate make_estimate(const Filter& f, Nanos stamp) const;
  bool stale(Nanos stamp) const;
  void prune();

  tp::vehicle::VehicleParams v_;
  EkfParams p_;
  double gate_;
  std::deque<Event> events_;  // sorted by stamp; equal stamps keep their arrival order
  Filter base_;               // state before events_.front()
  bool pruned_ = false;
  Nanos base_stamp_ = 0;  // stamp of the newest pruned input
  Filter current_;        // == events_.back().after
  EkfStats stats_;
};

const char* to_string(FixStatus s);
const char* to_string(InputStatus s);

}  // namespace tp::estimation
