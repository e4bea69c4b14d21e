# The second plant's boom as a commissioning engineer first guesses it, before any test: the data
# sheet's catalogue values where the machine's own are not known, 20-50 % off the real boom
# (hydrodamp_second_plant.open_centre_boom) in what data sheets give loosely. The starting point of
# the commissioning path (docs/commissioning.md), which must not need it to be right. Against the
# plant (and config/open_centre_boom.yaml, the description with its true data-sheet values):
# - bulk modulus 1.2 GPa (a catalogue value; the plant's oil, hoses and air lump to about 0.8 GPa): +50 %;
# - line volumes 0.2 l per port (the plant: 0.06 l workport + 0.25 l hose): -35 %;
# - spool 25 Hz, damping 0.7 (a catalogue spool; the plant: 18 Hz, 0.75): +39 %;
# - supply edge 18 mm^2 from 0.22, tank edge 45 mm^2 from 0.24 (catalogue spool of the size; the
#   plant's edges that move the load: 24 mm^2 from 0.27, 34 mm^2 from 0.31): -25 % / +32 % in area,
#   overlaps -19 % / -23 %;
# - viscous friction 2.0e4 N s/m (the plant: Karnopp, 25 kN s/m viscous and 1.8-3.2 kN Coulomb and
#   breakaway, which a viscous law folds in at about 5e4 around the stop's speeds): -60 % of that;
# - the boom 800 kg with its arm and bucket, centre 2.0 m (the plant: 1000 kg, 2.35 m): -20 % / -15 %.
extends: open_centre_boom.yaml
name: open_centre_boom_first_guess
fluid:
  bulk_modulus_p0_pa: 1.2e9
sections:
  - name: boom
    link: {length_m: 3.4, mass_kg: 800, com_m: [2.0, 0.0], inertia_kg_m2: 1000}
    cylinder:
      viscous_friction_n_s_m: 2.0e4
    valve:
      spool_frequency_hz: 25
      spool_damping: 0.7
      supply_to_workport: {max_area_mm2: 18, start: 0.22, end: 0.92, shape: [0.3, 0.7, 0.0, 0.0]}
      workport_to_tank: {max_area_mm2: 45, start: 0.24, end: 0.90, shape: [0.3, 0.7, 0.0, 0.0]}
    line_raise: {volume_l: 0.2, area_mm2: 50}
    line_lower: {volume_l: 0.2, area_mm2: 50}
