# Fig. 12-13 of Hong et al. (experiment): a single lane change at 0.1 m/s, LOS constant K = 1
# (Table 3), L = 0.9 m (Table 1). The paper gives no coordinates; this lane change moves 1.0 m to
# the left over 2.5 m of travel (21.8 degrees), gentler than the double lane change of Fig. 14.
#
# Soil bin 6.0 m x 3.7 m, path kept 0.5 m or more from the edges: x 0.7..5.5, y 1.35..2.35.
# The vehicle starts at rest on the first way point, (0.7, 1.35), heading +x.
id: lane_change_0p1
description: "Fig. 12: lane change 1.0 m left over 2.5 m, 0.1 m/s, tangent LOS, K = 1"
law: tangent_los
los_k: 1.0
vehicle_length_m: 0.9
accept_radius_m: 0.05
link_loss: {policy: stop, timeout_s: 5}
start: {x_m: 0.7, y_m: 1.35, yaw_rad: 0.0}
waypoints:  # [x_m, y_m, speed_m_s]
  - [0.7, 1.35, 0.1]
  - [2.0, 1.35, 0.1]
  - [4.5, 2.35, 0.1]
  - [5.5, 2.35, 0.1]
