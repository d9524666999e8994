// What the plant process (sim/plant_service) and the in-process simulation read from their
// parameter files: the vehicle model, its sensors, and how the simulation is run.
#pragma once

#include "params/params.hpp"
#include "sim/model/plant_params.hpp"
#include "sim/model/sensors.hpp"

namespace tp::sim {

struct PlantConfig {
  PlantParams plant;
  SensorParams sensors;
  double rate_hz = 1000.0;
  double clock_period_s = 0.005;
  double truth_rate_hz = 20.0;
  double real_time_factor = 1.0;
  double drive_timeout_s = 0.25;
  bool publish_fixes = true;  ///< false when a real localiser (vision in the loop) provides fixes
  double start_x_m = 1.0, start_y_m = 1.0, start_yaw_rad = 0.0;
  /// The test rig's load cell on the hose/drawbar (DrawbarPull topic): rate, 0 = none fitted.
  double drawbar_rate_hz = 20.0;
  double drawbar_noise_std_n = 0.5;  ///< white noise of the load cell, standard deviation [N]

  void declare(tp::params::Registry& r);
  void validate() const;
};

}  // namespace tp::sim
