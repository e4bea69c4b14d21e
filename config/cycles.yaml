# Operator command profiles (normalised lever C_n per section, step-and-hold between breakpoints).
# Times in s; each section's list is [[t, C_n], ...], held until the next breakpoint.
# Initial angles are published joint angles (psi for the outer boom, theta for the main boom).

seed_7_1:
  description: >-
    Seed 7.1 / Fig. 50-51 validation cycle on the outer boom, no load, at full lever: lower from
    psi = 90 deg to the end stop psi_min, sudden stop there, raise back to about 90 deg, sudden stop.
    Breakpoints chosen on this model: the end stop is reached at 2.55 s, psi = 89 deg at 7.12 s.
  duration_s: 12.0
  load_kg: 0
  initial_deg: {main_boom: 45, outer_boom: 90}
  commands:
    outer_boom: [[0.0, 0.0], [1.0, -1.0], [2.6, 0.0], [5.0, 1.0], [7.15, 0.0]]
  stops_s: [2.6, 7.15]

seed_7_3_raise_step:
  description: >-
    Seed 7.3 / Fig. 53 (and 7.4 test condition 1): outer-boom raise step C_n 0 -> 100 % from psi_min.
  duration_s: 6.0
  load_kg: 0
  initial_deg: {main_boom: 45, outer_boom: 57}
  commands:
    outer_boom: [[0.0, 0.0], [0.5, 1.0], [2.5, 0.0]]
  stops_s: [2.5]

seed_7_5_cycle_1:
  description: >-
    Seed 7.5 test cycle 1 / Fig. 58: main boom at full speed with the outer boom cylinder completely
    retracted (psi_min): raise, stop after raise, lower, stop after lowering.
  duration_s: 14.0
  load_kg: 0
  initial_deg: {main_boom: 20, outer_boom: 57}
  commands:
    main_boom: [[0.0, 0.0], [1.0, 1.0], [5.0, 0.0], [8.0, -1.0], [10.5, 0.0]]
  stops_s: [5.0, 10.5]

seed_7_5_cycle_2:
  description: >-
    Seed 7.5 test cycle 2 / Fig. 59: main boom at 75 % speed with the outer boom extended in line
    (psi_max), the larger inertia. A lever of 0.78 gives 73 % of the full raise speed and 79 % of
    the full lowering speed on this model (the open-centre valve meters steeply between 0.70 and 0.80).
  duration_s: 15.0
  load_kg: 0
  initial_deg: {main_boom: 20, outer_boom: 159}
  commands:
    main_boom: [[0.0, 0.0], [1.0, 0.78], [6.0, 0.0], [9.0, -0.78], [11.8, 0.0]]
  stops_s: [6.0, 11.8]

seed_7_4_stop_after_raise:
  description: >-
    Seed 7.4 test condition 2: sudden stop after an outer-boom raise at full lever (C_n 100 % -> 0),
    telescope retracted, no load, from psi_0 = 105 deg.
  duration_s: 6.0
  load_kg: 0
  initial_deg: {main_boom: 45, outer_boom: 105}
  commands:
    outer_boom: [[0.0, 0.0], [0.5, 1.0], [2.0, 0.0]]
  stops_s: [2.0]

seed_7_4_raise_telescope_extended:
  description: >-
    Seed 7.4 test condition 3: outer-boom raise step C_n 0 -> 100 % with the telescopic boom extended
    (machine crane_telescope_extended), no load, from psi_0 = 105 deg.
  duration_s: 6.0
  load_kg: 0
  initial_deg: {main_boom: 45, outer_boom: 105}
  commands:
    outer_boom: [[0.0, 0.0], [0.5, 1.0], [2.0, 0.0]]
  stops_s: [2.0]

seed_7_4_fig56_cycle:
  description: >-
    Seed 7.4 / Fig. 56 working cycle on the outer boom with the rated load (1000 kg): hold, raise at
    full lever from psi = 100 deg (to about 121 deg), hold, lower at full lever back to about
    100 deg (step II of Fig. 56, the lowering of Fig. 57), hold. For bench/crane_configurations.py
    (the four counterbalance / control configurations of Fig. 54).
  duration_s: 7.3
  load_kg: 1000
  initial_deg: {main_boom: 45, outer_boom: 100}
  commands:
    outer_boom: [[0.0, 0.0], [0.5, 1.0], [2.5, 0.0], [4.0, -1.0], [5.3, 0.0]]
  stops_s: [2.5, 5.3]

