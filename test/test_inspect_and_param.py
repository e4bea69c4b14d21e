"""The commissioning tools against a running plant and controller: ``hydrodamp inspect --once`` and
``hydrodamp param`` (the venv's stand-ins for ros2cli's topic and param commands)."""
import re
import subprocess
import sys
import time

import pytest

from conftest import REPO

pytest.importorskip("rclpy")
HYDRODAMP = [sys.executable, "-m", "hydrodamp_bringup.launcher"]


def hydrodamp(*args, timeout=60):
    return subprocess.run(HYDRODAMP + list(args), capture_output=True, text=True, timeout=timeout, cwd=REPO)


def test_inspect_and_param_on_a_running_suite(processes):
    processes.node("hydrodamp_plant.plant_node", "plant")
    processes.node("hydrodamp_controller.controller_node", "controller", {"commissioning": True})
    time.sleep(3.0)
    r = hydrodamp("inspect", "--once", "--wait-s", "4")
    assert r.returncode == 0, r.stderr
    out = r.stdout
    rows = {m.group(1): float(m.group(2)) for m in re.finditer(r"^(/hydrodamp/\S+)\s+\S+\s+([\d.]+)\s", out, re.M)}
    # every sensor topic of the plant, at a rate the view measured (500 Hz published; a loaded
    # machine's listener may miss some with best effort, never all)
    for t in ("/hydrodamp/outer_boom/pressure/raise", "/hydrodamp/main_boom/pressure/lower", "/hydrodamp/supply/pressure",
              "/hydrodamp/outer_boom_tip/imu", "/hydrodamp/valve/command"):
        assert rows.get(t, 0.0) > 20.0, out
    sec = re.search(r"^outer_boom\s+([\d.-]+)\s+([\d.-]+)\s", out, re.M)
    assert sec and float(sec.group(1)) >= 0.0, out            # the workport pressures in bar
    assert re.search(r"^outer_boom .* (open_loop|damping|fallback) ", out, re.M), out   # the supervisor's mode
    assert "hydrodamp_plant: simulator" in out and "hydrodamp_controller: outer_boom" in out

    r = hydrodamp("param", "/hydrodamp_controller", "authority")
    assert r.returncode == 0 and r.stdout.strip() == "authority: 0.3", r.stdout + r.stderr
    r = hydrodamp("param", "/hydrodamp_controller", "authority", "0.2")
    assert r.returncode == 0 and "(set)" in r.stdout, r.stdout + r.stderr
    assert hydrodamp("param", "/hydrodamp_controller", "authority").stdout.strip() == "authority: 0.2"
    r = hydrodamp("param", "/hydrodamp_controller", "authority", "0.5")        # above its start-up ceiling
    assert r.returncode == 1 and "refused" in r.stdout and "ceiling" in r.stdout, r.stdout
    r = hydrodamp("param", "/hydrodamp_controller", "autority")
    assert r.returncode == 2 and "not a parameter" in r.stderr, r.stderr


def test_param_names_a_node_that_is_not_there():
    r = hydrodamp("param", "/no_such_node", "x", "--timeout-s", "3", timeout=90)
    assert r.returncode == 2 and "no such node" in r.stderr, r.stderr
