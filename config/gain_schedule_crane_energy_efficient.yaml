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
      - - [-0.004513030605425187, -0.003723331838920667]
        - [-0.06963084847314996, -0.044580446116898056]
      - - [-0.0015536776799239163, -0.001715603361992203]
        - [-0.027555919039136734, -0.015696760102322647]
      - - [-0.0017575751296268509, -0.0014864207046497505]
        - [-0.03427062992301926, -0.012710240839671873]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [6.258860425496549e-05, 4.7616125785308106e-05]
        - [-0.0025860514571440078, -0.002159857866731371]
      - - [4.579301137343167e-05, 0.0004273493645572068]
        - [-0.003457976960304935, 0.0009257096414076323]
      - - [6.958540034025039e-05, 0.00010593588844042147]
        - [-0.0036986646850476258, -0.00023341275674041754]
    lower:
      P:
      - - [0.0, -0.0070226661996647295]
        - [-0.14088437762325043, -0.12178919597022222]
      - - [-0.012701911743464472, -0.00459082783893495]
        - [-0.15687448189711423, -0.06787334380570131]
      - - [0.0, 0.0]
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
      - - [-0.0001276145285029748, 1.7677951516219078e-05]
        - [0.003298686102544916, -0.0030721443398522884]
      - - [0.0, 0.0]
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
    gains: {P: -0.004513030605425187, D: 6.258860425496549e-05}
    cost: 0.3154797849109655
    open_loop_cost: 1.0
    reduction_pct: 68.45
    iterations: 97
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.315 against 0.912'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.679, zeta: 0.0997}
      closed_loop: {f_hz: 2.823, zeta: 0.1876}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.003723331838920667, D: 4.7616125785308106e-05}
    cost: 0.38471843541407263
    open_loop_cost: 1.0
    reduction_pct: 61.53
    iterations: 96
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.385 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000113
      open_loop: {f_hz: 2.547, zeta: 0.1269}
      closed_loop: {f_hz: 2.677, zeta: 0.2074}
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
    gains: {P: -0.0015536776799239163, D: 4.579301137343167e-05}
    cost: 0.5167111679128485
    open_loop_cost: 1.0
    reduction_pct: 48.33
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.517 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000002
      open_loop: {f_hz: 2.174, zeta: 0.1226}
      closed_loop: {f_hz: 8.138, zeta: 0.1377}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.001715603361992203, D: 0.0004273493645572068}
    cost: 0.9740942886819053
    open_loop_cost: 1.0
    reduction_pct: 2.59
    iterations: 137
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.974 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.00031
      open_loop: {f_hz: 1.794, zeta: 0.1241}
      closed_loop: {f_hz: 2.749, zeta: 0.1346}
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
    gains: {P: -0.015696760102322647, D: 0.0009257096414076323}
    cost: 0.5124670080769382
    open_loop_cost: 1.0
    reduction_pct: 48.75
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.512 against 0.744'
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
    gains: {P: -0.0017575751296268509, D: 6.958540034025039e-05}
    cost: 0.34954091136139753
    open_loop_cost: 1.0
    reduction_pct: 65.05
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.350 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000047
      open_loop: {f_hz: 1.576, zeta: 0.0996}
      closed_loop: {f_hz: 4.943, zeta: 0.1876}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0014864207046497505, D: 0.00010593588844042147}
    cost: 0.7080001681949732
    open_loop_cost: 1.0
    reduction_pct: 29.2
    iterations: 124
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.708 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000164
      open_loop: {f_hz: 1.299, zeta: 0.072}
      closed_loop: {f_hz: 1.324, zeta: 0.1935}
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
    gains: {P: -0.012710240839671873, D: -0.00023341275674041754}
    cost: 0.9813971185560509
    open_loop_cost: 1.0
    reduction_pct: 1.86
    iterations: 45
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.981 against 0.986'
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
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.456 against 0.592; every good candidate was flagged by the
      stability check: zero gains written'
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
    gains: {P: -0.012701911743464472, D: -0.0001276145285029748}
    cost: 0.5868009205902704
    open_loop_cost: 1.0
    reduction_pct: 41.32
    iterations: 150
    converged: false
    note: 'the best gains were flagged by the stability check: iteration 86''s, the best that passes, written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000223
      open_loop: {f_hz: 1.529, zeta: 0.3271}
      closed_loop: {f_hz: 4.347, zeta: 0.3575}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.00459082783893495, D: 1.7677951516219078e-05}
    cost: 0.7365503580159891
    open_loop_cost: 1.0
    reduction_pct: 26.34
    iterations: 97
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.737 against 1.000'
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
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.710 against 0.717; every good candidate was flagged by the
      stability check: zero gains written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 4.427, zeta: 0.2991}
      closed_loop: {f_hz: 4.427, zeta: 0.2991}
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
