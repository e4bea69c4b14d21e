# Tuning plan of the wheel loader's active ride control (hydrodamp_tuner, seed 10.2).
#     tuner offline tuning_wheel_loader --out out/tuning_wl --write config/gain_schedule_wheel_loader.yaml
description: >-
  Boom of the wheel loader driving at 35 km/h on the description's road with the lever at zero
  (seed 10.3), pressure feedback from the raise workport alone (one sensor, 10.1), the boom angle
  compensator of Fig. 80 holding the carry angle. Operator-comfort mode: J_cab, Eq. 9.3 on the cab's
  vertical acceleration; the load-transport mode is the same plan with target accelerometer.bucket.
  Raise and lower gains over the load (Eq. 9.1): with the lever at zero the controller runs the raise
  table, so the plan tunes that one and writes it to both. Each episode is the first 8 s of the drive
  (the road ramps in over its first 10 m); bench/wheel_loader_ride.py scores the 20 s drive.
machine: wheel_loader
section: boom
feedback: raise_pressure
hp_cutoff_hz: 0.5
directions: [raise]
# The ride control moves the boom with the road while the lever rests (+-1 deg with the acceleration
# feedback) and the angle hold brings it back, metering one way against the damping's net sink:
# the watch at rest bounds the boom's travel and creep at their ceilings and leaves one-way metering
# and the hold of the angle to the boom angle compensator
rest_watch: {travel_deg: 5.0, creep_deg: 1.0, one_way: false, hold_deg: 5.0}
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.1, limit: 0.15}
supervisor: {authority: 0.5, slew_rate: 50.0}
delay_samples: 1
gains:                       # normalised current per MPa of p_WR (P*), per MPa/s (D*)
  P: {lower: -0.08, upper: 0.04}
  D: {lower: -0.004, upper: 0.004}
extremum_seeking: {alpha: 0.4, gamma: 2.0, phi: -0.3, alpha_decay: 0.95, alpha_min: 0.03, max_step: 0.15}
iterations: {max: 50, min: 20, window: 10, tolerance: 0.01}
on_flagged: safe
cost: {kind: integral_abs, target: accelerometer.cab, t1_s: 1.5}
axes:
  load_kg: [0, 2250, 4500]
episodes:
  drive:
    direction: raise
    profile: {duration_s: 8.0, commands: {boom: [[0.0, 0.0]]}, initial_deg: {boom: 70}}
