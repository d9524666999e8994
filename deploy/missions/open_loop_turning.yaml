# Open-loop turning run, Hong et al. Fig. 5: the track speed ratio omega_L/omega_R rises gradually
# from 1.4 to 2.5 (left faster: a clockwise turn, to the right), no feedback.
# omega_L + omega_R is held at 4.12 rad/s, i.e. a mean track speed of 0.103 m/s at r = 0.05 m, so
# the vehicle moves at ~0.1 m/s as in the paper. After a 1 s ramp to ratio 1.4 the ratio steps up
# by 0.1 every 2.5 s (linear interpolation between the points makes it rise smoothly), reaching 2.5
# at 28.5 s; a 1 s ramp then stops the vehicle. Format: sim/model/open_loop.hpp.
description: "Fig. 5: open-loop turn, omega_L/omega_R 1.4 -> 2.5 over 27.5 s, ~0.1 m/s"
points:
  - {t_s: 0.0, left_rad_s: 0.0, right_rad_s: 0.0}
  - {t_s: 1.0, left_rad_s: 2.403, right_rad_s: 1.717}    # ratio 1.4
  - {t_s: 3.5, left_rad_s: 2.472, right_rad_s: 1.648}    # ratio 1.5
  - {t_s: 6.0, left_rad_s: 2.535, right_rad_s: 1.585}    # ratio 1.6
  - {t_s: 8.5, left_rad_s: 2.594, right_rad_s: 1.526}    # ratio 1.7
  - {t_s: 11.0, left_rad_s: 2.649, right_rad_s: 1.471}   # ratio 1.8
  - {t_s: 13.5, left_rad_s: 2.699, right_rad_s: 1.421}   # ratio 1.9
  - {t_s: 16.0, left_rad_s: 2.747, right_rad_s: 1.373}   # ratio 2.0
  - {t_s: 18.5, left_rad_s: 2.791, right_rad_s: 1.329}   # ratio 2.1
  - {t_s: 21.0, left_rad_s: 2.833, right_rad_s: 1.287}   # ratio 2.2
  - {t_s: 23.5, left_rad_s: 2.872, right_rad_s: 1.248}   # ratio 2.3
  - {t_s: 26.0, left_rad_s: 2.908, right_rad_s: 1.212}   # ratio 2.4
  - {t_s: 28.5, left_rad_s: 2.943, right_rad_s: 1.177}   # ratio 2.5
  - {t_s: 29.5, left_rad_s: 0.0, right_rad_s: 0.0}
  - {t_s: 31.0, left_rad_s: 0.0, right_rad_s: 0.0}
