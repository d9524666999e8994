#include "vehicle/traction.hpp"

#include <cmath>
#include <stdexcept>

namespace tp::vehicle {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " is not finite");
}

double half_load(double vehicle_load_n) {
  return 0.5 * vehicle_load_n;
}

}  // namespace

void SoilParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "cohesion_pa", &cohesion_pa, "Pa", 0.0, 1e6, "c: Mohr-Coulomb cohesion of the soil")
      .add(p + "friction_angle_deg", &friction_angle_deg, "deg", 0.0, 60.0,
           "phi: internal friction angle of the soil")
      .add(p + "shear_deformation_modulus_m", &shear_deformation_modulus_m, "m", 1e-4, 1.0,
           "K: Janosi-Hanamoto shear deformation modulus (Wong's law)")
      .add(p + "motion_resistance_n", &motion_resistance_n, "N", 0.0, 1e6,
           "R: total motion resistance of the vehicle, split equally between the tracks")
      .add(p + "motion_resistance_speed_m_s", &motion_resistance_speed_m_s, "m/s", 1e-5, 1.0,
           "track speed over which the resistance rises through zero (tanh smoothing)")
      .add(p + "lateral_resistance_coeff", &lateral_resistance_coeff, "-", 0.0, 2.0,
           "mu_t: lateral shear resistance per unit normal load of a sliding track")
      .add(p + "lateral_slip_speed_m_s", &lateral_slip_speed_m_s, "m/s", 1e-5, 1.0,
           "lateral sliding speed that mobilises tanh(1) of the lateral resistance");
}

void SoilParams::validate() const {
  using tp::params::require;
  require(std::isfinite(cohesion_pa) && cohesion_pa >= 0, "soil: cohesion_pa must be >= 0");
  require(std::isfinite(friction_angle_deg) && friction_angle_deg >= 0 && friction_angle_deg < 89,
          "soil: friction_angle_deg must be in [0, 89)");
  require(cohesion_pa > 0 || friction_angle_deg > 0,
          "soil: cohesion_pa and friction_angle_deg are both 0, the tracks get no traction");
  require(std::isfinite(shear_deformation_modulus_m) && shear_deformation_modulus_m > 0,
          "soil: shear_deformation_modulus_m must be > 0");
  require(std::isfinite(motion_resistance_n) && motion_resistance_n >= 0,
          "soil: motion_resistance_n must be >= 0");
  require(std::isfinite(motion_resistance_speed_m_s) && motion_resistance_speed_m_s > 0,
          "soil: motion_resistance_speed_m_s must be > 0");
  require(std::isfinite(lateral_resistance_coeff) && lateral_resistance_coeff >= 0,
          "soil: lateral_resistance_coeff must be >= 0");
  require(std::isfinite(lateral_slip_speed_m_s) && lateral_slip_speed_m_s > 0,
          "soil: lateral_slip_speed_m_s must be > 0");
}

double wong_shear_ratio(double slip, double k_m, double contact_length_m) {
  require_finite(slip, "wong_shear_ratio: slip");
  if (!(std::isfinite(k_m) && k_m > 0)) {
    throw std::invalid_argument("wong_shear_ratio: shear modulus K must be finite and > 0");
  }
  if (!(std::isfinite(contact_length_m) && contact_length_m > 0)) {
    throw std::invalid_argument("wong_shear_ratio: contact length must be finite and > 0");
  }
  const double x = std::abs(slip) * contact_length_m / k_m;
  // 1 - (1 - e^-x)/x cancels catastrophically for small x; its series is x/2 - x^2/6 + x^3/24.
  const double g = x < 1e-3 ? x * (0.5 - x * (1.0 / 6.0 - x / 24.0)) : 1.0 + std::expm1(-x) / x;
  return slip < 0 ? -g : g;
}

double wong_traction_n(double slip, double f_max_n, double k_m, double contact_length_m) {
  require_finite(f_max_n, "wong_traction_n: f_max_n");
  return f_max_n * wong_shear_ratio(slip, k_m, contact_length_m);
}

double max_traction_n(const SoilParams& soil, const VehicleParams& vehicle, double track_load_n) {
  require_finite(track_load_n, "max_traction_n: track_load_n");
  if (track_load_n < 0) throw std::invalid_argument("max_traction_n: track_load_n < 0");
  const double area_m2 = vehicle.track_width_m * 2.0 * vehicle.contact_half_length_m;
  return soil.cohesion_pa * area_m2 + track_load_n * std::tan(soil.friction_angle_deg * kPi / 180);
}

double track_traction_n(double slip, const SoilParams& soil, const VehicleParams& vehicle,
                        double track_load_n) {
  return wong_traction_n(slip, max_traction_n(soil, vehicle, track_load_n),
                         soil.shear_deformation_modulus_m, 2.0 * vehicle.contact_half_length_m);
}

double track_resistance_n(double ground_speed_m_s, const SoilParams& soil) {
  require_finite(ground_speed_m_s, "track_resistance_n: ground_speed_m_s");
  return -0.5 * soil.motion_resistance_n *
         std::tanh(ground_speed_m_s / soil.motion_resistance_speed_m_s);
}

double net_force_total_n(double slip, const SoilParams& soil, const VehicleParams& vehicle,
                         double vehicle_load_n) {
  return 2.0 * track_traction_n(slip, soil, vehicle, half_load(vehicle_load_n)) -
         soil.motion_resistance_n;
}

SlipForForce slip_for_net_force_total(double net_force_n, const SoilParams& soil,
                                      const VehicleParams& vehicle, double vehicle_load_n) {
  require_finite(net_force_n, "slip_for_net_force_total: net_force_n");
  auto f = [&](double s) { return net_force_total_n(s, soil, vehicle, vehicle_load_n); };
  if (net_force_n >= f(1.0)) return {1.0, net_force_n > f(1.0)};
  if (net_force_n <= f(-1.0)) return {-1.0, net_force_n < f(-1.0)};
  double lo = -1.0, hi = 1.0;
  // 60 halvings take the bracket below 1e-17, past double resolution of the slip.
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < net_force_n ? lo : hi) = mid;
  }
  return {0.5 * (lo + hi), false};
}

}  // namespace tp::vehicle
