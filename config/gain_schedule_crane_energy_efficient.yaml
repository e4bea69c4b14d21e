# Gain schedule written by hydrodamp_tuner (offline, in-process) from tuning_crane_energy_efficient.yaml.
# Tuned: P*, D* of outer_boom by extremum seeking from zero gains;
# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.
machine: atlas_125_class_crane_energy_efficient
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
      current: [0.8, 1.0]
      angle_deg: [100.0, 130.0]
    raise:
      P:
      - - [-0.0037818605179662347, 0.0]
        - [-0.06963084847314996, -0.044580446116898056]
      - - [0.0, 0.0]
        - [-0.027555919039136734, -0.026106561692534898]
      - - [0.0, 0.0]
        - [-0.03427062992301926, -0.016236151312004937]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [-0.0008385070454581859, 0.0]
        - [-0.0025860514571440078, -0.002159857866731371]
      - - [0.0, 0.0]
        - [-0.003457976960304935, -0.0035136366393257014]
      - - [0.0, 0.0]
        - [-0.0036986646850476258, -0.0002188629116686127]
    lower:
      P:
      - - [0.0, -0.0070226661996647295]
        - [-0.14088437762325043, -0.12178919597022222]
      - - [-0.0207865703014881, 0.0]
        - [-0.15687448189711423, -0.06787334380570131]
      - - [0.0, -0.00410052801399438]
        - [-0.1986358589237902, -0.07270198792650505]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [0.0, 5.137892562738078e-05]
        - [-0.000626097507625722, 0.001435109570798193]
      - - [-0.0001990356114486529, 0.0]
        - [0.003298686102544916, -0.0030721443398522884]
      - - [0.0, 0.00020840926128502902]
        - [-0.00042642167966722746, -0.00156256724911648]
