// tp::sim::Plant — a soft-soil skid-steered tracked vehicle, 3 degrees of freedom.
//
// Hong et al., "A path tracking control algorithm for underwater mining vehicles", Eq. 1-6, in the
// body frame with the velocity cross-coupling terms the paper drops:
//   M (vx' - vy r) = F_L + F_R + R_L + R_R + H_x                       (Eq. 1)
//   M (vy' + vx r) = sum of lateral contact forces + H_y               (Eq. 2)
//   I r'           = b (F_R + R_R) - b (F_L + R_L) + lateral moment + x_h H_y   (Eq. 3)
// (resistances R are signed here, opposing each track's ground speed). F is Wong's law
// (vehicle/traction.hpp, Eq. 6 corrected) at the Eq. 4-5 slip. The lateral resistance is spread
// over `lateral_points` contact elements per track, each resisting its own lateral velocity
// vy + r s with a smooth saturating law; that is the continuous form of the 4 f_y d and
// 2 f_y (l^2 - d^2) terms of Eq. 2-3, so the turning-centre offset d emerges from the lateral
// force balance instead of being assumed. H is the riser/hose pull.
// Integration: linearly implicit (Rosenbrock-Euler) in the velocities, because the traction slope
// near zero slip makes the velocity dynamics stiff (time constants ~1 ms at 0.1 m/s, less when
// slower); positions follow with the new velocities. Stable and accurate at dt = 1 ms.
#pragma once

#include <cstdint>

#include "sim/model/plant_params.hpp"

namespace tp::sim {

struct PlantState {
  double time_s = 0;          ///< time since reset [s]
  double x_m = 0, y_m = 0;    ///< mass centre, world frame [m]
  double yaw_rad = 0;         ///< heading, world frame, CCW from +x, wrapped to (-pi, pi]
  double vx_m_s = 0;          ///< forward velocity of the mass centre, body frame [m/s]
  double vy_m_s = 0;          ///< leftward velocity of the mass centre, body frame [m/s]
  double yaw_rate_rad_s = 0;  ///< [rad/s], CCW positive
  double left_rad_s = 0, right_rad_s = 0;            ///< sprocket speeds [rad/s]
  double left_cmd_rad_s = 0, right_cmd_rad_s = 0;    ///< commands in force (after NaN/limit/enable)
  double left_angle_rad = 0, right_angle_rad = 0;    ///< cumulative sprocket angles [rad]
  double slip_left = 0, slip_right = 0;              ///< Eq. 4-5 (regularised) [-]
  double traction_left_n = 0, traction_right_n = 0;  ///< Wong thrust, body +x [N]
  double resistance_left_n = 0, resistance_right_n = 0;  ///< motion resistance, body +x [N]
  double lateral_force_n = 0;           ///< sum of lateral contact forces, body +y [N]
  double lateral_moment_n_m = 0;        ///< their yaw moment about the mass centre [N m]
  double hose_fx_n = 0, hose_fy_n = 0;  ///< riser/hose pull, world frame [N]
  /// d: body-x coordinate of the instantaneous rotation centre (where the lateral velocity is
  /// zero), -vy / r; 0 when |r| < 1e-6 rad/s (no rotation, no centre).
  double turn_centre_x_m = 0;
  bool drive_enabled = false;
};

class Plant {
 public:
  /// Validates `p` (throws tp::params::ParamError) and resets to rest at the world origin.
  explicit Plant(const PlantParams& p);

  /// At rest at (x_m, y_m) [m], heading yaw_rad [rad], world frame; drive disabled, time 0.
  void reset(double x_m, double y_m, double yaw_rad);

  /// Sprocket speed commands [rad/s] (positive drives forward). A non-finite value is taken as
  /// 0 and counted in rejected_drive_count(); out-of-limit values are clamped to
  /// motor.max_speed_rad_s. Disabled: both motors are commanded to 0.
  void set_drive(double left_cmd_rad_s, double right_cmd_rad_s, bool enabled);

  /// Advance by dt_s [s], 0 < dt_s <= 0.05 (throws std::invalid_argument otherwise).
  void step(double dt_s);

  const PlantState& state() const { return s_; }
  const PlantParams& params() const { return p_; }
  /// Number of set_drive calls that carried a non-finite command.
  std::uint64_t rejected_drive_count() const { return rejected_; }

 private:
  struct Eval {
    double ax, ay, alpha;  // body-frame accelerations [m/s^2], [rad/s^2]
    double slip_l, slip_r, fl, fr, rl, rr, lat_f, lat_m, hx, hy;
  };
  Eval evaluate(double vx, double vy, double r, double wl, double wr, double yaw, double t_s) const;
  void motor_step(double& w, double cmd, double dt_s) const;
  void fill_outputs(const Eval& e);

  PlantParams p_;
  PlantState s_;
  std::uint64_t rejected_ = 0;
  double track_load_n_ = 0;
};

/// Wraps an angle [rad] to (-pi, pi].
double wrap_angle_rad(double a);

}  // namespace tp::sim
