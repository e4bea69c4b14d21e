# Gain schedule of the simulated crane (seed 4.16), in the format the tuner writes.
# Feedback: workport pressure difference p_WR - p_WL in MPa; gains in normalised current per MPa
# (P*, I* per MPa s) and per MPa/s (D*). Raise table for i_n >= 0, lower table for i_n < 0.
# Values: a coarse grid search on the simulated crane (hydrodamp_controller.grid_search), the
# tuner issue replaces them.
machine: atlas_125_class_crane
feedback: pressure
hp_cutoff_hz: 1.0
sections:
  main_boom:
    axes: {load_kg: [0, 1000]}
    raise: {P: [-0.03, -0.03], I: 0.0, D: [0.0, 0.0]}
    lower: {P: [-0.03, -0.03], I: 0.0, D: [0.0, 0.0]}
  outer_boom:
    axes: {load_kg: [0, 1000]}
    raise: {P: [-0.03, -0.03], I: 0.0, D: [0.0, 0.0]}
    lower: {P: [-0.03, -0.03], I: 0.0, D: [0.0, 0.0]}
