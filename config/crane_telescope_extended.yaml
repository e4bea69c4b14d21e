# The crane with its telescopic boom extended (seed 7.4, test condition 3): the outer boom with the
# telescope's stages pushed out, as one longer link with its mass further out. Estimates: two
# 0.9 m stages of ~150 kg each moved out (length 4.5 -> 6.3 m, mass 1100 -> 1250 kg, centre of mass
# 2.4 -> 3.3 m, inertia about it 1860 -> 4300 kg m^2, a slender beam's m L^2 / 12 with the lumped
# hydraulics). Everything else is crane.yaml.
extends: crane.yaml
name: atlas_125_class_crane_telescope_extended
sections:
  - name: outer_boom
    link: {length_m: 6.3, mass_kg: 1250, com_m: [3.3, 0.0], inertia_kg_m2: 4300}
sensors:
  accelerometers:
    - name: outer_boom_tip
      link: outer_boom
      position_m: [6.1, 0.0]
      range_m_s2: 20
      noise_m_s2: 0.05
      resolution_m_s2: 0.01
