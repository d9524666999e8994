# Fig. 14-15 of Hong et al. (experiment): obstacle avoidance, a double lane change at 0.1 m/s,
# LOS constant K = 1 (Table 3), L = 0.9 m (Table 1). The paper gives no coordinates, only that the
# lane change is steeper than the single one of Fig. 12: here 0.8 m to the left over 1.0 m of
# travel (38.7 degrees), 0.8 m alongside the obstacle, and 0.8 m back over 1.0 m.
#
# Soil bin 6.0 m x 3.7 m, path kept 0.5 m or more from the edges: x 0.6..5.5, y 1.35..2.15.
# The vehicle starts at rest on the first way point, (0.6, 1.35), heading +x.
id: double_lane_change_0p1
description: "Fig. 14: double lane change (obstacle avoidance) 0.8 m over 1.0 m, 0.1 m/s, K = 1"
law: tangent_los
los_k: 1.0
vehicle_length_m: 0.9
accept_radius_m: 0.05
link_loss: {policy: stop, timeout_s: 5}
start: {x_m: 0.6, y_m: 1.35, yaw_rad: 0.0}
waypoints:  # [x_m, y_m, speed_m_s]
  - [0.6, 1.35, 0.1]
  - [1.5, 1.35, 0.1]
  - [2.5, 2.15, 0.1]
  - [3.3, 2.15, 0.1]
  - [4.3, 1.35, 0.1]
  - [5.5, 1.35, 0.1]
