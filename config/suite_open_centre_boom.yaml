# The second plant's suite (docs/second_plant.md) as `hydrodamp launch --suite suite_open_centre_boom`
# starts it: the boom the suite has no model of (hydrodamp_second_plant.boom_node) in the plant's
# place, the estimator and the controller on its data-sheet description with the schedule tuned on
# that description, and the recorder. The rehearsal machine of docs/commissioning.md: start with the
# controller on your own description (-p controller.machine:=... -p estimator.machine:=...).
nodes:
  - name: plant
    module: hydrodamp_second_plant.boom_node
    params: {realtime_priority: 50}
  - name: estimator
    module: hydrodamp_estimator.estimator_node
    params: {machine: open_centre_boom}
  - name: controller
    module: hydrodamp_controller.controller_node
    params: {machine: open_centre_boom, schedule: gain_schedule_open_centre_boom, mode: damping, realtime_priority: 50}
  - name: recorder
    module: hydrodamp_bags.recorder_node
    params: {}
