#include "sim/model/plant_params.hpp"

#include <cmath>

namespace tp::sim {

using tp::params::require;

void MotorParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "time_constant_s", &time_constant_s, "s", 1e-4, 10.0,
        "first-order lag of the sprocket speed loop")
      .add(p + "max_speed_rad_s", &max_speed_rad_s, "rad/s", 0.01, 1000.0,
           "sprocket speed limit (either direction)")
      .add(p + "max_accel_rad_s2", &max_accel_rad_s2, "rad/s^2", 0.01, 1e5,
           "sprocket acceleration limit");
}

void MotorParams::validate() const {
  require(std::isfinite(time_constant_s) && time_constant_s > 0,
          "motor: time_constant_s must be > 0");
  require(std::isfinite(max_speed_rad_s) && max_speed_rad_s > 0,
          "motor: max_speed_rad_s must be > 0");
  require(std::isfinite(max_accel_rad_s2) && max_accel_rad_s2 > 0,
          "motor: max_accel_rad_s2 must be > 0");
}

void HoseParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "force_n", &force_n, "N", 0.0, 1e5, "riser/hose pull magnitude (0 = no hose)")
      .add(p + "direction_rad", &direction_rad, "rad", -7.0, 7.0,
           "world-frame direction of the pull, CCW from +x")
      .add(p + "attach_x_m", &attach_x_m, "m", -50.0, 50.0,
           "attach point on the body x axis (forward of the mass centre positive)")
      .add(p + "sway_amplitude_rad", &sway_amplitude_rad, "rad", 0.0, 3.2,
           "amplitude of the slow sinusoidal sway of the pull direction")
      .add(p + "sway_period_s", &sway_period_s, "s", 1.0, 1e6, "period of that sway");
}

void HoseParams::validate() const {
  require(std::isfinite(force_n) && force_n >= 0, "hose: force_n must be >= 0");
  require(std::isfinite(direction_rad), "hose: direction_rad must be finite");
  require(std::isfinite(attach_x_m), "hose: attach_x_m must be finite");
  require(std::isfinite(sway_amplitude_rad) && sway_amplitude_rad >= 0,
          "hose: sway_amplitude_rad must be >= 0");
  require(std::isfinite(sway_period_s) && sway_period_s > 0, "hose: sway_period_s must be > 0");
}

void PlantParams::declare(tp::params::Registry& r, const std::string& p) {
  vehicle.declare(r, p + "vehicle.");
  soil.declare(r, p + "soil.");
  motor.declare(r, p + "motor.");
  hose.declare(r, p + "hose.");
  r.add(p + "plant.gravity_m_s2", &gravity_m_s2, "m/s^2", 0.1, 100.0,
        "gravity acting on the vehicle mass (normal load M g)")
      .add(p + "plant.lateral_points", &lateral_points, "-", 2, 200,
           "contact points per track for the distributed lateral resistance")
      .add(p + "plant.slip_min_speed_m_s", &slip_min_speed_m_s, "m/s", 1e-5, 0.1,
           "speed floor of the slip denominator (finite slip at rest)");
}

void PlantParams::validate() const {
  vehicle.validate();
  soil.validate();
  motor.validate();
  hose.validate();
  require(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0, "plant: gravity_m_s2 must be > 0");
  require(lateral_points >= 2, "plant: lateral_points must be >= 2");
  require(std::isfinite(slip_min_speed_m_s) && slip_min_speed_m_s > 0,
          "plant: slip_min_speed_m_s must be > 0");
  require(std::isfinite(vehicle.inertia_kg_m2) && vehicle.inertia_kg_m2 > 0 &&
              std::isfinite(vehicle.mass_kg) && vehicle.mass_kg > 0,
          "plant: vehicle mass_kg and inertia_kg_m2 must be > 0");
  const double best_n = tp::vehicle::net_force_total_n(1.0, soil, vehicle, vehicle_load_n());
  require(best_n > 0,
          "plant: soil.motion_resistance_n exceeds the traction at full slip; the vehicle could "
          "never move");
  require(std::abs(hose.attach_x_m) <= vehicle.length_m,
          "plant: hose.attach_x_m lies further than a vehicle length from the mass centre");
}

}  // namespace tp::sim
