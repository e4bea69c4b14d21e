"""The live backend against the plant and controller nodes in their own processes.

A few iterations of one raise point: the tuner resets the simulator, sets the gains through the
controller's parameter service (the controller in commissioning mode), plays its lever on
/hydrodamp/tuner/joy and scores the tip accelerometer. The tests check fine-tuning from the offline
schedule with confirmation runs, that the controller holds (and uses only while the enable is held)
the gains the tuner reports, that episodes wait for the enable and a release drops one, and the
vibration limit.
"""
import csv
import math
import re
import sys
import time

import numpy as np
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
    """Zero gains everywhere, with the bounds the live gains must keep (the tuning plan's)."""
    s = tmp_path / "zero.yaml"
    sec = {"axes": {}, "raise": {"P": 0.0}, "lower": {"P": 0.0}}
    bounds = {n: [b["lower"], b["upper"]] for n, b in yaml.safe_load((CONFIG / "tuning_crane.yaml").read_text())["gains"].items()}
    s.write_text(yaml.safe_dump({"feedback": "pressure", "hp_cutoff_hz": 1.0,
                                 "sections": {"main_boom": sec, "outer_boom": sec},
                                 "tuning": {"gain_bounds": bounds}}))
    return s


def start_graph(processes, tmp_path):
    processes.node("hydrodamp_plant.plant_node", "plant", {"initial_deg": "[45.0,100.0]", "load_kg": 0.0})
    return processes.node("hydrodamp_controller.controller_node", "controller",
                          {"schedule": str(zero_schedule(tmp_path)), "recovery_hold_s": 0.1, "recovery_ramp_s": 0.1,
                           "commissioning": True})


def run_tuner(processes, tmp_path, *extra, timeout=240):
    out = tmp_path / "live"
    tuner = processes.start([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(live_plan(tmp_path)),
                             "--out", str(out), "--points", f"^{PLAN_POINT}$", *extra], "tuner")
    try:
        rc = tuner.wait(timeout)
    except Exception:
        rc = None
    return rc, processes.log(tuner), out


