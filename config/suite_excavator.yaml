# The excavator suite (config/excavator.yaml: one boom section, no counterbalance valves) as
# `hydrodamp launch --suite suite_excavator` starts it: the simulator, the estimator, the controller
# with the excavator's tuned schedule (its stops above all) and the recorder. On the machine, put the
# CAN bridge in the plant's place as suite_crane_can does for the crane.
nodes:
  - name: plant
    module: hydrodamp_plant.plant_node
    params: {machine: excavator, realtime_priority: 50}
  - name: estimator
    module: hydrodamp_estimator.estimator_node
    params: {machine: excavator}
  - name: controller
    module: hydrodamp_controller.controller_node
    params: {machine: excavator, schedule: gain_schedule_excavator, mode: damping, realtime_priority: 50}
  - name: recorder
    module: hydrodamp_bags.recorder_node
    params: {}
