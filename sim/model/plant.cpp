#include "sim/model/plant.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "math/angle.hpp"
#include "vehicle/kinematics.hpp"

namespace tp::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

double wrap_angle_rad(double a) {
  if (!std::isfinite(a)) throw std::invalid_argument("wrap_angle_rad: angle is not finite");
  return tp::math::wrap_angle_rad(a);
}

Plant::Plant(const PlantParams& p) : p_(p) {
  p_.validate();
  track_load_n_ = 0.5 * p_.vehicle_load_n();
  reset(0, 0, 0);
}

void Plant::reset(double x_m, double y_m, double yaw_rad) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad)) {
    throw std::invalid_argument("Plant::reset: pose is not finite");
  }
  s_ = PlantState{};
  s_.x_m = x_m;
  s_.y_m = y_m;
  s_.yaw_rad = wrap_angle_rad(yaw_rad);
  fill_outputs(evaluate(0, 0, 0, 0, 0, s_.yaw_rad, 0));
}

void Plant::set_drive(double left_cmd_rad_s, double right_cmd_rad_s, bool enabled) {
  if (!std::isfinite(left_cmd_rad_s) || !std::isfinite(right_cmd_rad_s)) ++rejected_;
  const double lim = p_.motor.max_speed_rad_s;
  auto clean = [lim](double c) { return std::isfinite(c) ? std::clamp(c, -lim, lim) : 0.0; };
  s_.drive_enabled = enabled;
  s_.left_cmd_rad_s = enabled ? clean(left_cmd_rad_s) : 0.0;
  s_.right_cmd_rad_s = enabled ? clean(right_cmd_rad_s) : 0.0;
}

void Plant::motor_step(double& w, double cmd, double dt_s) const {
  const double lag = (cmd - w) * -std::expm1(-dt_s / p_.motor.time_constant_s);
  const double dmax = p_.motor.max_accel_rad_s2 * dt_s;
  w = std::clamp(w + std::clamp(lag, -dmax, dmax), -p_.motor.max_speed_rad_s,
                 p_.motor.max_speed_rad_s);
}

Plant::Eval Plant::evaluate(double vx, double vy, double r, double wl, double wr, double yaw,
                            double t_s) const {
  const auto& v = p_.vehicle;
  const auto& soil = p_.soil;
  Eval e{};
  const double b = v.half_gauge_m;
  const double vl = tp::vehicle::left_ground_speed(vx, r, b);
  const double vr = tp::vehicle::right_ground_speed(vx, r, b);
  e.slip_l = tp::vehicle::track_slip(wl, vl, v.sprocket_radius_m, p_.slip_min_speed_m_s);
  e.slip_r = tp::vehicle::track_slip(wr, vr, v.sprocket_radius_m, p_.slip_min_speed_m_s);
  e.fl = tp::vehicle::track_traction_n(e.slip_l, soil, v, track_load_n_);
  e.fr = tp::vehicle::track_traction_n(e.slip_r, soil, v, track_load_n_);
  e.rl = tp::vehicle::track_resistance_n(vl, soil);
  e.rr = tp::vehicle::track_resistance_n(vr, soil);

  // Uniform pressure: every element of both tracks carries the same share of M g. Both tracks
  // see the same lateral velocity at a given s, so one sum serves both (the factor 2).
  const int n = p_.lateral_points;
  const double l = v.contact_half_length_m;
  const double ds = 2.0 * l / n;
  const double f_elem = soil.lateral_resistance_coeff * track_load_n_ / n;
  for (int k = 0; k < n; ++k) {
    const double s = -l + (k + 0.5) * ds;
    const double f = -2.0 * f_elem * std::tanh((vy + r * s) / soil.lateral_slip_speed_m_s);
    e.lat_f += f;
    e.lat_m += s * f;
  }

  const auto& h = p_.hose;
  const double dir =
      h.direction_rad + h.sway_amplitude_rad * std::sin(2.0 * kPi * t_s / h.sway_period_s);
  e.hx = h.force_n * std::cos(dir);
  e.hy = h.force_n * std::sin(dir);
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const double hbx = c * e.hx + sn * e.hy;
  const double hby = -sn * e.hx + c * e.hy;

  const double m = v.mass_kg;
  e.ax = (e.fl + e.fr + e.rl + e.rr + hbx) / m + vy * r;
  e.ay = (e.lat_f + hby) / m - vx * r;
  e.alpha =
      (b * (e.fr + e.rr) - b * (e.fl + e.rl) + e.lat_m + h.attach_x_m * hby) / v.inertia_kg_m2;
  return e;
}

