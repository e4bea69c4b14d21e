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
      - - [-0.01446131176766759, -0.00994378934784458]
        - [-0.13289206151842534, -0.13072192262512564]
      - - [-0.0058512385793851145, -0.005396505584613556]
        - [-0.09820762104197174, -0.12002466275033766]
      - - [-0.005093764628370472, -0.0009711272920455826]
        - [-0.12048225056360287, -0.07044364344161334]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [8.31892675050929e-06, -5.0776966180903034e-05]
        - [-0.00019804214329574132, -0.00024612205119156454]
      - - [0.00010281689308936158, 0.0004944090713344822]
        - [0.00031411891356790877, 0.0008144649705986987]
      - - [0.0001414623629743481, 0.0008519628930315796]
        - [0.0016176244281608557, 0.0038409676748006123]
    lower:
      P:
      - - [0.0, -0.019789516059947363]
        - [-0.19781231411754555, -0.1081836065899652]
      - - [-0.039611501230896795, -0.014457600123735632]
        - [-0.18526866487665167, -0.16139117306008527]
      - - [0.0, 0.0]
        - [-0.199924715380734, 0.0]
      I:
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      - - [0.0, 0.0]
        - [0.0, 0.0]
      D:
      - - [0.0, 0.00028329578299594524]
        - [-0.0027505798983681177, 0.0004624385986841503]
      - - [-0.00027405105555638467, 3.054901951935954e-05]
        - [0.0026135582193437313, 0.0020444054837314572]
      - - [0.0, 0.0]
        - [-4.091407973281758e-05, 0.0]
    rest_after_raise:
      P:
      - [0.024862793870817235, -0.016500644260660658]
      - [-0.19810403068234902, 0.0063116068590469785]
      - [0.011652956002393028, -0.19699737435999998]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.0031563028696418873, 0.000233258163029947]
      - [-0.00019162325670660902, -4.903695455664758e-05]
      - [-0.002523149927626554, -0.0016132153403768993]
    rest_after_lower:
      P:
      - [0.0721591426440716, 0.0378532559444449]
      - [-0.03540541312040886, -0.0025236486213585127]
      - [-0.19888126949378557, -0.08952083512451632]
      I:
      - [0.0, 0.0]
      - [0.0, 0.0]
      - [0.0, 0.0]
      D:
      - [-0.0025556869212953583, -0.0033987957607721237]
      - [-0.0018560388984149943, -0.0026431649353817806]
      - [-0.0008071390654380221, 0.0006422695757275171]
