# The scale test vehicle of Hong et al. ("A path tracking control algorithm for underwater mining
# vehicles", Table 1) and the soil of its Bentonite test bed, in one place with the reason for each
# value. Loadable by tp::params::Registry with tp::vehicle::VehicleParams::declare(r, "vehicle.")
# and tp::vehicle::SoilParams::declare(r, "soil.") (tp::sim::PlantParams::declare(r, "") declares
# both, plus motor.*, hose.*, plant.* which keep their code defaults unless a file sets them).
# Every value here equals the code default; the file exists so the assumptions are written down and
# can be changed without a rebuild.

vehicle:
  mass_kg: 167.0             # Table 1.
  length_m: 0.9              # Table 1 (L; the LOS distance of Eq. 11 is K*L).
  width_m: 0.75              # Table 1 (B).
  # ASSUMED: tracks 0.2 m wide, flush with the sides of the 0.75 m body: b = (0.75 - 0.2) / 2.
  half_gauge_m: 0.275
  # ASSUMED: 0.05 m, so 0.1 m/s (the paper's speed) needs about 2 rad/s at the sprocket, a
  # plausible geared-BLDC speed; a 0.1 m diameter sprocket fits the 0.4 m high vehicle (Table 1).
  sprocket_radius_m: 0.05
  track_width_m: 0.2         # ASSUMED: about a quarter of the body width each, as in Fig. 10.
  # ASSUMED: 0.8 m of the 0.9 m length is on the ground (idlers and sprocket take the ends);
  # with the track width this gives A = 0.16 m^2 per track.
  contact_half_length_m: 0.4
  # The plant uses the physical value: a uniform box of 167 kg, 0.9 m x 0.75 m has
  # I = M (L^2 + B^2) / 12 = 19.1 kg m^2. Table 1's 5988 kg m^2 is not physical for that box
  # (it would need the mass ~5.6 m from the centre); it is kept only where the paper's control
  # gains (Eq. 19, Table 2/3) are reproduced, by the control configuration, not here.
  inertia_kg_m2: 19.1

# Soil: the paper gives none of these. They are chosen so that, for this vehicle in air
# (W = 167 kg * 9.81 m/s^2 = 1638.3 N, shared equally by the tracks), the total net force of a
# straight run, 2 F(i) - R with Wong's law F(i) = F_max [1 - K/(i lc)(1 - exp(-i lc/K))], lc = 0.8 m,
# reproduces the facts of Fig. 11: zero at slip 0.030 (3 % slip needed to move) and 588.5 N at
# slip 1 (the ~589 N maximum measured), rising steeply then saturating (498 N at 0.25, 558 N
# at 0.5). Two conditions fix two unknowns (2 F_max = 962.5 N and R = 344 N) once K and phi are
# picked; K and phi are picked from the soil type.
soil:
  # Chosen last, from 2 F_max = 2 c A + W tan(phi) = 962.5 N: c = (962.5 - 143.3) / 0.32 m^2.
  # 2.56 kPa is the undrained shear strength of a very soft clay / Bentonite-water mixture
  # (deep-sea nodule-field sediment is 1-5 kPa at the surface), so it is also plausible alone.
  cohesion_pa: 2560.0
  # ASSUMED: a saturated Bentonite-water mixture sheared quickly is nearly purely cohesive; 5 deg
  # leaves a small load dependence (W tan(phi) = 143 N of the 962.5 N) so weight still matters.
  friction_angle_deg: 5.0
  # ASSUMED: K = 2.5 cm, inside the 1-5 cm reported for soft clays and deep-sea sediments
  # (Wong 2001, ch. 2). It sets how fast the curve saturates: with 2.5 cm it reaches 95 % of its
  # final value by slip 0.5, so 589 N reads as the large-slip limit; a larger K would leave the
  # curve still rising at slip 1 (K = 0.1 m: 685 N asymptote, but a slope near 3 % slip close to
  # a linear fit of 589 N at 25 % slip).
  shear_deformation_modulus_m: 0.025
  # Follows from the zero crossing: R = 2 F_max * [1 - K/(0.03 lc)(1 - exp(-0.03 lc/K))]
  # = 962.5 N * 0.3572 = 344 N, i.e. 21 % of the weight: large, as expected for a vehicle that
  # sinks into extremely soft soil (compaction and bulldozing).
  motion_resistance_n: 344.0
  # Numerical, not measured: each track's R/2 rises as tanh(v / 5 mm/s), so at the paper's
  # 0.05-0.1 m/s the full resistance acts (tanh(10) = 1 - 4e-9) while a vehicle at rest feels none.
  motion_resistance_speed_m_s: 0.005
  # ASSUMED: mu_t = 0.3 of the normal load. The full Mohr-Coulomb strength sideways (2 F_max / W =
  # 0.59) would need a steering moment 0.59 W lc / 4 = 193 N m, more than the tracks can give
  # (2 b (F_max g(1) - R/2) = 162 N m), yet the paper's vehicle turns with omega_L/omega_R up to 2.5
  # and spins; 0.3 (98 N m, spinning in place at ~11 % slip) keeps that, and gives open-loop turn
  # radii of 2.4 m at ratio 1.4 and 0.7 m at ratio 2.5 at 0.1 m/s (Fig. 5's range).
  lateral_resistance_coeff: 0.3
  # Numerical: each contact element mobilises tanh(v_lat / 5 mm/s) of its lateral share, so a
  # track sliding sideways at the ~0.04 m/s of a 1 m radius turn is fully resisted (Coulomb-like)
  # while the plant stays non-stiff. Side effect: a side load F on a vehicle at rest makes it creep
  # at 5 mm/s * atanh(F / (mu_t W)) (about 1 mm/s for 100 N).
  lateral_slip_speed_m_s: 0.005
