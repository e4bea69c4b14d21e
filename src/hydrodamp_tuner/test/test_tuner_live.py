"""The live backend against the plant and controller nodes in their own processes.

A few iterations of one raise point: the tuner resets the simulator, sets the gains through the
controller's parameter service, plays the lever on /hydrodamp/operator/joy and scores the tip
accelerometer. The test checks the cost fell below the open loop's and that the controller node
really holds (and uses, per its diagnostics) the gains the tuner reports.
"""
import csv
import sys

import pytest
import yaml

from conftest import CONFIG, spin_until

PLAN_POINT = "raise_100_0kg"


def live_plan(tmp_path):
    d = yaml.safe_load((CONFIG / "tuning_crane.yaml").read_text())
    d["axes"] = {"load_kg": [0]}
    for name in list(d["episodes"]):
        if name.endswith("130"):
            del d["episodes"][name]
    for e in d["episodes"].values():
        del e["angle_deg"]
        e["profile"]["initial_deg"] = {"main_boom": 45, "outer_boom": 100}
    # start where the offline tuning found the damping (the search itself is the offline tests' job)
    d["gains"]["P"]["start"] = -0.06
    d["gains"]["D"]["start"] = -0.0015
    d["extremum_seeking"].update(alpha=0.05, alpha_min=0.03)
    # the vibration alone: the travel term depends on the graph's latency from run to run, and this
    # test is about the backend (episodes, gains, cost), the plan's trade-off is tuned offline
    d["cost"] = {"kind": "integral_abs", "target": "accelerometer", "highpass_hz": 0.5}
    p = tmp_path / "plan.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def zero_schedule(tmp_path):
    s = tmp_path / "zero.yaml"
    sec = {"axes": {}, "raise": {"P": 0.0}, "lower": {"P": 0.0}}
    s.write_text(yaml.safe_dump({"feedback": "pressure", "hp_cutoff_hz": 1.0,
                                 "sections": {"main_boom": sec, "outer_boom": sec}}))
    return s


def test_live_tuning_lowers_the_cost_and_sets_the_gains(processes, tmp_path, ros_node):
    from diagnostic_msgs.msg import DiagnosticArray
    from rcl_interfaces.srv import GetParameters

    processes.node("hydrodamp_plant.plant_node", "plant", {"initial_deg": "[45.0,100.0]", "load_kg": 0.0})
    ctl = processes.node("hydrodamp_controller.controller_node", "controller",
                         {"schedule": str(zero_schedule(tmp_path)), "recovery_hold_s": 0.1, "recovery_ramp_s": 0.1})
    out = tmp_path / "live"
    tuner = processes.start([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(live_plan(tmp_path)),
                             "--out", str(out), "--points", PLAN_POINT, "--iterations", "4"], "tuner")
    try:
        rc = tuner.wait(200)
    except Exception:
        rc = None
    log = processes.log(tuner)
    assert rc == 0, log + processes.log(ctl)

    rows = list(csv.DictReader((out / f"{PLAN_POINT}.csv").open()))
    assert len(rows) == 5                                         # iteration 0 (open loop) + 4
    costs = [float(r["cost_normalised"]) for r in rows[1:]]
    assert min(costs) < 0.8, log                                 # the tip vibrates less than open loop
    sched = yaml.safe_load((out / "schedule.yaml").read_text())
    rec = next(p for p in sched["tuning"]["points"] if p["episode"] == PLAN_POINT)
    assert rec["tuned"] and rec["cost"] < rec["open_loop_cost"]

    # the controller node holds the gains the tuner reports, and its diagnostics show them in use
    cli = ros_node.create_client(GetParameters, "/hydrodamp_controller/get_parameters")
    assert cli.wait_for_service(timeout_sec=10)
    names = [f"gains.outer_boom.{d}.{g}" for d in ("raise", "lower") for g in ("P", "D")]
    fut = cli.call_async(GetParameters.Request(names=names))
    assert spin_until(ros_node, fut.done, 10)
    got = dict(zip(names, (v.double_value for v in fut.result().values)))
    for d in ("raise", "lower"):
        assert got[f"gains.outer_boom.{d}.P"] == pytest.approx(rec["gains"]["P"], rel=1e-9)
        assert got[f"gains.outer_boom.{d}.D"] == pytest.approx(rec["gains"]["D"], rel=1e-9)
    assert rec["gains"]["P"] != 0.0
    diags = []
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 10)

    def reported():
        for a in diags:
            for s in a.status:
                if s.name == "hydrodamp_controller: outer_boom":
                    vals = {kv.key: kv.value for kv in s.values}
                    if abs(float(vals["P"]) - rec["gains"]["P"]) < 1e-6 * abs(rec["gains"]["P"]):
                        return True
        return False
    assert spin_until(ros_node, reported, 20), "the controller's diagnostics do not show the tuned P*"
