# The crane suite on the real machine: the CAN bridge in place of the simulator, as
# `hydrodamp launch --suite suite_crane_can` starts it. The controller starts in open loop, as a
# commissioning engineer would (set `mode` to damping live, or here, once the topics look right).
# Another bus: -p can_bridge.interface:=pcan -p can_bridge.channel:=PCAN_USBBUS1; a recorded drive
# instead of the bus: -p can_bridge.replay_log:=FILE.blf (tested with the shipped log).
nodes:
  - name: can_bridge
    module: hydrodamp_can_bridge.can_bridge_node
    params: {machine: crane, mapping: can_mapping_crane, interface: socketcan, channel: can0, realtime_priority: 50}
  - name: estimator
    module: hydrodamp_estimator.estimator_node
    params: {machine: crane}
  - name: controller
    module: hydrodamp_controller.controller_node
    params: {machine: crane, schedule: gain_schedule_crane, mode: open_loop, realtime_priority: 50}
  - name: recorder
    module: hydrodamp_bags.recorder_node
    params: {}
