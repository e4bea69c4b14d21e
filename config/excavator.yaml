# Simulated boom of a compact excavator (5-6 t class): a machine without counterbalance valves, of
# another class than the crane, for hydrodamp's third case study (the boom's stop). One section: the
# arm and the bucket are held folded and lumped into the boom (their own oil-spring mode, which a
# second damped section would have to take, is left out: with the arm as a section of its own and
# undamped, it rang on after the boom's stop was damped).
#
# Where the numbers come from (manufacturers' data sheets of 5-6 t crawler excavators give the
# cylinder sizes, strokes, pump flow and relief setting; masses and pin positions are chosen to fit
# them, since no data sheet gives the boom's inertia or the pins):
# - hydraulics: a load-sensing variable pump, 110 l/min, cut-off 240 bar, 20 bar margin, 25 bar
#   standby (data sheets of the class: load-sensing systems of 100-120 l/min, 220-250 bar), and
#   post-compensated closed-centre sections with electro-hydraulic pilot (the crane's spool law, seed
#   6.1-6.3, 7.5.1), the main spool 25 Hz / 0.8; the metering edges open at 35 % of the current
#   (overlap) and saturate at 85 %, the boom's supply edge sized for 62 l/min at full stroke (22 mm^2
#   at the margin), its return edge 16 mm^2; port reliefs 260 bar; 0-500 bar workport transducers as
#   on the crane (Table 5), and a boom inclinometer (grade-control kits of the class: 0.1 deg);
# - no counterbalance or load-holding valves: the cylinders connect to the workports through their
#   hoses (about 2.5 m of 1/2" hose per port: 0.3-0.4 l, an equivalent orifice of 40 mm^2), so the
#   workport pressure sensors see the chambers (what makes the stop dampable from them);
# - bulk modulus: 0.7 GPa effective at 0 bar (rising 4 x p), the oil's 1.5 GPa softened by the hoses'
#   expansion (hose makers give a volumetric expansion that brings 1/2" two-wire hose to 0.5-1 GPa);
# - boom cylinder 100/55 mm, 0.72 m stroke (the class's data sheets: 95-105 mm bore);
# - boom 2.9 m with the folded arm and bucket: 3.6 m to the bucket, 1000 kg together (boom about
#   550 kg, arm and bucket 450 kg), rated load 500 kg in the bucket (a 0.2 m^3 bucket of wet soil);
# - angle: boom elevation theta from horizontal, 4-64 deg; the stand pivot 1.3 m above ground.
# All keys carry their unit; the loader converts to SI and rejects anything out of range.

name: compact_excavator_5t_class
gravity_m_s2: 9.81
stand_pivot_m: [0.0, 1.3]

fluid:
  density_kg_m3: 870
  bulk_modulus_p0_pa: 0.7e9
  bulk_modulus_slope: 4.0
  viscosity_pa_s: 0.04
  discharge_coefficient: 0.7
  vapour_pressure_bar: -0.9
  laminar_transition_bar: 0.5

supply:
  kind: load_sensing
  flow_lpm: 110
  relief_pressure_bar: 240
  relief_gain_lpm_per_bar: 5
  volume_l: 1.5
  tank_pressure_bar: 0
  margin_bar: 20
  standby_pressure_bar: 25
  response_time_s: 0.02

load:
  mass_kg: 0
  max_mass_kg: 500

integration:
  step_s: 1.25e-4

sections:
  - name: boom
    link: {length_m: 3.6, mass_kg: 1000, com_m: [1.9, 0.0], inertia_kg_m2: 1100}
    joint: {angle_name: theta, angle_offset_deg: 0, initial_deg: 30}
    cylinder:
      base_m: [0.30, -0.75]
      rod_end_m: [1.30, -0.30]
      bore_mm: 100
      rod_mm: 55
      stroke_m: 0.72
      retracted_length_m: 1.15
      dead_volume_bore_l: 0.05
      dead_volume_rod_l: 0.05
      viscous_friction_n_s_m: 4.0e4
      leakage_lpm_per_bar: 1.0e-6
      end_stop_stiffness_n_m: 1.0e9
      end_stop_damping_n_s_m: 5.0e6
    valve: &valve
      pilot_frequency_rad_s: 300
      pilot_damping: 0.8
      spool_frequency_hz: 25
      spool_damping: 0.8
      supply_to_workport: {max_area_mm2: 22, start: 0.35, end: 0.85, shape: [0.4, 0.6, 0.0, 0.0]}
      workport_to_tank: {max_area_mm2: 16, start: 0.35, end: 0.85, shape: [0.4, 0.6, 0.0, 0.0]}
      workport_leakage_lpm_per_bar: 2.0e-5
      anti_cavitation_area_mm2: 20
      anti_cavitation_cracking_bar: 0.5
      port_relief_pressure_bar: 260
      port_relief_gain_lpm_per_bar: 5
    line_raise: {volume_l: 0.4, area_mm2: 40}
    line_lower: {volume_l: 0.35, area_mm2: 40}


sensors:
  pressure:
    range_min_bar: 0
    range_max_bar: 500
    noise_bar: 0.3
    offset_bar: 0.0
    resolution_bar: 0.12
    time_constant_s: 0.002
  accelerometers:
    - name: bucket
      link: boom
      position_m: [3.5, 0.0]
      range_m_s2: 20
      noise_m_s2: 0.05
      resolution_m_s2: 0.01
  angles:
    noise_deg: 0.05
    resolution_deg: 0.01
