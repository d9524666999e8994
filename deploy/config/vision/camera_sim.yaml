# The simulated overhead camera (tp::camera_sim::CameraSimParams, prefix "camera_sim.").
# Its intrinsics are written out in sim_camera_<W>x<H>.yaml for the vision side; change both
# together (tests/unit/vision checks that they agree at the default settings).
camera_sim:
  width_px: 1280            # 640x480 and 1920x1080 also have calibration files
  height_px: 960
  hfov_rad: 1.24
  fy_over_fx: 1.0
  cx_offset_px: 3.5
  cy_offset_px: -2.5
  k1: -0.12
  k2: 0.03
  p1: 0.0005
  p2: -0.0003
  k3: 0.0
  camera_x_m: 3.0           # over the bed centre, 4.5 m up, slightly tilted
  camera_y_m: 1.85
  camera_z_m: 4.5
  camera_yaw_rad: 0.0
  camera_pitch_rad: 0.02
  camera_roll_rad: -0.015
  vehicle_length_m: 0.9
  vehicle_width_m: 0.75
  vehicle_height_m: 0.4     # the vehicle tag's z_m in tag_map.yaml
  soil_grey: 140.0
  soil_texture_std: 22.0
  floor_grey: 70.0
  vehicle_grey: 60.0
  tag_black_grey: 25.0
  tag_white_grey: 225.0
  draw_fixed_tags: true
  draw_vehicle: true
  noise_std: 2.0
  blur_length_px: 0.0
  blur_angle_rad: 0.0
  gain: 1.0
  offset_grey: 0.0
  gain_jitter: 0.02
  offset_jitter_grey: 3.0
  vignetting: 0.15
  seed: 1
