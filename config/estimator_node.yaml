# Estimator node parameters: ros2 run hydrodamp_estimator estimator_node --ros-args --params-file config/estimator_node.yaml
hydrodamp_estimator:
  ros__parameters:
    machine: crane
    sensors: workport
    sample_rate_hz: 500.0
    command_source: valve
    command_timeout_s: 0.1
    stale_timeout_s: 0.05
    filter_cutoff_hz: 12.0
