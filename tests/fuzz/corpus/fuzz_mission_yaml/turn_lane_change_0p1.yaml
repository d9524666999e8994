# Fig. 8 of Hong et al. (simulation): a circular turn followed by a lane change at 0.1 m/s, with
# the simulation gains of Table 2, LOS constant K = 1.5, L = 0.9 m (Table 1). The paper gives no
# coordinates. Here: 0.5 m straight heading +y, a 90-degree right turn of 1.0 m radius (centre
# (1.8, 1.2), way points every 10 degrees from tp::guidance::arc_waypoints(1.8, 1.2, 1.0, pi,
# -pi/2, 10 deg, 0.1)), 0.8 m straight heading +x, a lane change 1.0 m to the right over 2.0 m,
# and 0.9 m straight. It fits the soil bin: x 0.8..5.5, y 0.7..2.2 on the 6.0 m x 3.7 m bed,
# 0.5 m or more from the edges (0.7 m at the start, so the vehicle's tail is on the bed), so no
# larger sea-floor area is needed.
#
# The vehicle starts at rest on the first way point, (0.8, 0.7), heading +y (yaw pi/2).
id: turn_lane_change_0p1
description: "Fig. 8: 90 deg right turn (R 1.0 m) then lane change 1.0 m right, 0.1 m/s, K = 1.5"
law: tangent_los
los_k: 1.5
vehicle_length_m: 0.9
accept_radius_m: 0.05
link_loss: {policy: stop, timeout_s: 5}
start: {x_m: 0.8, y_m: 0.7, yaw_rad: 1.5707963267948966}
waypoints:  # [x_m, y_m, speed_m_s]
  - [0.8000, 0.7000, 0.1]
  - [0.8000, 1.2000, 0.1]
  - [0.8152, 1.3736, 0.1]
  - [0.8603, 1.5420, 0.1]
  - [0.9340, 1.7000, 0.1]
  - [1.0340, 1.8428, 0.1]
  - [1.1572, 1.9660, 0.1]
  - [1.3000, 2.0660, 0.1]
  - [1.4580, 2.1397, 0.1]
  - [1.6264, 2.1848, 0.1]
  - [1.8000, 2.2000, 0.1]
  - [2.6000, 2.2000, 0.1]
  - [4.6000, 1.2000, 0.1]
  - [5.5000, 1.2000, 0.1]
