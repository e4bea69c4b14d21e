# Plant node parameters: ros2 run hydrodamp_plant plant_node --ros-args --params-file config/plant_node.yaml
# (every parameter is declared by the node with its description and range; these are the defaults)
hydrodamp_plant:
  ros__parameters:
    machine: crane
    rate_hz: 500.0
    clock: wall
    time_scale: 1.0
    operator_passthrough: false
    command_timeout_s: 0.1
    sensor_noise: true
    seed: 0
    load_kg: -1.0
    initial_deg: [.nan]
