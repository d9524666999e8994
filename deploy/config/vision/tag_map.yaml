# AprilTag map of the 6.0 m x 3.7 m soil bin (tp::vision::TagMap).
#
# World frame: x along the bed's 6.0 m length, y across its 3.7 m width, z up, origin at the bed
# corner by fixed tag 1. Fixed tags lie flat on the bed plane z = 0 at surveyed positions and
# define the world frame; six of them, at the corners and the middle of the long edges, so that
# the vehicle (0.9 m x 0.75 m) can hide two and the camera pose is still over-determined.
# size_m is the edge of the black border (what the detector finds); the printed square with its
# white margin is 10/8 of that for tag36h11 (0.375 m here). yaw_rad is the world angle of the
# printed tag's rightward axis; the printed top then points to yaw + 90 degrees.
family: tag36h11
bed:
  length_m: 6.0
  width_m: 3.7
fixed_tags:
  - {id: 1, size_m: 0.30, x_m: 0.30, y_m: 0.30, yaw_rad: 0.0}
  - {id: 2, size_m: 0.30, x_m: 3.00, y_m: 0.30, yaw_rad: 0.0}
  - {id: 3, size_m: 0.30, x_m: 5.70, y_m: 0.30, yaw_rad: 0.0}
  - {id: 4, size_m: 0.30, x_m: 5.70, y_m: 3.40, yaw_rad: 0.0}
  - {id: 5, size_m: 0.30, x_m: 3.00, y_m: 3.40, yaw_rad: 0.0}
  - {id: 6, size_m: 0.30, x_m: 0.30, y_m: 3.40, yaw_rad: 0.0}
# The vehicle's tag: 0.3 m, level on the 0.4 m high top, centred over the mass centre, its
# rightward axis along the vehicle's forward axis (body x). Measure offset_x_m / offset_y_m
# (body frame: x forward, y left) and yaw_offset_rad when it is mounted elsewhere.
vehicle_tag:
  id: 0
  size_m: 0.30
  z_m: 0.40
  offset_x_m: 0.0
  offset_y_m: 0.0
  yaw_offset_rad: 0.0
