# The wheel loader suite (seed case study 2) as `hydrodamp launch --suite suite_wheel_loader` starts it:
# the same nodes as the crane's, the loader's description, its estimator (load mass from p_WR and
# beta_rel, seed 9.2) and its tuned active ride control schedule (pressure feedback from p_WR with
# the boom angle compensator, Fig. 80). The machine drives at the description's speed on its road.
nodes:
  - name: plant
    module: hydrodamp_plant.plant_node
    params: {machine: wheel_loader, realtime_priority: 50}
  - name: estimator
    module: hydrodamp_estimator.loader_estimator_node
    params: {machine: wheel_loader}
  - name: controller
    module: hydrodamp_controller.controller_node
    params: {machine: wheel_loader, schedule: gain_schedule_wheel_loader, mode: damping, authority: 0.5, slew_rate: 50.0, realtime_priority: 50}
  - name: recorder
    module: hydrodamp_bags.recorder_node
    params: {}
