# The wheel loader's operator-comfort mode with acceleration feedback from the cab accelerometer
# (seed 4.6, 10.4): the plan of tuning_wheel_loader.yaml on the cab's vertical acceleration instead of
# p_WR. The controller runs it with
#     -p schedule:=gain_schedule_wheel_loader_accel
#     tuner offline tuning_wheel_loader_accel --out out/tuning_wl_accel --write config/gain_schedule_wheel_loader_accel.yaml
extends: tuning_wheel_loader.yaml
description: >-
  Operator-comfort mode with cab acceleration feedback: J_cab (Eq. 9.3), P*, I*, D* on the cab's
  vertical acceleration, a 5 Hz low-pass, the valve-overlap jump and lowering balance, a stronger
  boom angle hold.
feedback: acceleration
# the cab's ride modes sit at 2.5-3.5 Hz, closer to the boom's 13 Hz oil-spring mode than the
# bucket's 1.5 Hz: the low-pass is the compromise between its phase lag there and the gain it leaves
# at 13 Hz (2.5-6.5 Hz, first to fourth order and a 13 Hz notch measured; with the lowering balance
# 5 Hz, second order, best; 4 Hz without it); the valve's metering edges
# open at 5 % current (wheel_loader.yaml)
hp_cutoff_hz: 0.5
lp_cutoff_hz: 5.0
valve_overlap: 0.05
# at rest a lowering correction meters A -> T across the whole raise pressure, a raising one P -> A
# across the 20 bar margin: 90/70 mm^2 and sqrt(57/20) make the lowering 2.2 times stronger at the
# carry pressure, an oscillating correction rectifies into a sinking boom (under input stalls the
# hold lost it): lowering corrections scaled by (70/90) sqrt(20 bar / p_WR)
lowering_balance: {area_ratio: 0.778, margin_bar: 20}
# I* acts on the high-passed acceleration, the cab's vertical velocity: it moves the boom with the
# road's longer waves, so the hold gets the integral and the authority to bring it back (with the
# comfort plan's hold the boom ended 3.7 deg low after 20 s)
# The ride control moves the boom with the road while the lever rests (+-1 deg with the acceleration
# feedback) and the angle hold brings it back, metering one way against the damping's net sink:
# the watch at rest bounds the boom's travel and creep at their ceilings and leaves one-way metering
# and the hold of the angle to the boom angle compensator
rest_watch: {travel_deg: 5.0, creep_deg: 1.0, one_way: false, hold_deg: 5.0}
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.5, limit: 0.3}
gains:                       # normalised current per m/s^2 (P*), per m/s (I*), per m/s^3 (D*)
  P: {lower: -0.06, upper: 0.03}
  I: {lower: -1.0, upper: 5.0}
  D: {lower: -0.012, upper: 0.004}
