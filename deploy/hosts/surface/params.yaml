# Parameters of the surface PC's station (print them all with tp-station --print-params).
station:
  # The vehicle's PathStatus arrives at guidance's rate (20 Hz); this long without one (wall
  # time) and the station reports the link lost. Below the missions' link-loss timeout (5 s),
  # so the operator hears of it before the vehicle pauses.
  link_timeout_s: 3.0
  # tp-station run gives up following a mission whose link stays down this long.
  link_wait_s: 300.0
  # tp-station run: resume a mission the vehicle paused for link loss once the link is back
  # (same as --resume-after-link-loss). Off: an operator looks before the vehicle moves again.
  auto_resume: false
