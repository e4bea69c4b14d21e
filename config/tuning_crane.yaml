# Tuning plan of the simulated crane's outer-boom gain schedule (hydrodamp_tuner, seed 4.5 / 7.2).
#
# Every load_kg x angle_deg (x current, for the moving tables) of `axes`, for each tuned table, is one
# scheduling point, tuned on its own episode by extremum seeking from zero gains. Run (about 30
# minutes on 2 cores):
#     tuner offline tuning_crane --out out/tuning --write config/gain_schedule_crane.yaml --force
description: >-
  Outer boom of the crane, pressure feedback (p_WR - p_WL, MPa). The moving tables (raise, lower) are
  tuned on the seed's Fig. 30 input, a lever step 0 -> 100 % (raise) or 0 -> -100 % (lower) held for
  1.5 s, scaled to the current axis's lever (80 and 100 %), for loads 0 / 500 / 1000 kg from two boom
  positions (psi 100 and 130 deg; lowering from lower angles reaches the end stop psi_min = 57 deg
  within the episode). The rest tables (rest_after_raise, rest_after_lower) are tuned on the stop
  after a second at full lever (seed 7.4 test condition 2), behind the moving tables just tuned (they
  damp that second, as in the controller), their cost over the 5 s from the lever's return to zero. The controller schedules over the angle at which the lever left zero, so each
  episode runs exactly the gains of its point. Target output: the tip accelerometer (seed 4.5: "the
  undesired vibration is the one measured by the accelerometer at the end of the boom"), cost Eq. 9.3
  on its across-boom reading high-passed at 0.5 Hz, so the share of g that changes with the boom angle
  is not counted as vibration; plus, for a motion, a penalty on lost travel (bleeding flow off damps
  too, by slowing the boom down, which an operator would not accept), and for a stop the ringing in the
  next 2.5 s, where the boom is against the open loop at both ends and how far it creeps after the
  first 2.5 s. The correction is a share of the valve's metered
  opening (hydrodamp_controller.valve_command): with the lever at rest it jumps the 42 % overlap.
machine: crane
section: outer_boom
feedback: pressure
hp_cutoff_hz: 1.0
supervisor: {authority: 0.3, slew_rate: 20.0}
# sample-to-command latency of the node graph: 1 sample (2 ms) more than in-process
delay_samples: 1
# behind counterbalance valves the crane's booms settle slowly after a stop: its open loop's angle
# (low-passed at 1 Hz) still moves 0.17 deg between 1.5 s and the end of a stop, 0.12 between 2 s and
# the end; the watch at rest starts its creep bound at 2 s, at 0.2 deg. Its damped stops carry the
# outer boom up to 2 deg from the release on the way to where the open loop ends: held to 0.3 deg of
# the release (the default hold_deg) they lost their damping (2-23 % less ringing after a raise,
# against 11-57 %), so the hold is left at its ceiling
rest_watch: {settle_s: 2.0, creep_deg: 0.2, hold_deg: 5.0}
# share of the valve's full opening per MPa (P*), per MPa/s (D*); start 0. `scale`: a second search from zero in
# asinh(gain / scale) units, fine near zero; each point keeps the better search. At the full lever
# the cost is flat around zero gains and only the first, linear search's wide dither finds the slope;
# at 80 % lever the best gains are ~0.005-0.013 (a grid, bench/schedule_quality.py --grid) and the
# wide dither jumped over them: those points kept zero gains or a third of what they allow.
gains:
  P: {lower: -0.2, upper: 0.2, scale: 0.01}
  D: {lower: -0.004, upper: 0.004, scale: 0.0005}
extremum_seeking: {alpha: 0.4, gamma: 2.0, phi: -0.3, alpha_decay: 0.97, alpha_min: 0.03, max_step: 0.15}
iterations: {max: 150, min: 40, window: 20, tolerance: 0.01}
# the stop points also score a grid of 0 and each bound halved 0..n-1 times (11 x 7 gains) and keep
# its best if the two searches end worse: the stop costs are rugged, and at 130 deg / 1000 kg after a
# raise both searches ended where the boom crept 0.18 deg while the grid held gains that leave it put
stop_grid: {P: 5, D: 3}
# a point whose gains the stability check flags (unstable, or less damped than open loop, at the
# point's lever): 'safe' writes the best gains of its search that pass, 'keep' writes them flagged
on_flagged: safe
directions: [raise, lower, rest_after_raise, rest_after_lower]
# vibration (Eq. 9.3 on the tip accelerometer) plus the motion lost beyond 1 %, at 20 x the excess:
# the moving tables act during the motion that ends in a stop, and with 5 % (10 x) they bled the
# second's raise before a stop by 0.6-1.3 deg and made several stops ring more than the rest tables
# alone (bench/stop_damping.py), as on the excavator (its plan: with 2 % its lowering took 0.5 deg)
cost:
  kind: weighted
  terms:
  - [1.0, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5}]
  - [20.0, {kind: travel_loss, target: angle, tolerance: 0.01}]
