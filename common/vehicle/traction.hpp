// Soft-soil traction of a track: Wong's shear-displacement law and the net force of Fig. 11.
//
// Wong, "Theory of Ground Vehicles", 3rd ed. (2001), ch. 2-3: with Janosi-Hanamoto shear
// tau = tau_max (1 - exp(-j/K)) and shear displacement growing linearly along the contact
// (j = i x), the thrust of a track of contact length lc at slip i is
//     F = F_max [1 - K/(i lc) (1 - exp(-i lc/K))] sign(i),    F_max = c A + W tan(phi).
// Hong et al. print this as Eq. 6 with exp(-|i| alpha); the consistent form is alpha = K/lc and
// exponent -|i|/alpha (see DESIGN.md, "Notes on the paper"), which is what is implemented here.
// Motion resistance R (Eq. 1, 3) is a constant total split equally between the tracks, each part
// opposing its track's ground speed and smoothed through zero speed so the plant is not stiff.
// Units SI; slip is dimensionless (Eq. 4-5, positive when driving).
#pragma once

#include <string>

#include "params/params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::vehicle {

/// Soil and track-soil interaction constants. The defaults are assumptions chosen to reproduce
/// Fig. 11 of Hong et al. (zero total net force at ~3 % slip, ~589 N at full slip) for the Table 1
/// vehicle in air; each value's reason is in deploy/config/vehicle.yaml.
struct SoilParams {
  double cohesion_pa = 2560.0;                 ///< c, Mohr-Coulomb cohesion [Pa]
  double friction_angle_deg = 5.0;             ///< phi, internal friction angle [deg]
  double shear_deformation_modulus_m = 0.025;  ///< K, Janosi-Hanamoto shear modulus [m]
  double motion_resistance_n = 344.0;          ///< R, total for the vehicle (R_L + R_R) [N]
  /// Ground speed [m/s] over which each track's resistance rises smoothly through zero
  /// (R/2 * tanh(v / this)); a stand-in for Coulomb friction that keeps the plant non-stiff.
  double motion_resistance_speed_m_s = 0.005;
  /// mu_t: lateral shear resistance per unit normal load when a track slides sideways [-].
  double lateral_resistance_coeff = 0.3;
  /// Lateral sliding speed [m/s] at which a contact element mobilises tanh(1) = 76 % of its
  /// lateral resistance (smooth saturating law, Coulomb in the limit of 0).
  double lateral_slip_speed_m_s = 0.005;

  void declare(tp::params::Registry& r, const std::string& prefix = "soil.");
  /// Throws tp::params::ParamError on a contradictory set (e.g. no shear strength at all).
  void validate() const;
};

/// Wong's shear ratio F/F_max in (-1, 1) at slip `slip` [-] for shear modulus `k_m` [m] and
/// contact length `contact_length_m` [m]. Odd in slip, continuous at 0 (limit 0, slope
/// lc/(2K)), monotonic. Throws std::invalid_argument on non-finite input or k_m, lc <= 0.
double wong_shear_ratio(double slip, double k_m, double contact_length_m);

/// Wong's thrust [N] of one track: f_max_n * wong_shear_ratio(slip, k_m, contact_length_m).
double wong_traction_n(double slip, double f_max_n, double k_m, double contact_length_m);

/// Maximum thrust [N] of ONE track: c A + W tan(phi), with A = track_width * 2 l the track's
/// contact area and W = `track_load_n` the normal load carried by that track [N].
double max_traction_n(const SoilParams& soil, const VehicleParams& vehicle, double track_load_n);

/// Thrust [N] of one track carrying `track_load_n` at slip `slip` (Wong's law, lc = 2 l).
double track_traction_n(double slip, const SoilParams& soil, const VehicleParams& vehicle,
                        double track_load_n);

/// Motion resistance [N] on one track moving at `ground_speed_m_s` along body x: the half share
/// R/2, opposing the motion, smoothed as R/2 tanh(v / motion_resistance_speed_m_s). Signed: the
/// force acts along +x when the track moves backwards.
double track_resistance_n(double ground_speed_m_s, const SoilParams& soil);

/// Total net force [N] of both tracks in a steady straight forward run, both at slip `slip`,
/// with the vehicle weight `vehicle_load_n` [N] shared equally: 2 F(slip) - R. This is the curve
/// of Hong et al. Fig. 11 (zero at ~0.03, ~589 N at slip 1 with the default soil).
double net_force_total_n(double slip, const SoilParams& soil, const VehicleParams& vehicle,
                         double vehicle_load_n);

struct SlipForForce {
  double slip = 0;         ///< [-], in [-1, 1]
  bool saturated = false;  ///< the force asked for lies outside the curve over slip in [-1, 1]
};

/// Inverse of net_force_total_n over slip in [-1, 1] (the curve is strictly increasing there):
/// the slip that gives total net force `net_force_n` [N]; clamped to +-1 and flagged when the
/// force is out of reach. Throws std::invalid_argument on non-finite input.
SlipForForce slip_for_net_force_total(double net_force_n, const SoilParams& soil,
                                      const VehicleParams& vehicle, double vehicle_load_n);

}  // namespace tp::vehicle