void Plant::step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0 && dt_s <= 0.05)) {
    throw std::invalid_argument("Plant::step: dt_s must be in (0, 0.05] s");
  }
  const double wl0 = s_.left_rad_s, wr0 = s_.right_rad_s;
  motor_step(s_.left_rad_s, s_.left_cmd_rad_s, dt_s);
  motor_step(s_.right_rad_s, s_.right_cmd_rad_s, dt_s);
  s_.left_angle_rad += 0.5 * (wl0 + s_.left_rad_s) * dt_s;
  s_.right_angle_rad += 0.5 * (wr0 + s_.right_rad_s) * dt_s;

  // Rosenbrock-Euler: (I - dt J) dv = dt f(v), J by forward differences. The hose depends on
  // yaw only, so it is a constant over the velocity step.
  const double t_next = s_.time_s + dt_s;
  auto f = [&](const Eigen::Vector3d& q) {
    const Eval e = evaluate(q[0], q[1], q[2], s_.left_rad_s, s_.right_rad_s, s_.yaw_rad, t_next);
    return Eigen::Vector3d(e.ax, e.ay, e.alpha);
  };
  const Eigen::Vector3d q(s_.vx_m_s, s_.vy_m_s, s_.yaw_rate_rad_s);
  const Eigen::Vector3d f0 = f(q);
  Eigen::Matrix3d jac;
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-7 * (1.0 + std::abs(q[j]));
    Eigen::Vector3d qh = q;
    qh[j] += h;
    jac.col(j) = (f(qh) - f0) / h;
  }
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity() - dt_s * jac;
  const Eigen::Vector3d dq = a.partialPivLu().solve(dt_s * f0);
  Eigen::Vector3d qn = q + dq;
  if (!qn.allFinite()) qn = q + dt_s * f0;  // cannot happen with a finite Jacobian; belt and braces

  s_.vx_m_s = qn[0];
  s_.vy_m_s = qn[1];
  s_.yaw_rate_rad_s = qn[2];
  const double yaw_mid = s_.yaw_rad + 0.5 * dt_s * s_.yaw_rate_rad_s;
  const double c = std::cos(yaw_mid), sn = std::sin(yaw_mid);
  s_.x_m += dt_s * (c * s_.vx_m_s - sn * s_.vy_m_s);
  s_.y_m += dt_s * (sn * s_.vx_m_s + c * s_.vy_m_s);
  s_.yaw_rad = wrap_angle_rad(s_.yaw_rad + dt_s * s_.yaw_rate_rad_s);
  s_.time_s = t_next;
  fill_outputs(evaluate(s_.vx_m_s, s_.vy_m_s, s_.yaw_rate_rad_s, s_.left_rad_s, s_.right_rad_s,
                        s_.yaw_rad, s_.time_s));
}

void Plant::fill_outputs(const Eval& e) {
  s_.slip_left = e.slip_l;
  s_.slip_right = e.slip_r;
  s_.traction_left_n = e.fl;
  s_.traction_right_n = e.fr;
  s_.resistance_left_n = e.rl;
  s_.resistance_right_n = e.rr;
  s_.lateral_force_n = e.lat_f;
  s_.lateral_moment_n_m = e.lat_m;
  s_.hose_fx_n = e.hx;
  s_.hose_fy_n = e.hy;
  s_.turn_centre_x_m = std::abs(s_.yaw_rate_rad_s) < 1e-6 ? 0.0 : -s_.vy_m_s / s_.yaw_rate_rad_s;
}

}  // namespace tp::sim
