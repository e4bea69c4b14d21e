# The crane suite as `hydrodamp launch` starts it: one process per node, in this order.
# params are ROS parameters (-p name:=value); a node may be switched off with `enabled: false` or
# from the command line (`--without recorder`).
nodes:
  - name: plant
    module: hydrodamp_plant.plant_node
    params: {machine: crane}
  - name: estimator
    module: hydrodamp_estimator.estimator_node
    params: {machine: crane}
  - name: controller
    module: hydrodamp_controller.controller_node
    params: {machine: crane, schedule: gain_schedule_crane, mode: damping}
  - name: recorder
    module: hydrodamp_bringup.recorder_node
    params: {}
