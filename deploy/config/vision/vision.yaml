# Vision pipeline settings (tp::vision::PipelineParams, prefix "vision."). Every key here is
# declared with its unit, bounds and doc; print the table with the service's --print-params.
vision:
  detector:
    family: tag36h11          # must match tag_map.yaml
    decimate: 2.0             # quad search on a half-size image: ~36 ms at 1280x960, one thread
    threads: 1
    sigma_px: 0.0             # 0.8 helps on very noisy images
    refine_edges: true
    decode_sharpening: 0.25
    min_decision_margin: 20.0 # weaker decodes (blur, false positives) are dropped
    max_hamming: 1
    corner_offset_px: -0.5    # AprilTag -> OpenCV pixel convention
  camera_pose:
    min_fixed_tags: 2
    max_rms_reprojection_px: 0.6   # renders give 0.1-0.25; a focal length 7 % off gives more
    max_point_reprojection_px: 2.0
    drop_worst_tag: true           # a knocked tag is left out, and named
    min_corner_sigma_px: 0.2
  vehicle_pose:
    corner_sigma_px: 0.25
    border_margin_px: 4.0
    max_scale_error: 0.06
    max_fit_residual_px: 1.5
    bed_margin_m: 0.5
    position_floor_std_m: 0.002    # tag mounting survey, tilt of the vehicle top on soft soil
    yaw_floor_std_rad: 0.002
    include_camera_pose_covariance: true
  reuse_camera_pose: true          # the camera is fixed: the vehicle may hide fixed tags
  max_camera_pose_age_frames: 0
  # Between full-frame detections (every full_frame_period frames, which also re-estimate the
  # camera pose) detect only round the vehicle tag's last position: a few ms instead of ~36.
  track_vehicle_window: true
  full_frame_period: 15
  window_margin_tag_sizes: 1.0
  min_frame_contrast: 10.0