# current: the lever magnitude |C_n|; each episode's lever is scaled to it. Gains tuned at the full
# lever alone bleed a part-lever motion to a crawl or make it oscillate (the valve meters steeply
# between 0.7 and 0.8): the stability check flags them there (docs/tuner.md).
axes:
  load_kg: [0, 500, 1000]
  current: [0.8, 1.0]
  angle_deg: [100, 130]
episodes:
  raise_100:
    direction: raise
    angle_deg: 100
    profile: {duration_s: 1.8, commands: {outer_boom: [[0.0, 0.0], [0.3, 1.0]]}, initial_deg: {main_boom: 45}}
  raise_130:
    direction: raise
    angle_deg: 130
    profile: {duration_s: 1.8, commands: {outer_boom: [[0.0, 0.0], [0.3, 1.0]]}, initial_deg: {main_boom: 45}}
  lower_100:
    direction: lower
    angle_deg: 100
    profile: {duration_s: 1.8, commands: {outer_boom: [[0.0, 0.0], [0.3, -1.0]]}, initial_deg: {main_boom: 45}}
  lower_130:
    direction: lower
    angle_deg: 130
    profile: {duration_s: 1.8, commands: {outer_boom: [[0.0, 0.0], [0.3, -1.0]]}, initial_deg: {main_boom: 45}}
  stop_after_raise_100: &stop_raise
    direction: rest_after_raise
    angle_deg: 100
    profile: {duration_s: 6.3, commands: {outer_boom: [[0.0, 0.0], [0.3, 1.0], [1.3, 0.0]]}, initial_deg: {main_boom: 45}}
    # the stop's ringing over the 2.5 s from the release (the figure), and over the 2.5 s after them
    # at half weight; where the boom is against the open loop at both ends, 0.27 deg free (0.3 is the
    # target: a search sits on its tolerance's edge); and how far it creeps after the first 2.5 s
    # beyond the open loop's own drift, 0.05 deg free. Charged over 2.5 s alone, the seeker found at
    # 130 deg corrections that drain the rod chamber through its counterbalance valve until it
    # cavitates: the boom then crept 0.23 deg up as the chamber refilled, and at 100 deg / 500 kg
    # the tip rang on 1.2 x the open loop's after the window
    cost: &stop_cost
      kind: weighted
      terms:
      - [1.0, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5, t2_s: 3.8}]
      - [0.5, {kind: integral_abs, target: accelerometer, highpass_hz: 0.5, t1_s: 3.8, t2_s: 6.3}]
      - [5.0, {kind: final_offset, target: angle, tolerance: 0.27, t2_s: 3.8}]
      - [5.0, {kind: final_offset, target: angle, tolerance: 0.27}]
      - [5.0, {kind: creep, target: angle, tolerance: 0.05, t1_s: 3.8}]
  stop_after_raise_130:
    <<: *stop_raise
    angle_deg: 130
    # here the correction leaves the rod chamber cavitated and the boom swings slowly for seconds
    # (0.2 deg 2.5 s after the release with 1000 kg): the creep is charged over the 10 s after the window
    profile: {duration_s: 13.8, commands: {outer_boom: [[0.0, 0.0], [0.3, 1.0], [1.3, 0.0]]}, initial_deg: {main_boom: 45}}
  stop_after_lower_100: &stop_lower
    direction: rest_after_lower
    angle_deg: 100
    profile: {duration_s: 6.3, commands: {outer_boom: [[0.0, 0.0], [0.3, -1.0], [1.3, 0.0]]}, initial_deg: {main_boom: 45}}
    cost: *stop_cost
  stop_after_lower_130:
    <<: *stop_lower
    angle_deg: 130