def test_live_fine_tuning_from_the_offline_schedule_confirms_and_sets_the_gains(processes, tmp_path, ros_node):
    """From the shipped (in-process) schedule, a small dither, the result confirmed by re-runs; the
    controller holds the gains, and they act only while the enable is held."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rcl_interfaces.srv import GetParameters
    from std_msgs.msg import Bool

    ctl = start_graph(processes, tmp_path)
    rc, log, out = run_tuner(processes, tmp_path, "--iterations", "4", "--hold-enable", "--confirm", "2",
                             "--authority-ramp", "3", "--from", str(CONFIG / "gain_schedule_crane.yaml"))
    assert rc == 0, log + processes.log(ctl)
    rows = list(csv.DictReader((out / f"{PLAN_POINT}.csv").open()))
    assert len(rows) == 5                                         # iteration 0 (open loop) + 4
    assert "confirmed over 2 runs each" in log and "vibration limit" in log, log
    assert f"{PLAN_POINT}: 9 episodes" in log                     # 1 open loop + 4 + 2 x 2 confirmations
    costs = [float(r["cost_normalised"]) for r in rows[1:]]
    # started at tuned gains: once the authority has ramped up (third episode) the gains damp - one
    # real-time episode alone is noisy (one of them scored 1.01 between 0.38 and confirmations of
    # 0.44 +/- 0.05), so the confirmations' means say it; the first ran at 30 % of it and damped less
    assert min(costs[2:]) < 0.8 and costs[0] > min(costs[2:]), log
    # what is written damps in its re-runs: the result, or the start's gains if the result was not
    # better beyond the spread (under load a best episode of 0.64 re-ran at 0.95 +/- 0.03 against
    # the start's 0.58 +/- 0.02: what the confirmation is for)
    m = re.search(r"confirmed over 2 runs each: J/J_ol ([\d.]+) \+/- [\d.]+ against the start's ([\d.]+)", log)
    assert m and float(m.group(2)) < 0.8, log
    kept = float(m.group(2)) if "the start's gains kept" in log else float(m.group(1))
    assert kept < 0.8, log
    sched = yaml.safe_load((out / "schedule.yaml").read_text())
    rec = next(p for p in sched["tuning"]["points"] if p["episode"] == PLAN_POINT)
    assert rec["tuned"] and rec["cost"] < 0.8 * rec["open_loop_cost"]
    assert rec["gains"]["P"] != 0.0
    # every point not tuned now keeps the --from schedule's gains (written at zero they would undo
    # what the offline tuning damped)
    start = yaml.safe_load((CONFIG / "gain_schedule_crane.yaml").read_text())["tuning"]["points"]
    written = {p["episode"]: p for p in sched["tuning"]["points"]}
    others = [p for p in start if p["episode"] in written and p["episode"] != PLAN_POINT and p.get("tuned")
              and any(p["gains"].values())]
    assert others and all(written[p["episode"]]["gains"] == pytest.approx(p["gains"]) for p in others), others

    # the controller node holds the gains the tuner wrote ...
    cli = ros_node.create_client(GetParameters, "/hydrodamp_controller/get_parameters")
    assert cli.wait_for_service(timeout_sec=10)
    names = [f"gains.outer_boom.{d}.{g}" for d in ("raise", "lower") for g in ("P", "D")]
    fut = cli.call_async(GetParameters.Request(names=names))
    assert spin_until(ros_node, fut.done, 10)
    got = dict(zip(names, (v.double_value for v in fut.result().values)))
    for d in ("raise", "lower"):
        assert got[f"gains.outer_boom.{d}.P"] == pytest.approx(rec["gains"]["P"], rel=1e-9)
        assert got[f"gains.outer_boom.{d}.D"] == pytest.approx(rec["gains"]["D"], rel=1e-9)
    # ... which act only while the enable is held: released (the tuner has ended) the schedule's zero
    # gains are in force and the operator's lever passes through; held again, the tuned P* acts
    diags = []
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 10)

    def status():
        for a in reversed(diags):
            for s in a.status:
                if s.name == "hydrodamp_controller: outer_boom":
                    return {kv.key: kv.value for kv in s.values}
        return None
    assert spin_until(ros_node, lambda: status() is not None, 10)
    assert status()["tuning_enabled"] == "false" and float(status()["P"]) == 0.0, status()
    enable = ros_node.create_publisher(Bool, "/hydrodamp/tuning/enable", 10)
    timer = ros_node.create_timer(0.05, lambda: enable.publish(Bool(data=True)))

    def in_use():
        st = status()
        return st is not None and st["tuning_enabled"] == "true" and \
            abs(float(st["P"]) - rec["gains"]["P"]) < 1e-5 * abs(rec["gains"]["P"])   # printed to 6 digits
    ok = spin_until(ros_node, in_use, 20)
    timer.cancel()
    assert ok, f"the controller's diagnostics do not show the tuned P* while enabled: {status()}"
    assert status()["lever_source"] == "tuner"


def test_an_episode_waits_for_the_enable_and_a_release_drops_it(processes, tmp_path, ros_node):
    """Without --hold-enable the operator starts each episode by holding the enable; released in the
    middle, the episode is dropped and run again once it is held again."""
    from std_msgs.msg import Bool
    ctl = start_graph(processes, tmp_path)
    out = tmp_path / "live"
    tuner = processes.start([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(live_plan(tmp_path)),
                             "--out", str(out), "--points", f"^{PLAN_POINT}$", "--iterations", "1"], "tuner")
    enable = ros_node.create_publisher(Bool, "/hydrodamp/tuning/enable", 10)
    log_text = lambda: processes.log(tuner)       # noqa: E731
    assert spin_until(ros_node, lambda: "hold the tuning enable" in log_text(), 60), log_text()
    time.sleep(1.0)
    assert "open loop J" not in log_text()                      # nothing ran without the enable
    # held for a second (the open-loop episode starts), released in its middle, then held until the end
    t0 = time.monotonic()
    while tuner.poll() is None and time.monotonic() - t0 < 120:
        t = time.monotonic() - t0
        if t < 1.0 or t > 3.0:
            enable.publish(Bool(data=True))
        spin_until(ros_node, lambda: False, 0.05)
    assert tuner.poll() == 0, log_text() + processes.log(ctl)
    assert "released during the episode: dropped, it runs again" in log_text()
    assert f"{PLAN_POINT}: 2 episodes" in log_text()


def test_the_open_loop_episode_beyond_the_vibration_limit_ends_the_tuning(processes, tmp_path):
    start_graph(processes, tmp_path)
    rc, log, _ = run_tuner(processes, tmp_path, "--iterations", "1", "--hold-enable", "--vibration-limit", "0.01")
    assert rc == 1 and "the open-loop episode already exceeds the vibration limit" in log, log


def test_hold_enable_is_refused_on_a_machine(tmp_path):
    import subprocess
    r = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(live_plan(tmp_path)),
                        "--hold-enable", "--reset", "operator"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--hold-enable" in r.stderr and "operator holds the enable" in r.stderr, r.stderr


@pytest.mark.parametrize("lockstep", [False, True])
def test_every_episode_plays_the_lever_for_exactly_the_profiles_time(processes, tmp_path, ros_node, lockstep):
    """Each episode of a stop holds the lever off zero for the profile's second within a period
    (10 ms), whatever the executor's load: from an executor timer it lasted 1.000-1.105 s, and
    10 ms more of a motion moved the excavator's final angle by 0.15 deg, half the stop cost's
    tolerance; in lockstep (``--sim-time``) on the plant's /clock, through its resets, as well."""
    from sensor_msgs.msg import Joy

    from conftest import Inbox
    sched = yaml.safe_load(zero_schedule(tmp_path).read_text())
    for sec in sched["sections"].values():
        sec.update({"rest_after_raise": {"P": 0.0}, "rest_after_lower": {"P": 0.0}})
    path = tmp_path / "zero_rest.yaml"
    path.write_text(yaml.safe_dump(sched))
    sim = {"use_sim_time": True} if lockstep else {}
    processes.node("hydrodamp_plant.plant_node", "plant", {"initial_deg": "[45.0,100.0]", "load_kg": 0.0,
                                                          **({"clock": "sim", "lockstep": True} if lockstep else {})})
    processes.node("hydrodamp_controller.controller_node", "controller",
                   {"schedule": str(path), "recovery_hold_s": 0.1, "recovery_ramp_s": 0.1, "commissioning": True, **sim})
    inbox = Inbox()
    ros_node.create_subscription(Joy, "/hydrodamp/tuner/joy", inbox, 100)
    tuner = processes.start([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(live_plan(tmp_path)),
                             "--out", str(tmp_path / "live"), "--points", "^stop_after_raise_100_0kg$",
                             "--iterations", "2", "--hold-enable", *(["--sim-time"] if lockstep else [])], "tuner")
    assert spin_until(ros_node, lambda: tuner.poll() is not None, 180), processes.log(tuner)
    assert tuner.returncode == 0, processes.log(tuner)
    # the lever's own stamps (the tuner's clock: /clock in lockstep): on at 0.3 s, off at 1.3 s
    # A run the observer joined late (its first message already off zero: discovery of the tuner's
    # publisher by this node came after the tuner's by the controller, 0.9 s late once under CI's
    # load) cannot be timed; it is counted, not measured.
    runs, on, joined_late, last = [], None, 0, None
    for m in inbox:
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        if m.axes[1] != 0.0 and on is None:
            if last is None:
                joined_late += 1
                on = math.nan
            else:
                on = t
        elif m.axes[1] == 0.0 and on is not None:
            if on == on:
                runs.append(t - on)
            on = None
        last = m.axes[1]
    assert len(runs) + joined_late == 3 and len(runs) >= 2 and all(abs(d - 1.0) < 0.011 for d in runs), (runs, joined_late)