rest_watch: {travel_deg: 3.0, creep_deg: 0.2, settle_s: 2.0, withdraw_s: 0.2, one_way: true, hold_deg: 5.0}
tuning:
  plan: tuning_crane_energy_efficient.yaml
  section: outer_boom
  cost:
    kind: weighted
    targets: [accelerometer, angle]
  tuned_gains: [P, D]
  delay_samples: 1
  authority: 0.3
  gain_bounds:
    P: [-0.2, 0.2]
    D: [-0.004, 0.004]
  points:
  - episode: raise_100_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.01446131176766759, D: 8.31892675050929e-06}
    cost: 0.3298063181654437
    open_loop_cost: 1.0
    reduction_pct: 67.02
    iterations: 87
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.330 against 0.402'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.679, zeta: 0.0997}
      closed_loop: {f_hz: 2.759, zeta: 0.1962}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_0kg
    direction: raise
    load_kg: 0.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.00994378934784458, D: -5.0776966180903034e-05}
    cost: 0.3867998825233377
    open_loop_cost: 1.0
    reduction_pct: 61.32
    iterations: 91
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.387 against 0.393'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000113
      open_loop: {f_hz: 2.547, zeta: 0.1269}
      closed_loop: {f_hz: 2.593, zeta: 0.2008}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.13289206151842534, D: -0.00019804214329574132}
    cost: 0.4133582420370409
    open_loop_cost: 1.0
    reduction_pct: 58.66
    iterations: 62
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.0
      open_loop: {f_hz: 2.68, zeta: 0.0927}
      closed_loop: {f_hz: 2.634, zeta: 0.0946}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_0kg
    direction: raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.13072192262512564, D: -0.00024612205119156454}
    cost: 0.39129040548829863
    open_loop_cost: 1.0
    reduction_pct: 60.87
    iterations: 66
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000099
      open_loop: {f_hz: 2.535, zeta: 0.1109}
      closed_loop: {f_hz: 2.462, zeta: 0.1163}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.0058512385793851145, D: 0.00010281689308936158}
    cost: 0.5205990121475499
    open_loop_cost: 1.0
    reduction_pct: 47.94
    iterations: 50
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.521 against 0.726'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000002
      open_loop: {f_hz: 2.174, zeta: 0.1226}
      closed_loop: {f_hz: 8.142, zeta: 0.1395}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_500kg
    direction: raise
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.005396505584613556, D: 0.0004944090713344822}
    cost: 0.4519187354835881
    open_loop_cost: 1.0
    reduction_pct: 54.81
    iterations: 81
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.452 against 0.927'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.00031
      open_loop: {f_hz: 1.794, zeta: 0.1241}
      closed_loop: {f_hz: 9.888, zeta: 0.1723}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.09820762104197174, D: 0.00031411891356790877}
    cost: 0.4086035685008124
    open_loop_cost: 1.0
    reduction_pct: 59.14
    iterations: 62
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000001
      open_loop: {f_hz: 2.155, zeta: 0.1032}
      closed_loop: {f_hz: 2.059, zeta: 0.1082}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_500kg
    direction: raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.12002466275033766, D: 0.0008144649705986987}
    cost: 0.42769480890087314
    open_loop_cost: 1.0
    reduction_pct: 57.23
    iterations: 74
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000329
      open_loop: {f_hz: 1.782, zeta: 0.1154}
      closed_loop: {f_hz: 1.689, zeta: 0.1155}
    flagged: false
    tuned: true
  - episode: raise_100_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.005093764628370472, D: 0.0001414623629743481}
    cost: 0.3851411100919483
    open_loop_cost: 1.0
    reduction_pct: 61.49
    iterations: 91
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.385 against 0.469'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000047
      open_loop: {f_hz: 1.576, zeta: 0.0996}
      closed_loop: {f_hz: 4.878, zeta: 0.2013}
    flagged: false
    tuned: true
  - episode: raise_130_80pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.0009711272920455826, D: 0.0008519628930315796}
    cost: 0.5909097406169015
    open_loop_cost: 1.0
    reduction_pct: 40.91
    iterations: 62
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.591 against 1.000'
    stability:
      lever: 0.8
      stable: true
      flagged: false
      max_abs_z: 1.000164
      open_loop: {f_hz: 1.299, zeta: 0.072}
      closed_loop: {f_hz: 5.726, zeta: 0.118}
    flagged: false
    tuned: true
  - episode: raise_100_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.12048225056360287, D: 0.0016176244281608557}
    cost: 0.2580949570896226
    open_loop_cost: 1.0
    reduction_pct: 74.19
    iterations: 90
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000056
      open_loop: {f_hz: 1.569, zeta: 0.0951}
      closed_loop: {f_hz: 1.504, zeta: 0.0926}
    flagged: false
    tuned: true
  - episode: raise_130_100pct_1000kg
    direction: raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.07044364344161334, D: 0.0038409676748006123}
    cost: 0.5081306835124103
    open_loop_cost: 1.0
    reduction_pct: 49.19
    iterations: 74
    converged: true
    stability:
      lever: 0.869
      stable: true
      flagged: false
      max_abs_z: 1.000179
      open_loop: {f_hz: 1.298, zeta: 0.0697}
      closed_loop: {f_hz: 1.278, zeta: 0.0704}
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
    iterations: 96
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.455 against 0.596; every good candidate was flagged by the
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
    gains: {P: -0.019789516059947363, D: 0.00028329578299594524}
    cost: 0.8334603099400213
    open_loop_cost: 1.0
    reduction_pct: 16.65
    iterations: 66
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.833 against 0.834'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000154
      open_loop: {f_hz: 2.321, zeta: 0.2239}
      closed_loop: {f_hz: 9.043, zeta: 0.2778}
    flagged: false
    tuned: true
  - episode: lower_100_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.19781231411754555, D: -0.0027505798983681177}
    cost: 0.7362308316515155
    open_loop_cost: 1.0
    reduction_pct: 26.38
    iterations: 76
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.00008
      open_loop: {f_hz: 9.031, zeta: 0.1956}
      closed_loop: {f_hz: 8.781, zeta: 0.2049}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_0kg
    direction: lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.1081836065899652, D: 0.0004624385986841503}
    cost: 0.8280682857257072
    open_loop_cost: 1.0
    reduction_pct: 17.19
    iterations: 90
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 4.811949
      open_loop: {f_hz: 2.262, zeta: 0.2112}
      closed_loop: {f_hz: 2.045, zeta: 0.2906}
    flagged: false
    tuned: true
  - episode: lower_100_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 100.0
    gains: {P: -0.039611501230896795, D: -0.00027405105555638467}
    cost: 0.5836434453022683
    open_loop_cost: 1.0
    reduction_pct: 41.64
    iterations: 81
    converged: true
    note: 'the best gains were flagged by the stability check: iteration 54''s, the best that passes, written'
    stability:
      lever: -0.8
      stable: true
      flagged: false
      max_abs_z: 1.000223
      open_loop: {f_hz: 1.529, zeta: 0.3271}
      closed_loop: {f_hz: 4.337, zeta: 0.3637}
    flagged: false
    tuned: true
  - episode: lower_130_80pct_500kg
    direction: lower
    load_kg: 500.0
    current: 0.8
    angle_deg: 130.0
    gains: {P: -0.014457600123735632, D: 3.054901951935954e-05}
    cost: 0.7436106142812001
    open_loop_cost: 1.0
    reduction_pct: 25.64
    iterations: 90
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.744 against 1.000'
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
    gains: {P: -0.18526866487665167, D: 0.0026135582193437313}
    cost: 0.79699253484151
    open_loop_cost: 1.0
    reduction_pct: 20.3
    iterations: 80
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000341
      open_loop: {f_hz: 7.368, zeta: -0.0011}
      closed_loop: {f_hz: 7.71, zeta: 0.0286}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_500kg
    direction: lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.16139117306008527, D: 0.0020444054837314572}
    cost: 0.7147786084582225
    open_loop_cost: 1.0
    reduction_pct: 28.52
    iterations: 62
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000407
      open_loop: {f_hz: 1.935, zeta: 0.0328}
      closed_loop: {f_hz: 1.935, zeta: 0.0328}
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
    iterations: 69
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
    iterations: 83
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.708 against 0.708; every good candidate was flagged by the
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
    gains: {P: -0.199924715380734, D: -4.091407973281758e-05}
    cost: 0.7604390146167146
    open_loop_cost: 1.0
    reduction_pct: 23.96
    iterations: 98
    converged: true
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000076
      open_loop: {f_hz: 3.743, zeta: 0.1712}
      closed_loop: {f_hz: 3.745, zeta: 0.1672}
    flagged: false
    tuned: true
  - episode: lower_130_100pct_1000kg
    direction: lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0, D: 0.0}
    cost: 1.0
    open_loop_cost: 1.0
    reduction_pct: 0.0
    iterations: 68
    converged: true
    note: 'every good candidate was flagged by the stability check: zero gains written'
    stability:
      lever: -0.869
      stable: true
      flagged: false
      max_abs_z: 1.000023
      open_loop: {f_hz: 4.395, zeta: 0.2782}
      closed_loop: {f_hz: 4.395, zeta: 0.2782}
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.024862793870817235, D: -0.0031563028696418873}
    cost: 0.7816156491521522
    open_loop_cost: 1.0
    reduction_pct: 21.84
    iterations: 91
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.132979
      open_loop: {f_hz: 4.616, zeta: 0.047}
      closed_loop: {f_hz: 23.175, zeta: -0.4287}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.8806
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_0kg
    direction: rest_after_raise
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.016500644260660658, D: 0.000233258163029947}
    cost: 0.36106902050191164
    open_loop_cost: 1.0
    reduction_pct: 63.89
    iterations: 101
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.361 against 0.496'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.020066
      open_loop: {f_hz: 4.02, zeta: 0.0432}
      closed_loop: {f_hz: 7.582, zeta: -0.2085}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.3042
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.19810403068234902, D: -0.00019162325670660902}
    cost: 0.5573444941008091
    open_loop_cost: 1.0
    reduction_pct: 44.27
    iterations: 97
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.557 against 0.558'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.145075
      open_loop: {f_hz: 3.202, zeta: 0.0312}
      closed_loop: {f_hz: 20.206, zeta: -0.5335}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.5298
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_500kg
    direction: rest_after_raise
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0063116068590469785, D: -4.903695455664758e-05}
    cost: 0.6765848168192445
    open_loop_cost: 1.0
    reduction_pct: 32.34
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.677 against 1.000'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.026953
      open_loop: {f_hz: 2.823, zeta: 0.0293}
      closed_loop: {f_hz: 2.823, zeta: 0.0293}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.4139
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_100_1000kg
    direction: rest_after_raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.011652956002393028, D: -0.002523149927626554}
    cost: 0.7000590932894765
    open_loop_cost: 1.0
    reduction_pct: 29.99
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.545 against 1.000; the best gains were flagged by the stability
      check: iteration 70''s, the best that passes, written'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.117154
      open_loop: {f_hz: 2.612, zeta: 0.0249}
      closed_loop: {f_hz: 22.096, zeta: -0.399}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6763
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_raise_130_1000kg
    direction: rest_after_raise
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.19699737435999998, D: -0.0016132153403768993}
    cost: 0.4925507208633087
    open_loop_cost: 1.0
    reduction_pct: 50.74
    iterations: 150
    converged: false
    note: 'the fine search (asinh scale) won: J/J_ol 0.440 against 0.489; the best gains were flagged by the stability
      check: iteration 36''s, the best that passes, written'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.170903
      open_loop: {f_hz: 2.309, zeta: 0.0235}
      closed_loop: {f_hz: 23.082, zeta: -0.544}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6288
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: 0.0721591426440716, D: -0.0025556869212953583}
    cost: 0.4357339450341729
    open_loop_cost: 1.0
    reduction_pct: 56.43
    iterations: 138
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.092492
      open_loop: {f_hz: 4.616, zeta: 0.047}
      closed_loop: {f_hz: 22.13, zeta: -0.3181}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.3781
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_0kg
    direction: rest_after_lower
    load_kg: 0.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: 0.0378532559444449, D: -0.0033987957607721237}
    cost: 0.6738593350325099
    open_loop_cost: 1.0
    reduction_pct: 32.61
    iterations: 87
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.135801
      open_loop: {f_hz: 4.02, zeta: 0.0432}
      closed_loop: {f_hz: 23.5, zeta: -0.4312}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.5549
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.03540541312040886, D: -0.0018560388984149943}
    cost: 0.7337010643309895
    open_loop_cost: 1.0
    reduction_pct: 26.63
    iterations: 109
    converged: true
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.11493
      open_loop: {f_hz: 3.202, zeta: 0.0312}
      closed_loop: {f_hz: 21.021, zeta: -0.4118}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6783
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_500kg
    direction: rest_after_lower
    load_kg: 500.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.0025236486213585127, D: -0.0026431649353817806}
    cost: 0.7525421343276412
    open_loop_cost: 1.0
    reduction_pct: 24.75
    iterations: 66
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.753 against 0.765'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.127132
      open_loop: {f_hz: 2.823, zeta: 0.0293}
      closed_loop: {f_hz: 22.431, zeta: -0.4246}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.7095
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_100_1000kg
    direction: rest_after_lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 100.0
    gains: {P: -0.19888126949378557, D: -0.0008071390654380221}
    cost: 0.6193583874883201
    open_loop_cost: 1.0
    reduction_pct: 38.06
    iterations: 98
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.619 against 0.620'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.156349
      open_loop: {f_hz: 2.612, zeta: 0.0249}
      closed_loop: {f_hz: 21.572, zeta: -0.5359}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.6228
      linear_flagged: true
    flagged: false
    tuned: true
  - episode: stop_after_lower_130_1000kg
    direction: rest_after_lower
    load_kg: 1000.0
    current: 1.0
    angle_deg: 130.0
    gains: {P: -0.08952083512451632, D: 0.0006422695757275171}
    cost: 0.6507383448474279
    open_loop_cost: 1.0
    reduction_pct: 34.93
    iterations: 72
    converged: true
    note: 'the fine search (asinh scale) won: J/J_ol 0.651 against 0.676'
    stability:
      lever: 0.0
      stable: true
      flagged: false
      max_abs_z: 1.084137
      open_loop: {f_hz: 2.309, zeta: 0.0235}
      closed_loop: {f_hz: 13.356, zeta: -0.4813}
      check: nonlinear at rest
      quiet_tail: true
      tail_vibration_ratio: 0.5986
      linear_flagged: true
    flagged: false
    tuned: true
