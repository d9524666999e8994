# Net track force vs slip — Hong et al., "A path tracking control algorithm for underwater mining
# vehicles", Fig. 11 (straight runs of the scale vehicle on Bentonite soil, linear least-squares fit).
#
# What the paper gives:
#   - the force axis is the SUM of the net forces (traction minus resistance) of BOTH tracks;
#   - zero net force at about 3 % slip (the slip needed just to start moving);
#   - about 589 N measured maximum total net force;
#   - the fit is a straight line.
# What it does not give, and is ASSUMED here:
#   - the slip at which 589 N was measured. Assumed 0.25 (top of the measured range), so the slope
#     is 589 N / (0.25 - 0.03) = 2677.27 N per unit slip (total of both tracks).
#   - anything below 3 % slip. The line is extended with the same slope down to slip -0.1
#     (-348.045 N), so the controller can ask a track for a negative net force (the inner track of
#     a turn, or slowing down) instead of having no heading authority at zero total force.
#     Braking on this soil was not measured; treat that branch as a guess.
#
# How the controller uses it: in a straight run each track carries half of the total, so the desired
# slip of ONE track with desired net force F_track is slip_for_total_force(2 * F_track), i.e. the
# curve is read at twice the per-track force. (The paper also uses the straight-run curve while
# turning, for lack of turning data; so does trackpilot.)
#
# Outside [-0.1, 0.25] the curve is held at its end values (no extrapolation): the controller limits
# each track's desired net force to [-348.045/2, 589/2] N.
source: "Hong et al., Fig. 11: linear fit, 0 N at slip 0.03, 589 N at slip 0.25 (assumed), extended linearly to slip -0.1 (assumed)"
fit: "linear, 2677.27 N per unit slip (total of both tracks), zero force at slip 0.03"
points:
  - [-0.10, -348.045]
  - [0.03, 0.0]
  - [0.25, 589.0]
