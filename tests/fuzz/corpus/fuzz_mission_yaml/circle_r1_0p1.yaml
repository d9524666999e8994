# Fig. 16 of Hong et al. (experiment): a circle of 1.0 m radius at 0.1 m/s, LOS constant K = 1
# (Table 3), with trackpilot's default tangent LOS law. The paper's maximum tracking error on this
# manoeuvre was 0.1 m; circle_r1_0p1_paper.yaml is the same path with the paper's Eq. 11.
# The paper's text calls it a 180-degree direction change; this file turns the full 360 degrees.
#
# Soil bin 6.0 m x 3.7 m: circle centre (3.0, 1.85), so it spans x 2.0..4.0, y 0.85..2.85.
# The vehicle starts at rest at (2.0, 0.85) heading +x, runs a 1.0 m straight lead-in to the
# bottom of the circle at (3.0, 0.85), then turns left (counter-clockwise) once round.
# Circle way points every 10 degrees, written with tp::guidance::arc_waypoints(3.0, 1.85, 1.0,
# -pi/2, 2*pi, 10 deg, 0.1) (tests/unit/guidance checks the file against it).
id: circle_r1_0p1
description: "Fig. 16: 1.0 m radius circle, 360 deg counter-clockwise, 0.1 m/s, tangent LOS"
law: tangent_los
los_k: 1.0
vehicle_length_m: 0.9
accept_radius_m: 0.05
link_loss: {policy: stop, timeout_s: 5}
start: {x_m: 2.0, y_m: 0.85, yaw_rad: 0.0}
waypoints:  # [x_m, y_m, speed_m_s]
  - [2.0000, 0.8500, 0.1]
  - [3.0000, 0.8500, 0.1]
  - [3.1736, 0.8652, 0.1]
  - [3.3420, 0.9103, 0.1]
  - [3.5000, 0.9840, 0.1]
  - [3.6428, 1.0840, 0.1]
  - [3.7660, 1.2072, 0.1]
  - [3.8660, 1.3500, 0.1]
  - [3.9397, 1.5080, 0.1]
  - [3.9848, 1.6764, 0.1]
  - [4.0000, 1.8500, 0.1]
  - [3.9848, 2.0236, 0.1]
  - [3.9397, 2.1920, 0.1]
  - [3.8660, 2.3500, 0.1]
  - [3.7660, 2.4928, 0.1]
  - [3.6428, 2.6160, 0.1]
  - [3.5000, 2.7160, 0.1]
  - [3.3420, 2.7897, 0.1]
  - [3.1736, 2.8348, 0.1]
  - [3.0000, 2.8500, 0.1]
  - [2.8264, 2.8348, 0.1]
  - [2.6580, 2.7897, 0.1]
  - [2.5000, 2.7160, 0.1]
  - [2.3572, 2.6160, 0.1]
  - [2.2340, 2.4928, 0.1]
  - [2.1340, 2.3500, 0.1]
  - [2.0603, 2.1920, 0.1]
  - [2.0152, 2.0236, 0.1]
  - [2.0000, 1.8500, 0.1]
  - [2.0152, 1.6764, 0.1]
  - [2.0603, 1.5080, 0.1]
  - [2.1340, 1.3500, 0.1]
  - [2.2340, 1.2072, 0.1]
  - [2.3572, 1.0840, 0.1]
  - [2.5000, 0.9840, 0.1]
  - [2.6580, 0.9103, 0.1]
  - [2.8264, 0.8652, 0.1]
  - [3.0000, 0.8500, 0.1]
