id: tol
los_k: 1.0
vehicle_length_m: 0.9
tolerance: {cross_track_m: 0.05, nav_error_m: 0.1}
waypoints:
  - [0.7, 1.35, 0.1]
  - [2.0, 1.35, 0.1]
