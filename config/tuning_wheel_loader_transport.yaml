# The wheel loader's load-transport mode (seed 10.2): the plan of tuning_wheel_loader.yaml scored on
# the bucket's vertical acceleration (J_bkt, Eq. 9.3) instead of the cab's. The controller runs it with
#     -p schedule:=gain_schedule_wheel_loader_transport
#     tuner offline tuning_wheel_loader_transport --out out/tuning_wl_transport --write config/gain_schedule_wheel_loader_transport.yaml
extends: tuning_wheel_loader.yaml
description: >-
  Load-transport mode: the wheel loader plan with J_bkt (bucket vertical acceleration, Eq. 9.3).
cost: {kind: integral_abs, target: accelerometer.bucket, t1_s: 1.5}
