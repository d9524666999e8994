#include "estimation/fusion_step.hpp"

namespace tp::estimation {

FusionStep::FusionStep(const tp::vehicle::VehicleParams& vehicle, const EkfParams& params,
                       int valid_after_fixes)
    : ekf_(vehicle, params), validity_(valid_after_fixes) {}

InputStatus FusionStep::on_gyro(Nanos stamp, double rate_rad_s) {
  const auto s = ekf_.on_gyro(stamp, rate_rad_s);
  if (s == InputStatus::Accepted) {
    last_gyro_rad_s_ = rate_rad_s;
    last_gyro_stamp_ = stamp;
  }
  return s;
}

FixResult FusionStep::on_fix(Nanos capture_stamp, double x_m, double y_m, double yaw_rad,
                             const std::array<double, 9>& cov) {
  const auto r = ekf_.on_fix(capture_stamp, x_m, y_m, yaw_rad, cov);
  if (r.status == FixStatus::Reinitialised) validity_.on_fix(false);  // a jump: count anew
  validity_.on_fix(r.status == FixStatus::Accepted || r.status == FixStatus::Initialised ||
                   r.status == FixStatus::Reinitialised);
  return r;
}

std::optional<NavSolution> FusionStep::publish_at(Nanos now) {
  if (!ekf_.initialised()) return std::nullopt;
  NavSolution n;
  n.estimate = ekf_.estimate_at(now);
  const bool gyro_fresh =
      last_gyro_stamp_ >= 0 && tp::time::to_seconds(now - last_gyro_stamp_) < kGyroFresh_s;
  n.yaw_rate_rad_s =
      gyro_fresh ? last_gyro_rad_s_ - n.estimate.gyro_bias_rad_s : n.estimate.yaw_rate_rad_s;
  n.valid = validity_.update(n.estimate.valid);
  return n;
}

}  // namespace tp::estimation
