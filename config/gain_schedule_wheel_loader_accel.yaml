# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_wheel_loader_accel.yaml.
# Tuned: P*, I*, D* of boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: cnh_621f_class_wheel_loader
feedback: acceleration
hp_cutoff_hz: 0.5
lp_cutoff_hz: 5.0
valve_overlap: 0.05
lowering_balance: {area_ratio: 0.778, margin_bar: 20.0}
sections:
  boom:
    axes:
      load_kg: [0.0, 2250.0, 4500.0]
    raise:
      P: [0.0016122935839548366, -0.011256183688253445, -0.01857259049247475]
      I: [1.7095769652888644, 2.0863619438119736, 1.2988554960062213]
      D: [-0.0047413938834554884, -0.0032541994399127583, -0.002378843043450648]
    lower:
      P: [0.0016122935839548366, -0.011256183688253445, -0.01857259049247475]
      I: [1.7095769652888644, 2.0863619438119736, 1.2988554960062213]
      D: [-0.0047413938834554884, -0.0032541994399127583, -0.002378843043450648]
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.5, limit: 0.3}
tuning:
  plan: tuning_wheel_loader_accel.yaml
  section: boom
  cost:
    kind: integral_abs
    targets: [accelerometer.cab]
  tuned_gains: [P, I, D]
  delay_samples: 1
  authority: 0.5
  points:
  - episode: drive_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: 0.0016122935839548366, I: 1.7095769652888644, D: -0.0047413938834554884}
    cost: 12.750769999998727
    open_loop_cost: 17.739469999998214
    reduction_pct: 28.12
    iterations: 43
    converged: true
    tuned: true
  - episode: drive_2250kg
    direction: raise
    load_kg: 2250.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.011256183688253445, I: 2.0863619438119736, D: -0.0032541994399127583}
    cost: 10.739299999998945
    open_loop_cost: 16.831009999998304
    reduction_pct: 36.19
    iterations: 45
    converged: true
    tuned: true
  - episode: drive_4500kg
    direction: raise
    load_kg: 4500.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.01857259049247475, I: 1.2988554960062213, D: -0.002378843043450648}
    cost: 10.191169999998948
    open_loop_cost: 12.89128999999867
    reduction_pct: 20.95
    iterations: 42
    converged: true
    tuned: true
