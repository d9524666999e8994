%YAML:1.0
---
# The simulated overhead camera's exact intrinsics at 640x480 (tp::camera_sim::CameraSimParams
# defaults: hfov 1.24 rad, principal point offset (3.5, -2.5) px at 1280 wide, k1 -0.12, k2 0.03,
# p1 0.0005, p2 -0.0003), in OpenCV's calibration file format, as tp-calibrate writes it. For a
# real camera, replace it with tp-calibrate's output for that camera.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 448.2363956962108, 0., 321.25, 0., 448.2363956962108, 238.25, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.12, 0.03, 0.0005, -0.0003, 0.0 ]
