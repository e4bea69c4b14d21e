# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_crane.yaml.
# Tuned: P*, D* of outer_boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: atlas_125_class_crane
feedback: pressure
hp_cutoff_hz: 1.0
sections:
  main_boom:
    axes: {}
    raise: {P: 0.0, I: 0.0, D: 0.0}
    lower: {P: 0.0, I: 0.0, D: 0.0}
  outer_boom:
    axes:
      load_kg: [0.0, 500.0, 1000.0]
      angle_deg: [100.0, 130.0]
    raise:
      P:
      - [-0.06363890854867253, -0.020872397581751967]
      - [-0.026106561692534898, -0.011202732324244298]
      - [-0.03477968834560362, -0.009312811849830219]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.0016075477209309894, 0.0015567499190290639]
      - [-0.0035136366393257014, 0.0016866280307230393]
      - [-0.003337611532250942, -0.0003394829565680675]
    lower:
      P:
      - [-0.07073608081240577, -0.08727669015669653]
      - [-0.07936692242347963, -0.10564699533480366]
      - [-0.10747823236163237, -0.1469003393606599]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.003561027336864713, -0.0014474376585265185]
      - [-0.0034989621086141238, 0.0016363133431199987]
      - [0.0027615711396718947, 0.0023427767854136204]
tuning:
  plan: tuning_crane.yaml
  section: outer_boom
  cost:
    kind: weighted
    targets: [accelerometer, psi]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.3
  points:
  - episode: raise_100_0kg
    direction: raise
    load_kg: 0.0
    angle_deg: 100.0
    gains: {P: -0.06363890854867253, D: -0.0016075477209309894}
    cost: 0.2706548302939834
    open_loop_cost: 1.0
    reduction_pct: 72.93
    iterations: 78
    converged: true
    tuned: true
  - episode: raise_130_0kg
    direction: raise
    load_kg: 0.0
    angle_deg: 130.0
    gains: {P: -0.020872397581751967, D: 0.0015567499190290639}
    cost: 0.3382578351428852
    open_loop_cost: 1.0
    reduction_pct: 66.17
    iterations: 140
    converged: true
    tuned: true
  - episode: raise_100_500kg
    direction: raise
    load_kg: 500.0
    angle_deg: 100.0
    gains: {P: -0.026106561692534898, D: -0.0035136366393257014}
    cost: 0.6389720724376987
    open_loop_cost: 1.0
    reduction_pct: 36.1
    iterations: 78
    converged: true
    tuned: true
  - episode: raise_130_500kg
    direction: raise
    load_kg: 500.0
    angle_deg: 130.0
    gains: {P: -0.011202732324244298, D: 0.0016866280307230393}
    cost: 0.5396227358947501
    open_loop_cost: 1.0
    reduction_pct: 46.04
    iterations: 74
    converged: true
    tuned: true
  - episode: raise_100_1000kg
    direction: raise
    load_kg: 1000.0
    angle_deg: 100.0
    gains: {P: -0.03477968834560362, D: -0.003337611532250942}
    cost: 0.6549775619823486
    open_loop_cost: 1.0
    reduction_pct: 34.5
    iterations: 76
    converged: true
    tuned: true
  - episode: raise_130_1000kg
    direction: raise
    load_kg: 1000.0
    angle_deg: 130.0
    gains: {P: -0.009312811849830219, D: -0.0003394829565680675}
    cost: 0.9898096701867088
    open_loop_cost: 1.0
    reduction_pct: 1.02
    iterations: 65
    converged: true
    tuned: true
  - episode: lower_100_0kg
    direction: lower
    load_kg: 0.0
    angle_deg: 100.0
    gains: {P: -0.07073608081240577, D: -0.003561027336864713}
    cost: 0.37322115692482766
    open_loop_cost: 1.0
    reduction_pct: 62.68
    iterations: 121
    converged: true
    tuned: true
  - episode: lower_130_0kg
    direction: lower
    load_kg: 0.0
    angle_deg: 130.0
    gains: {P: -0.08727669015669653, D: -0.0014474376585265185}
    cost: 0.33785232843029217
    open_loop_cost: 1.0
    reduction_pct: 66.21
    iterations: 88
    converged: true
    tuned: true
  - episode: lower_100_500kg
    direction: lower
    load_kg: 500.0
    angle_deg: 100.0
    gains: {P: -0.07936692242347963, D: -0.0034989621086141238}
    cost: 0.41402138724358556
    open_loop_cost: 1.0
    reduction_pct: 58.6
    iterations: 76
    converged: true
    tuned: true
  - episode: lower_130_500kg
    direction: lower
    load_kg: 500.0
    angle_deg: 130.0
    gains: {P: -0.10564699533480366, D: 0.0016363133431199987}
    cost: 0.18659654142041698
    open_loop_cost: 1.0
    reduction_pct: 81.34
    iterations: 62
    converged: true
    tuned: true
  - episode: lower_100_1000kg
    direction: lower
    load_kg: 1000.0
    angle_deg: 100.0
    gains: {P: -0.10747823236163237, D: 0.0027615711396718947}
    cost: 0.23776142990555518
    open_loop_cost: 1.0
    reduction_pct: 76.22
    iterations: 90
    converged: true
    tuned: true
  - episode: lower_130_1000kg
    direction: lower
    load_kg: 1000.0
    angle_deg: 130.0
    gains: {P: -0.1469003393606599, D: 0.0023427767854136204}
    cost: 0.16358921323192976
    open_loop_cost: 1.0
    reduction_pct: 83.64
    iterations: 70
    converged: true
    tuned: true
