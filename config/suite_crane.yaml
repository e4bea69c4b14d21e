# The crane suite as `hydrodamp launch` starts it: one process per node, in this order.
# params are ROS parameters (-p name:=value); a node may be switched off with `enabled: false` or
# from the command line (`--without recorder`). realtime_priority: the machine (plant or CAN bridge)
# and the control loop run at SCHED_FIFO 50, the estimator and the recorder with the normal scheduler
# (docs/architecture.md); 0 turns it off.
nodes:
  - name: plant
    module: hydrodamp_plant.plant_node
    params: {machine: crane, realtime_priority: 50}
  - name: estimator
    module: hydrodamp_estimator.estimator_node
    params: {machine: crane}
  - name: controller
    module: hydrodamp_controller.controller_node
    params: {machine: crane, schedule: gain_schedule_crane, mode: damping, realtime_priority: 50}
  - name: recorder
    module: hydrodamp_bags.recorder_node
    params: {}
