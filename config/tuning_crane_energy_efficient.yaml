# Tuning plan for configuration 4 of seed 7.4 (Fig. 54): the crane with energy-efficient
# counterbalance settings (crane_energy_efficient.yaml, pilot ratio 10), damped by gains tuned for
# that setting. Everything else (points, episodes, cost, bounds) is the commercial crane's plan.
# Run (about 7 minutes on 2 cores):
#     tuner offline tuning_crane_energy_efficient --out out/tuning_ee --write config/gain_schedule_crane_energy_efficient.yaml
extends: tuning_crane.yaml
description: >-
  The plan of tuning_crane.yaml on the energy-efficient counterbalance setting (seed 7.4,
  configuration 4): the valves no longer damp the boom, the controller has to.
machine: crane_energy_efficient
