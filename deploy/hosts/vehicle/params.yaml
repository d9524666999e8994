# Parameters of the vehicle PC's services (layered after deploy/config/vehicle.yaml, which holds
# the vehicle and soil). Each service reads its own sections; print a service's full table with
# --print-params. The same values as deploy/config/sim.yaml, so a bench run with the plant on this
# host flies as the simulation does; relative paths are taken against this file's folder.
control:
  preset: trackpilot
  slip_curve_file: ../../config/slip_curve_plant.yaml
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
# Bench only (tp-plant standing in for the drivers, encoders, gyro and fixes).
plant:
  rate_hz: 1000
  clock_period_s: 0.005
  truth_rate_hz: 20
sensors:
  seed: 7
