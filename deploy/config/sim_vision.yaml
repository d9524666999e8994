# Vision in the loop: layered after vehicle.yaml and sim.yaml. The plant stops publishing its
# synthetic fixes; the simulated camera renders frames and tp-vision localises the vehicle from
# real AprilTag detections: plant -> camera -> vision -> fusion -> guidance -> control -> motor I/O.
plant:
  publish_fixes: false
camera_sim:
  tag_map_file: vision/tag_map.yaml
  rate_hz: 10
  width_px: 1280
  height_px: 960
vision:
  source: bus
  tag_map_file: vision/tag_map.yaml
  calibration_file: vision/sim_camera_1280x960.yaml
