// tp::estimation — what the fusion process publishes, DDS-free: the EKF fed in stamp order, the
// navigation validity with its fix hysteresis (NavValidity), and the yaw rate NavState carries.
//
// The yaw rate: the gyro (its estimated bias removed) is the better measurement while it is
// fresh (the newest accepted sample less than kGyroFresh_s old), the filter's kinematic rate from
// the tracks and slips otherwise. The controller's heading damping uses it.
//
// The validity: a fix that re-initialised the filter (a genuine jump) restarts the count of
// consecutive accepted fixes; an accepted or initialising fix adds one; a rejected fix (gated,
// invalid, stale) restarts it. No clocks inside: every input and publish_at() carry their stamp.
#pragma once

#include <array>
#include <optional>

#include "estimation/nav_validity.hpp"
#include "estimation/track_ekf.hpp"

namespace tp::estimation {

/// One NavState as fusion publishes it.
struct NavSolution {
  NavEstimate estimate;       ///< the filter predicted to the publish time
  double yaw_rate_rad_s = 0;  ///< NavState.yaw_rate_rad_s: gyro - bias while fresh, else kinematic
  bool valid = false;         ///< NavState.valid: the filter's verdict with the fix hysteresis
};

class FusionStep {
 public:
  /// The newest accepted gyro sample is used for the yaw rate while younger than this [s].
  static constexpr double kGyroFresh_s = 0.2;

  /// Throws tp::params::ParamError on bad parameters (TrackEkf). `valid_after_fixes` >= 1.
  FusionStep(const tp::vehicle::VehicleParams& vehicle, const EkfParams& params,
             int valid_after_fixes);

  /// Inputs, in stamp order (the caller sorts what arrived since its last step).
  InputStatus on_tracks(Nanos stamp, double left_rad_s, double right_rad_s) {
    return ekf_.on_tracks(stamp, left_rad_s, right_rad_s);
  }
  InputStatus on_gyro(Nanos stamp, double rate_rad_s);
  FixResult on_fix(Nanos capture_stamp, double x_m, double y_m, double yaw_rad,
                   const std::array<double, 9>& cov);

  /// The NavState for `now` [ns]; nullopt while the filter is not initialised (fusion publishes
  /// nothing then). Advances the validity hysteresis: call once per published state.
  std::optional<NavSolution> publish_at(Nanos now);

  const TrackEkf& ekf() const { return ekf_; }
  const NavValidity& validity() const { return validity_; }

 private:
  TrackEkf ekf_;
  NavValidity validity_;
  double last_gyro_rad_s_ = 0;
  Nanos last_gyro_stamp_ = -1;
};

}  // namespace tp::estimation
