#include "vehicle/vehicle_params.hpp"

namespace tp::vehicle {

void VehicleParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "mass_kg", &mass_kg, "kg", 1.0, 1e5, "vehicle mass M (Table 1)")
      .add(p + "length_m", &length_m, "m", 0.1, 50.0, "overall length L (Table 1)")
      .add(p + "width_m", &width_m, "m", 0.1, 50.0, "overall width B (Table 1)")
      .add(p + "half_gauge_m", &half_gauge_m, "m", 0.01, 25.0,
           "b: half the distance between the track centre lines")
      .add(p + "sprocket_radius_m", &sprocket_radius_m, "m", 0.005, 2.0, "sprocket radius r")
      .add(p + "track_width_m", &track_width_m, "m", 0.01, 10.0, "ground contact width of a track")
      .add(p + "contact_half_length_m", &contact_half_length_m, "m", 0.01, 25.0,
           "half of a track's ground contact length")
      .add(p + "inertia_kg_m2", &inertia_kg_m2, "kg m^2", 0.01, 1e7,
           "yaw moment of inertia of the plant");
}

void VehicleParams::validate() const {
  tp::params::require(half_gauge_m + track_width_m / 2 <= width_m / 2 + 1e-9,
                      "vehicle: tracks (half_gauge_m + track_width_m/2) stick out past width_m/2");
  tp::params::require(contact_half_length_m * 2 <= length_m + 1e-9,
                      "vehicle: track contact (2*contact_half_length_m) is longer than length_m");
  tp::params::require(half_gauge_m > track_width_m / 2,
                      "vehicle: half_gauge_m must exceed track_width_m/2 (tracks would overlap)");
}

}  // namespace tp::vehicle
