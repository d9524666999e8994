# Open-loop straight run, Hong et al. Fig. 4: a pre-scheduled, equal sprocket speed history, no
# feedback; the paper's run travelled about 1.5 m.
# 2.06 rad/s at r = 0.05 m is 0.103 m/s of track speed; at the ~3 % straight-run slip of the soil
# (deploy/config/vehicle.yaml) the vehicle moves at 0.10 m/s. 1 s ramps keep the sprocket
# acceleration (2.06 rad/s^2) inside the motor limit. Format: sim/model/open_loop.hpp.
description: "Fig. 4: open-loop straight run, 2.06 rad/s both sprockets (~0.1 m/s), ~1.5 m"
points:
  - {t_s: 0.0, left_rad_s: 0.0, right_rad_s: 0.0}
  - {t_s: 1.0, left_rad_s: 2.06, right_rad_s: 2.06}
  - {t_s: 15.0, left_rad_s: 2.06, right_rad_s: 2.06}
  - {t_s: 16.0, left_rad_s: 0.0, right_rad_s: 0.0}
  - {t_s: 18.0, left_rad_s: 0.0, right_rad_s: 0.0}
