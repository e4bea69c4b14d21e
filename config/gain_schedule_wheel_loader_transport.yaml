# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_wheel_loader_transport.yaml.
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
      P: [-0.019800154836691668, -0.02194976825185799, 0.003076920631655825]
      I: [0.0, 0.0, 0.0]
      D: [-0.002077774031385207, -0.002010516442111782, -0.0019990880429491065]
    lower:
      P: [-0.019800154836691668, -0.02194976825185799, 0.003076920631655825]
      I: [0.0, 0.0, 0.0]
      D: [-0.002077774031385207, -0.002010516442111782, -0.0019990880429491065]
angle_hold:
  boom: {kp_per_deg: 0.1, ki_per_deg_s: 0.1, limit: 0.15}
tuning:
  plan: tuning_wheel_loader_transport.yaml
  section: boom
  cost:
    kind: integral_abs
    targets: [accelerometer.bucket]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.5
  points:
  - episode: drive_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.019800154836691668, D: -0.002077774031385207}
    cost: 25.202239999997403
    open_loop_cost: 26.92461999999723
    reduction_pct: 6.4
    iterations: 45
    converged: true
    tuned: true
  - episode: drive_2250kg
    direction: raise
    load_kg: 2250.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: -0.02194976825185799, D: -0.002010516442111782}
    cost: 18.10975999999808
    open_loop_cost: 19.625079999997944
    reduction_pct: 7.72
    iterations: 43
    converged: true
    tuned: true
  - episode: drive_4500kg
    direction: raise
    load_kg: 4500.0
    current: 1.0
    angle_deg: 70.0
    gains: {P: 0.003076920631655825, D: -0.0019990880429491065}
    cost: 13.132749999998614
    open_loop_cost: 13.847519999998543
    reduction_pct: 5.16
    iterations: 45
    converged: true
    tuned: true
