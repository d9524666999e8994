# Simulation host configuration: every service reads its own sections of this file (and of
# vehicle.yaml, layered before it). Unknown keys are errors; print a service's table with
# --print-params to see every parameter with its unit, bounds and default.
plant:
  rate_hz: 1000
  clock_period_s: 0.005
  truth_rate_hz: 20
sensors:
  seed: 7
control:
  preset: trackpilot
  slip_curve_file: slip_curve_plant.yaml
  rate_hz: 20
guidance:
  rate_hz: 20
fusion:
  rate_hz: 50
motor_io:
  rate_hz: 100
  # The drive loop thread runs SCHED_FIFO 30: other processes cannot delay its ticks (needs
  # root, CAP_SYS_NICE or systemd's LimitRTPRIO; without it motor_io's Health says WARN).
  loop_priority: 30