def test_a_result_is_written_only_if_better_beyond_the_runs_spread():
    from hydrodamp_tuner.live_statistics import confirmed_better
    # a start on a cliff edge (live re-runs of the excavator's stop) against a steady result
    better, p = confirmed_better([0.14, 0.61, 0.23, 0.35, 0.20], [0.130, 0.131, 0.132, 0.130, 0.131])
    assert better and p < 0.1
    # a steady start against a result that is lower once and higher twice: kept
    assert not confirmed_better([0.135, 0.138, 0.132], [0.110, 0.24, 0.19])[0]
    # the same gains twice: a lower mean by chance is not enough
    rng = np.random.default_rng(3)
    wins = sum(confirmed_better(list(0.3 + 0.1 * rng.standard_normal(3)), list(0.3 + 0.1 * rng.standard_normal(3)))[0]
               for _ in range(400))
    assert wins < 0.16 * 400                      # about CONFIRM_P of the draws, not half
    assert confirmed_better([0.5], [0.2]) == (True, pytest.approx(float("nan"), nan_ok=True))


def _tuner_in_process(tmp_path, **settings):
    from hydrodamp_tuner.live_node import LiveSettings, LiveTuner
    from hydrodamp_tuner.plan import load_plan
    return LiveTuner(load_plan(live_plan(tmp_path)), LiveSettings(hold_enable=True, **settings))


def test_the_lever_thread_starts_only_once_the_tuner_is_whole(tmp_path, monkeypatch, ros_node):
    """Under load the constructor took longer than a lever period: the thread's first sample met a
    tuner without its enable publisher, died, and the tuner waited ten minutes for an enable that
    nobody held. Here every subscription takes 50 ms (five periods) to make."""
    from rclpy.node import Node

    from hydrodamp_tuner.live_node import LiveTuner
    slow = Node.create_subscription

    def slow_subscription(self, *a, **k):
        time.sleep(0.05)
        return slow(self, *a, **k)
    monkeypatch.setattr(LiveTuner, "create_subscription", slow_subscription)
    node = _tuner_in_process(tmp_path)
    try:
        time.sleep(0.2)
        assert node.lever.thread.is_alive(), node.lever.error
        node.lever.check()
    finally:
        node.close()
        node.destroy_node()


def test_a_failed_lever_thread_ends_the_tuning_at_once(tmp_path, monkeypatch, ros_node):
    """Whatever kills the lever thread, the tuner says so instead of waiting out the enable."""
    from hydrodamp_common.errors import TuningError
    from hydrodamp_tuner.lever_source import LeverSource

    def broken(self, deadline):
        raise RuntimeError("no lever")
    monkeypatch.setattr(LeverSource, "publish", broken)
    node = _tuner_in_process(tmp_path, enable_wait_s=20.0)
    try:
        t0 = time.monotonic()
        with pytest.raises(TuningError, match="lever thread .* failed: RuntimeError\\('no lever'\\)"):
            node.wait_enable()
        assert time.monotonic() - t0 < 5.0
    finally:
        node.close()
        node.destroy_node()