tuning:
  plan: tuning_crane_energy_efficient.yaml
  section: outer_boom
  cost:
    kind: weighted
    targets: [accelerometer, psi]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.3
  points:
  - episode: raise_100_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0037818605179662347, D: -0.0008385070454581859}
    cost: 0.9257708167529931
    open_loop_cost: 1.0
    reduction_pct: 7.42
    iterations: 150
    converged: false
    note: 'the best gains were flagged by the stability check: iteration 28''s, the best that passes, written'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.679, zeta: 0.0997}
      closed_loop: {f_hz: 14.459, zeta: 0.1346}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 150
    converged: false
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000113
      open_loop: {f_hz: 2.547, zeta: 0.1269}
      closed_loop: {f_hz: 2.547, zeta: 0.1269}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.06963084847314996, D: -0.0025860514571440078}
    cost: 0.30540172387557873
    open_loop_cost: 1.0
    reduction_pct: 69.46
    iterations: 98
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.682, zeta: 0.0933}
      closed_loop: {f_hz: 2.682, zeta: 0.0933}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.044580446116898056, D: -0.002159857866731371}
    cost: 0.50601938849481
    open_loop_cost: 1.0
    reduction_pct: 49.4
    iterations: 74
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.00009
      open_loop: {f_hz: 2.534, zeta: 0.1088}
      closed_loop: {f_hz: 2.534, zeta: 0.1088}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 150
    converged: false
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000002
      open_loop: {f_hz: 2.174, zeta: 0.1226}
      closed_loop: {f_hz: 2.174, zeta: 0.1226}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 150
    converged: false
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.00031
      open_loop: {f_hz: 1.794, zeta: 0.1241}
      closed_loop: {f_hz: 1.794, zeta: 0.1241}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.027555919039136734, D: -0.003457976960304935}
    cost: 0.6864774215859516
    open_loop_cost: 1.0
    reduction_pct: 31.35
    iterations: 79
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.000006
      open_loop: {f_hz: 2.15, zeta: 0.0981}
      closed_loop: {f_hz: 2.15, zeta: 0.0981}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.026106561692534898, D: -0.0035136366393257014}
    cost: 0.7441915213474222
    open_loop_cost: 1.0
    reduction_pct: 25.58
    iterations: 117
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.000343
      open_loop: {f_hz: 1.779, zeta: 0.1186}
      closed_loop: {f_hz: 1.779, zeta: 0.1186}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 101
    converged: true
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000047
      open_loop: {f_hz: 1.576, zeta: 0.0996}
      closed_loop: {f_hz: 1.576, zeta: 0.0996}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 82
    converged: true
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000164
      open_loop: {f_hz: 1.299, zeta: 0.072}
      closed_loop: {f_hz: 1.299, zeta: 0.072}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.03427062992301926, D: -0.0036986646850476258}
    cost: 0.6517630229644431
    open_loop_cost: 1.0
    reduction_pct: 34.82
    iterations: 78
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.569636
      open_loop: {f_hz: 1.565, zeta: 0.0947}
      closed_loop: {f_hz: 1.565, zeta: 0.0947}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.016236151312004937, D: -0.0002188629116686127}
    cost: 0.986199758523455
    open_loop_cost: 1.0
    reduction_pct: 1.38
    iterations: 61
    converged: true
    stability:
      lever: 1.0
      stable: true
      flagged: false
      max_abs_z: 1.000181
      open_loop: {f_hz: 1.297, zeta: 0.0702}
      closed_loop: {f_hz: 1.297, zeta: 0.0702}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 91
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000836
      open_loop: {f_hz: 11.051, zeta: -0.006}
      closed_loop: {f_hz: 11.051, zeta: -0.006}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_0kg
    direction: lower
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0070226661996647295, D: 5.137892562738078e-05}
    cost: 0.8330946896312612
    open_loop_cost: 1.0
    reduction_pct: 16.69
    iterations: 150
    converged: false
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000154
      open_loop: {f_hz: 2.321, zeta: 0.2239}
      closed_loop: {f_hz: 9.363, zeta: 0.2917}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.14088437762325043, D: -0.000626097507625722}
    cost: 0.6800578043894203
    open_loop_cost: 1.0
    reduction_pct: 31.99
    iterations: 111
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000103
      open_loop: {f_hz: 8.947, zeta: 0.1901}
      closed_loop: {f_hz: 8.947, zeta: 0.1901}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.12178919597022222, D: 0.001435109570798193}
    cost: 0.7847211576813146
    open_loop_cost: 1.0
    reduction_pct: 21.53
    iterations: 104
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000191
      open_loop: {f_hz: 11.292, zeta: 0.2375}
      closed_loop: {f_hz: 11.292, zeta: 0.2375}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0207865703014881, D: -0.0001990356114486529}
    cost: 0.6284081899793155
    open_loop_cost: 1.0
    reduction_pct: 37.16
    iterations: 150
    converged: false
    note: 'the best gains were flagged by the stability check: iteration 13''s, the best that passes, written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000213
      open_loop: {f_hz: 1.529, zeta: 0.3271}
      closed_loop: {f_hz: 4.229, zeta: 0.3362}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 91
    converged: true
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000408
      open_loop: {f_hz: 1.923, zeta: 0.0492}
      closed_loop: {f_hz: 1.923, zeta: 0.0492}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.15687448189711423, D: 0.003298686102544916}
    cost: 0.4110343812831624
    open_loop_cost: 1.0
    reduction_pct: 58.9
    iterations: 60
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000369
      open_loop: {f_hz: 6.236, zeta: 0.0389}
      closed_loop: {f_hz: 6.236, zeta: 0.0389}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.06787334380570131, D: -0.0030721443398522884}
    cost: 0.7199096212302188
    open_loop_cost: 1.0
    reduction_pct: 28.01
    iterations: 93
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.00038
      open_loop: {f_hz: 1.939, zeta: 0.0255}
      closed_loop: {f_hz: 1.939, zeta: 0.0255}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 119
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000069
      open_loop: {f_hz: 3.721, zeta: 0.1773}
      closed_loop: {f_hz: 3.721, zeta: 0.1773}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.00410052801399438, D: 0.00020840926128502902}
    cost: 0.7733102027770947
    open_loop_cost: 1.0
    reduction_pct: 22.67
    iterations: 107
    converged: true
    note: 'the best gains were flagged by the stability check: iteration 99''s, the best that passes, written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 4.427, zeta: 0.2991}
      closed_loop: {f_hz: 4.273, zeta: 0.2948}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.1986358589237902, D: -0.00042642167966722746}
    cost: 0.38584060281713406
    open_loop_cost: 1.0
    reduction_pct: 61.42
    iterations: 83
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.000073
      open_loop: {f_hz: 3.751, zeta: 0.1723}
      closed_loop: {f_hz: 3.751, zeta: 0.1723}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.07270198792650505, D: -0.00156256724911648}
    cost: 0.784737353993717
    open_loop_cost: 1.0
    reduction_pct: 21.53
    iterations: 66
    converged: true
    stability:
      lever: -1.0
      stable: true
      flagged: false
      max_abs_z: 1.00003
      open_loop: {f_hz: 4.394, zeta: 0.2799}
      closed_loop: {f_hz: 4.394, zeta: 0.2799}
    flagged: false
    tuned: true
