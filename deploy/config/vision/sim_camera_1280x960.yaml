%YAML:1.0
---
# The simulated overhead camera's exact intrinsics at 1280x960 (tp::camera_sim::CameraSimParams
# defaults: hfov 1.24 rad, principal point offset (3.5, -2.5) px at 1280 wide, k1 -0.12, k2 0.03,
# p1 0.0005, p2 -0.0003), in OpenCV's calibration file format, as tp-calibrate writes it. For a
# real camera, replace it with tp-calibrate's output for that camera.
image_width: 1280
image_height: 960
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 896.4727913924216, 0., 643.0, 0., 896.4727913924216, 477.0, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.12, 0.03, 0.0005, -0.0003, 0.0 ]
