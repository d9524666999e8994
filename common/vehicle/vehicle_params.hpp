// tp::vehicle — geometry and mass of the tracked vehicle, shared by the plant, control and fusion.
//
// Values from Table 1 of Hong et al. ("A path tracking control algorithm for underwater mining
// vehicles"); the quantities the paper does not give (sprocket radius, track gauge, contact
// length) are assumptions, each with its reason in deploy/config/vehicle.yaml.
#pragma once

#include <string>

#include "params/params.hpp"

namespace tp::vehicle {

struct VehicleParams {
  double mass_kg = 167.0;              ///< M, Table 1
  double length_m = 0.9;               ///< L, Table 1 (overall length; LOS distance is K*L)
  double width_m = 0.75;               ///< B, Table 1
  double half_gauge_m = 0.275;         ///< b: half the distance between track centre lines
  double sprocket_radius_m = 0.05;     ///< r
  double track_width_m = 0.2;          ///< width of one track's ground contact
  double contact_half_length_m = 0.4;  ///< l: half of one track's ground contact length
  /// Yaw inertia used by the plant: a uniform box of M x L x B gives about 19 kg m^2.
  double inertia_kg_m2 = 19.1;

  void declare(tp::params::Registry& r, const std::string& prefix = "vehicle.");
  /// Throws tp::params::ParamError on a contradictory set (e.g. tracks wider than the vehicle).
  void validate() const;
};

}  // namespace tp::vehicle