seed_7_4_main_boom_cycle:
  description: >-
    The same raise, hold, lower, hold on the main boom with the rated load (1000 kg), outer boom at
    100 deg: from theta = 20 deg at full lever to about 27 deg and back. The main boom carries the
    whole crane, so its lowering is the larger share of a cycle; bench/crane_configurations.py --cycle
    seed_7_4_main_boom_cycle (the shipped schedules damp the outer boom only: configurations 2 and 4
    run open loop here, the saving bound is what matters).
  duration_s: 8.0
  load_kg: 1000
  initial_deg: {main_boom: 20, outer_boom: 100}
  commands:
    main_boom: [[0.0, 0.0], [0.5, 1.0], [2.5, 0.0], [4.0, -1.0], [5.4, 0.0]]
  stops_s: [2.5, 5.4]

wheel_loader_drive:
  description: >-
    Seed 10.3: the wheel loader drives on the machine description's road (drive.speed_kmh, drive.road)
    with the boom at the carry angle beta_rel = 70 deg and the lever at zero, 20 s.
  duration_s: 20.0
  load_kg: 2250
  initial_deg: {boom: 70}
  commands:
    boom: [[0.0, 0.0]]

excavator_stop_after_lower:
  description: >-
    The excavator's stop (config/excavator.yaml): the boom lowered at full lever for a second with
    the rated 500 kg in the bucket from theta = 45 deg, then the lever released: the boom rings on
    its oil springs at about 4-5 Hz.
  duration_s: 5.0
  load_kg: 500
  initial_deg: {boom: 45}
  commands:
    boom: [[0.0, 0.0], [0.5, -1.0], [1.5, 0.0]]
  stops_s: [1.5]

excavator_stop_after_raise:
  description: >-
    The excavator's boom raised at full lever for a second from theta = 25 deg, empty bucket, then
    released.
  duration_s: 5.0
  load_kg: 0
  initial_deg: {boom: 25}
  commands:
    boom: [[0.0, 0.0], [0.5, 1.0], [1.5, 0.0]]
  stops_s: [1.5]

excavator_calibration:
  description: >-
    An open-loop recording session for calibrating the excavator's description (hydrodamp
    calibrate): lever steps up and down at 60, 100 and 75 % from theta = 30 deg, each a second or
    less, each followed by a stop of 1.2 s - the metered range, the saturated valve and the stops'
    ringing, with the boom ending near where it started. The load is whatever the bucket holds.
  duration_s: 13.0
  initial_deg: {boom: 30}
  commands:
    boom: [[0.0, 0.0], [0.5, 0.6], [1.5, 0.0], [2.7, -0.6], [3.7, 0.0], [4.9, 1.0], [5.7, 0.0],
           [6.9, -1.0], [7.7, 0.0], [8.9, 0.75], [9.7, 0.0], [10.9, -0.75], [11.7, 0.0]]
  stops_s: [1.5, 3.7, 5.7, 7.7, 9.7, 11.7]

open_centre_boom_calibration:
  description: >-
    An open-loop recording session of the second plant's boom (config/open_centre_boom.yaml) for
    hydrodamp calibrate: lever steps up and down at 45 % (just past the overlaps, in the notches),
    100 % and 65 % from theta = 35 deg, each under a second, each followed by a stop of 1.4 s - the
    metered range, the saturated valve and the stops' ringing, the boom ending near where it started.
  duration_s: 14.0
  initial_deg: {boom: 35}
  commands:
    boom: [[0.0, 0.0], [0.5, 0.45], [1.5, 0.0], [2.9, -0.45], [3.9, 0.0], [5.3, 1.0], [6.0, 0.0],
           [7.4, -1.0], [8.1, 0.0], [9.5, 0.65], [10.3, 0.0], [11.7, -0.65], [12.5, 0.0]]
  stops_s: [1.5, 3.9, 6.0, 8.1, 10.3, 12.5]

open_centre_boom_stop_after_lower:
  description: >-
    The second plant's stop (tuning_open_centre_boom's stop_after_lower_35): the boom lowered at full
    lever for a second from theta = 35 deg with 400 kg at the tip, then released: it rings on its oil
    springs and its bending at 3-4 Hz.
  duration_s: 5.0
  load_kg: 400
  initial_deg: {boom: 35}
  commands:
    boom: [[0.0, 0.0], [0.5, -1.0], [1.5, 0.0]]
  stops_s: [1.5]
