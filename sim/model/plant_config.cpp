#include "sim/model/plant_config.hpp"

#include <cmath>

namespace tp::sim {

using tp::params::require;

void PlantConfig::declare(tp::params::Registry& r) {
  plant.declare(r, "");
  sensors.declare(r, "sensors.");
  r.add("plant.rate_hz", &rate_hz, "Hz", 1000, 20000, "integration rate of the vehicle model")
      .add("plant.clock_period_s", &clock_period_s, "s", 0.001, 0.05,
           "simulation time between bus clock samples")
      .add("plant.truth_rate_hz", &truth_rate_hz, "Hz", 1, 1000, "truth publication rate")
      .add("plant.real_time_factor", &real_time_factor, "-", 0.1, 100,
           "simulated seconds per wall second")
      .add("plant.drive_timeout_s", &drive_timeout_s, "s", 0.01, 10,
           "the drivers' own watchdog: no MotorDrive for this long disables the motors")
      .add("plant.publish_fixes", &publish_fixes,
           "publish the sensor model's pose fixes (off when vision or acoustics provide them)")
      .add("plant.start_x_m", &start_x_m, "m", -1e4, 1e4, "start position x, world frame")
      .add("plant.start_y_m", &start_y_m, "m", -1e4, 1e4, "start position y, world frame")
      .add("plant.start_yaw_rad", &start_yaw_rad, "rad", -M_PI, M_PI, "start heading")
      .add("plant.drawbar_rate_hz", &drawbar_rate_hz, "Hz", 0, 1000,
           "load cell (DrawbarPull: hose pull in the body frame) rate; 0 = no load cell")
      .add("plant.drawbar_noise_std_n", &drawbar_noise_std_n, "N", 0, 1000,
           "load cell white noise, standard deviation");
}

void PlantConfig::validate() const {
  plant.validate();
  sensors.validate();
  require(clock_period_s * rate_hz >= 1.0 - 1e-9,
          "plant: clock_period_s is shorter than one integration step");
}

}  // namespace tp::sim
