// tp::sim — parameters of the simulated plant: vehicle, soil, motors, riser/hose, environment.
//
// Declared with PlantParams::declare(r, "") the keys are vehicle.*, soil.*, motor.*, hose.* and
// plant.*; deploy/config/vehicle.yaml carries vehicle.* and soil.* with the reason for each value.
#pragma once

#include <string>

#include "params/params.hpp"
#include "vehicle/traction.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::sim {

/// A BLDC drive in speed control: the sprocket follows its command as a first-order lag, limited
/// in speed and acceleration. Load does not slow it (the drives have torque to spare at 0.1 m/s).
struct MotorParams {
  double time_constant_s = 0.05;  ///< first-order lag of the speed loop [s]
  double max_speed_rad_s = 6.0;   ///< |sprocket speed| limit [rad/s] (0.3 m/s at r = 0.05 m)
  double max_accel_rad_s2 = 5.0;  ///< |sprocket acceleration| limit [rad/s^2]

  void declare(tp::params::Registry& r, const std::string& prefix = "motor.");
  void validate() const;
};

/// The riser/hose pull: a horizontal force of fixed magnitude applied at a point on the body x
/// axis, its direction fixed in the world frame and optionally swaying slowly (sinusoid).
struct HoseParams {
  double force_n = 0.0;  ///< magnitude; 0 = no hose (the paper's in-air test bed)
  double direction_rad = 1.5707963267948966;  ///< world-frame direction of the pull (+y)
  double attach_x_m = -0.3;         ///< attach point on the body x axis (behind the centre)
  double sway_amplitude_rad = 0.0;  ///< amplitude of the slow sway of the direction
  double sway_period_s = 600.0;     ///< period of that sway

  void declare(tp::params::Registry& r, const std::string& prefix = "hose.");
  void validate() const;
};

struct PlantParams {
  tp::vehicle::VehicleParams vehicle;
  tp::vehicle::SoilParams soil;
  MotorParams motor;
  HoseParams hose;
  double gravity_m_s2 = 9.81;  ///< in air (the paper's test bed); use the submerged weight at sea
  /// Contact points per track for the distributed lateral resistance (continuous Eq. 2-3).
  int lateral_points = 12;
  /// Speed floor of the slip denominator (vehicle::track_slip) so slip stays finite at rest.
  double slip_min_speed_m_s = 0.005;

  /// Keys <prefix>vehicle.*, soil.*, motor.*, hose.*, plant.*.
  void declare(tp::params::Registry& r, const std::string& prefix = "");
  /// Validates every part and their combination; throws tp::params::ParamError with the reason.
  void validate() const;

  /// Normal load of the whole vehicle [N]: M g.
  double vehicle_load_n() const { return vehicle.mass_kg * gravity_m_s2; }
};

}  // namespace tp::sim
