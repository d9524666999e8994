# Straight run for the slip-curve identification (Hong et al. Section 5, Fig. 11: "several
# straight runs under different loading conditions"), used by deploy/ident-runs.sh: both sprockets
# at 2.06 rad/s (0.103 m/s of track speed, ~0.1 m/s at the ~3 % unloaded slip), held 40 s so the
# steady window is long: the slip comes from the speed over ground, and 1 cm fix noise over a
# 37 s window leaves ~4e-5 m/s (4e-4 slip) of error, against ~2e-3 over the 11 s window of the
# Fig. 4 schedule. ~4 m of travel: fits the 6 m test bed from x = 0.5 m. No feedback; 1 s ramps
# keep the sprocket acceleration inside the motor limit. Format: sim/model/open_loop.hpp.
description: "slip-curve identification: straight, 2.06 rad/s both sprockets, 40 s held"
points:
  - {t_s: 0.0, left_rad_s: 0.0, right_rad_s: 0.0}
  - {t_s: 1.0, left_rad_s: 2.06, right_rad_s: 2.06}
  - {t_s: 41.0, left_rad_s: 2.06, right_rad_s: 2.06}
  - {t_s: 42.0, left_rad_s: 0.0, right_rad_s: 0.0}
  - {t_s: 43.0, left_rad_s: 0.0, right_rad_s: 0.0}
