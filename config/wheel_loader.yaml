# Simulated 12 t class wheel loader (CNH 621F scale: 4.5 t rated load), seed case study 2 (ch. 8-10).
#
# Where the numbers come from (the seed gives the structure, Fig. 12, 68, 73-79, not the numbers):
# - tractor: 9.4 t of the 14 t machine without boom and bucket, wheelbase 3.0 m with the centre of
#   gravity 1.0 m ahead of the rear axle (the counterweight keeps the rear axle loaded with the
#   rated load out front), pitch inertia of a 5 m x 2 m body; tyres 20.5R25 class, 1.0 MN/m and
#   8 kN s/m each, two per axle: heave about 2.5 Hz, as loaders without suspension ride;
# - boom: 2.9 m pivot to bucket pin, 1.3 t; bucket 1.1 t with the load's centre 3.1 m out;
#   two 120/65 mm lift cylinders: 57 bar at the carry angle (70 deg) with half load, 85 bar full;
# - valve: load-sensing pump, post-compensated section (seed 8.1, 9.2.2: flow about linear in the
#   current), 20 bar margin, 200 l/min at full spool, spool 20 Hz / 0.8 (the nominal valve of 10.3.2:
#   the seed's "valve bandwidth significantly higher than the undesired dynamics"; with 8 Hz the
#   boom's own hydraulic mode, 8.5 Hz, goes unstable at any pressure-feedback gain that does something);
# - ride control (Fig. 68): 4 l accumulator precharged to 40 bar (two thirds of the carry pressure),
#   Delta p_PRC,2 50 bar (so Delta p_PRC,3 80 bar), A4/A3 1.1; tau_PRC and Delta p_PRC,4 are the
#   seed's two undetermined parameters: the values here are the optimum of the passive ride's grid
#   (bench/wheel_loader_ride.py, seed 9.2.1) - on this road the grid is flat within 0.5 %: with both
#   pilots on the accumulator (8.3-8.4) the spool stays in 9A, the accumulator's pressure swings a
#   few bar only;
# - road: ISO 8608 class C ("average"; D gives 5 m/s^2 RMS in the cab, beyond a drivable 35 km/h),
#   generated with seed 1; 35 km/h (seed 10.3);
# - sensors: p_WR / p_WL as the crane's 0-500 bar transducers, +/-3 g MEMS accelerometers in the cab
#   and on the bucket (Table 7), beta_rel from the string potentiometer.
kind: wheel_loader
name: cnh_621f_class_wheel_loader
gravity_m_s2: 9.81

fluid:
  density_kg_m3: 870
  bulk_modulus_p0_pa: 1.45e9
  bulk_modulus_slope: 10.0
  viscosity_pa_s: 0.04
  discharge_coefficient: 0.7
  vapour_pressure_bar: -0.9
  laminar_transition_bar: 0.5

tractor:
  mass_kg: 9400
  pitch_inertia_kg_m2: 24000
  front_axle_m: [2.0, -0.6]
  rear_axle_m: [-1.0, -0.6]
  boom_pivot_m: [1.5, 1.2]

tyres:
  front: {stiffness_n_m: 2.0e6, damping_n_s_m: 1.6e4}
  rear: {stiffness_n_m: 2.0e6, damping_n_s_m: 1.6e4}

boom:
  name: boom
  angle_name: beta_rel
  initial_deg: 70
  link: {length_m: 2.9, mass_kg: 1300, com_m: [1.4, 0.1], inertia_kg_m2: 900}
  cylinder:
    count: 2
    base_m: [0.7, -2.0]
    rod_end_m: [1.0, -0.25]
    bore_mm: 120
    rod_mm: 65
    stroke_m: 1.15
    retracted_length_m: 1.15
    dead_volume_bore_l: 2.0
    dead_volume_rod_l: 1.5
    viscous_friction_n_s_m: 5.0e4
    leakage_lpm_per_bar: 0.0
    end_stop_stiffness_n_m: 1.0e9
    end_stop_damping_n_s_m: 5.0e6
  valve:
    spool_frequency_hz: 20
    spool_damping: 0.8
    supply_to_workport: {max_area_mm2: 70, start: 0.05, end: 1.0, shape: [1.0, 0.0, 0.0, 0.0]}
    workport_to_tank: {max_area_mm2: 90, start: 0.05, end: 1.0, shape: [1.0, 0.0, 0.0, 0.0]}
    margin_bar: 20
    max_pressure_bar: 250
    standby_pressure_bar: 25
    anti_cavitation_area_mm2: 50
    anti_cavitation_cracking_bar: 0.5

bucket: {mass_kg: 1100, position_m: [3.1, -0.4], inertia_kg_m2: 600}

load:
  mass_kg: 2250
  max_mass_kg: 4500

ride_control:
  installed: true
  enabled: false
  accumulator_volume_l: 4.0
  precharge_bar: 40
  polytropic_exponent: 1.4
  dp2_bar: 50
  dp4_bar: 90
  area_ratio: 1.1
  time_constant_s: 0.02
  area_raise_accumulator_mm2: 30
  area_rod_tank_mm2: 60
  area_check_mm2: 20
  area_dump_mm2: 20
  relief_pressure_bar: 250
  relief_gain_lpm_per_bar: 5

drive:
  speed_kmh: 35
  road: {iso_class: C, length_m: 400, seed: 1}

sensors:
  pressure:
    range_min_bar: 0
    range_max_bar: 500
    noise_bar: 0.3
    offset_bar: 0.0
    resolution_bar: 0.12
    time_constant_s: 0.002
  accelerometers:
    - {name: cab, body: tractor, position_m: [0.3, 1.6], range_m_s2: 29.4, noise_m_s2: 0.05, resolution_m_s2: 0.01}
    - {name: bucket, body: boom, position_m: [3.1, -0.4], range_m_s2: 29.4, noise_m_s2: 0.05, resolution_m_s2: 0.01}
  boom_angle: {noise_deg: 0.05}

integration:
  step_s: 5.0e-5
