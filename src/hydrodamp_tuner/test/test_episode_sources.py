"""Episode inputs from a recorded bag; parallel points through any executor; Ctrl-C keeps results."""
import math
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState, Joy
from std_msgs.msg import Float64

from hydrodamp_bringup.bag_writer import BagWriter
from hydrodamp_common.config_files import config_dir
from hydrodamp_tuner.episode import profile_from_bag
from hydrodamp_tuner.offline import tune_plan
from hydrodamp_tuner.plan import load_plan

REPO = Path(__file__).resolve().parents[3]


def test_operator_commands_of_a_bag_become_the_episode_input(tmp_path):
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/hydrodamp/operator/joy", "sensor_msgs/msg/Joy")
    w.add_topic("/hydrodamp/sim/joint_states", "sensor_msgs/msg/JointState")
    w.add_topic("/hydrodamp/estimator/load_mass", "std_msgs/msg/Float64")
    t0 = 1_700_000_000_000_000_000
    js = JointState(name=["theta", "psi"], position=[math.radians(40), math.radians(95)], velocity=[0.0, 0.0],
                    effort=[0.0, 0.0])
    w.write("/hydrodamp/sim/joint_states", t0, serialize_message(js))
    for i in range(300):                                   # 3 s at 100 Hz: rest, raise at 0.7, rest
        lever = 0.7 if 100 <= i < 200 else 0.0
        w.write("/hydrodamp/operator/joy", t0 + i * 10_000_000, serialize_message(Joy(axes=[0.0, lever])))
    w.write("/hydrodamp/estimator/load_mass", t0 + 2_990_000_000, serialize_message(Float64(data=480.0)))
    w.close()
    prof = profile_from_bag(bag, ["main_boom", "outer_boom"], ["theta", "psi"])
    names = ["main_boom", "outer_boom"]
    assert prof.command(0.5, names).tolist() == [0.0, 0.0]
    assert prof.command(1.5, names) == pytest.approx([0.0, 0.7], abs=1e-7)      # Joy axes are float32
    assert prof.command(2.5, names).tolist() == [0.0, 0.0]
    assert len(prof.commands["outer_boom"]) == 3           # the changes only, not 300 breakpoints
    assert prof.commands["outer_boom"][1, 0] == pytest.approx(1.0)
    assert prof.duration == pytest.approx(2.99 + 0.5)
    assert prof.initial_angles["outer_boom"] == pytest.approx(math.radians(95))
    assert prof.load == 480.0


def test_a_bag_without_operator_commands_is_refused(tmp_path):
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/hydrodamp/estimator/load_mass", "std_msgs/msg/Float64")
    w.write("/hydrodamp/estimator/load_mass", 1, serialize_message(Float64(data=1.0)))
    w.close()
    with pytest.raises(ValueError, match="no /hydrodamp/operator/joy"):
        profile_from_bag(bag, ["main_boom", "outer_boom"], ["theta", "psi"])


def test_points_run_through_a_passed_in_executor():
    plan = replace(load_plan(config_dir() / "tuning_crane.yaml"), max_iterations=3, min_iterations=3)
    eps = plan.episodes[:2]
    done = []
    with ThreadPoolExecutor(2) as ex:
        results = tune_plan(plan, ex, on_result=done.append, episodes=eps)
    assert [r.episode.name for r in results] == [e.name for e in eps]     # plan order
    assert sorted(r.episode.name for r in done) == sorted(e.name for e in eps)
    assert all(r.iterations == 3 and np.isfinite(r.cost) for r in results)


def test_ctrl_c_keeps_the_finished_points(tmp_path):
    d = yaml.safe_load((config_dir() / "tuning_crane.yaml").read_text())
    d["axes"]["load_kg"] = [0, 1000]
    plan = tmp_path / "plan.yaml"
    plan.write_text(yaml.safe_dump(d))
    out = tmp_path / "out"
    log = tmp_path / "tuner.log"
    p = subprocess.Popen([sys.executable, "-m", "hydrodamp_tuner.cli", "offline", str(plan), "--out", str(out),
                          "--jobs", "1", "--max-iterations", "4", "--points", "raise"],
                         stdout=subprocess.PIPE, stderr=log.open("w"), start_new_session=True, cwd=REPO)
    try:
        end = time.monotonic() + 120
        # after the second point: the first point's plots import matplotlib (a fresh clone's first
        # import builds its font cache), and a SIGINT in there was lost once
        while "point 2/" not in log.read_text() and time.monotonic() < end and p.poll() is None:
            time.sleep(0.2)
        assert "point 2/" in log.read_text(), log.read_text()
        os.killpg(p.pid, signal.SIGINT)
        stdout, _ = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    assert p.returncode == 1, log.read_text()
    assert "interrupted" in log.read_text()
    sched = yaml.safe_load((out / "schedule.yaml").read_text())
    tuned = [r for r in sched["tuning"]["points"] if r["tuned"]]
    assert 2 <= len(tuned) < 8
    assert (out / f"{tuned[0]['episode']}.csv").exists()
