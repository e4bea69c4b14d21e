# The crane of crane.yaml with energy-efficient counterbalance settings (seed 7.4, configurations 3-4;
# Ritelli and Vacca 2013): a higher pilot ratio opens the valves at a lower pilot pressure, so lowering
# needs far less pump pressure, but the valves no longer damp the boom (the controller has to).
extends: crane.yaml
name: atlas_125_class_crane_energy_efficient
sections:
  - name: main_boom
    counterbalance: {pilot_ratio: 10}
  - name: outer_boom
    counterbalance: {pilot_ratio: 10}
