# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_wheel_loader.yaml.
# Tuned: P*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: cnh_621f_class_wheel_loader
feedback: raise_pressure
hp_cutoff_hz: 0.5
sections:
  boom:
    axes:
      load_kg: [0.0, 2250.0, 4500.0]
    raise:
      P: [-0.018382439571666114, -0.017952973020742058, -0.019534666035716644]
      I: [0.0, 0.0, 0.0]
      D: [-0.0019871275102617643, -0.002101515209514723, -0.0023742082771242737]
    lower:
      P: [-0.018382439571666114, -0.017952973020742058, -0.019534666035716644]
      I: [0.0, 0.0, 0.0]
      D: [-0.0019871275102617643, -0.002101515209514723, -0.0023742082771242737]
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.1, limit: 0.15}
tuning:
  plan: tuning_wheel_loader.yaml
  section: boom
  cost:
    kind: integral_abs
    targets: [accelerometer.cab]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.5
  points:
  - episode: drive_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.018382439571666114, D: -0.0019871275102617643}
    cost: 17.568409999998234
    open_loop_cost: 17.743019999998214
    reduction_pct: 0.98
    iterations: 24
    converged: true
    tuned: true
  - episode: drive_2250kg
    direction: raise
    load_kg: 2250.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.017952973020742058, D: -0.002101515209514723}
    cost: 16.32696999999835
    open_loop_cost: 16.823859999998305
    reduction_pct: 2.95
    iterations: 32
    converged: true
    tuned: true
  - episode: drive_4500kg
    direction: raise
    load_kg: 4500.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.019534666035716644, D: -0.0023742082771242737}
    cost: 11.812519999998777
    open_loop_cost: 12.892419999998669
    reduction_pct: 8.38
    iterations: 41
    converged: true
    tuned: true
