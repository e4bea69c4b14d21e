"""Parallel points through any executor; Ctrl-C keeps results. (Episode inputs from a bag: test/test_bag_episodes.py,
which needs the bringup's bag writer.)"""
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from hydrodamp_common.config_files import config_dir
from hydrodamp_tuner.plan import load_plan
from hydrodamp_tuner.plan_tuning import tune_plan

REPO = Path(__file__).resolve().parents[3]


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
