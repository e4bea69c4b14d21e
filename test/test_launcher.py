"""`hydrodamp launch`: a crashing node stops the suite, Ctrl-C leaves no process behind."""
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from conftest import CONFIG, REPO, alive

LAUNCH = [sys.executable, "-m", "hydrodamp_bringup.launcher", "launch"]


def pids(text):
    return [int(p) for p in re.findall(r"\(pid (\d+)\)", text)]


def suite(tmp_path, nodes):
    f = tmp_path / "suite.yaml"
    f.write_text(yaml.safe_dump({"nodes": nodes}))
    return f


def run_launcher(args, processes, name):
    log = processes.tmp / f"{name}.log"
    return processes.start(LAUNCH + args, name), log


def test_a_crashing_node_is_reported_and_the_others_stopped(processes, tmp_path):
    bad = tmp_path / "bad_schedule.yaml"
    bad.write_text("feedback: strain\nsections: {}\n")
    f = suite(tmp_path, [{"name": "plant", "module": "hydrodamp_plant.plant_node"},
                         {"name": "controller", "module": "hydrodamp_controller.controller_node",
                          "params": {"schedule": str(bad)}}])
    p, log = run_launcher(["--suite", str(f)], processes, "launch_crash")
    p.wait(60)
    text = log.read_text()
    assert p.returncode == 2, text
    assert "controller ended with exit code 2" in text and "[controller]" in text and "feedback" in text
    assert "plant stopped" in text
    assert len(pids(text)) == 2 and not any(alive(q) for q in pids(text))


def start_three(processes, tmp_path, name):
    """Plant, estimator and recorder under ``hydrodamp launch``, all up; (launcher, log, node PIDs)."""
    f = suite(tmp_path, [{"name": "plant", "module": "hydrodamp_plant.plant_node"},
                         {"name": "estimator", "module": "hydrodamp_estimator.estimator_node"},
                         {"name": "recorder", "module": "hydrodamp_bags.recorder_node",
                          "params": {"output": str(tmp_path / "bag")}}])
    p, log = run_launcher(["--suite", str(f)], processes, name)
    # all three up: on a fresh clone the estimator compiles its numba functions first (seconds)
    end = time.monotonic() + 90
    while time.monotonic() < end and not all(k in log.read_text() for k in ("recording", "[plant]", "[estimator]")):
        time.sleep(0.2)
    time.sleep(1.0)
    text = log.read_text()
    assert "[plant]" in text and "[estimator]" in text and "recording" in text, text
    children = pids(text)
    assert len(children) == 3 and all(alive(q) for q in children)
    return p, log, children


def test_ctrl_c_stops_every_node_and_leaves_none(processes, tmp_path):
    p, log, children = start_three(processes, tmp_path, "launch_ok")
    os.kill(p.pid, signal.SIGINT)                       # Ctrl-C on the launcher
    p.wait(30)
    text = log.read_text()
    assert p.returncode == 0, text
    assert not any(alive(q) for q in children)
    assert (tmp_path / "bag" / "metadata.yaml").exists()   # the recorder closed its bag on the way out


def test_a_killed_launcher_takes_its_nodes_with_it(processes, tmp_path):
    """SIGKILL leaves the launcher no time to stop its nodes (each in a session of its own): the
    kernel's parent-death signal does, the recorder closing its bag as on a Ctrl-C."""
    from rosbags.highlevel import AnyReader
    p, _, children = start_three(processes, tmp_path, "launch_killed")
    os.kill(p.pid, signal.SIGKILL)
    p.wait(10)
    end = time.monotonic() + 30
    while any(alive(q) for q in children) and time.monotonic() < end:
        time.sleep(0.1)
    left = {q: Path(f"/proc/{q}/cmdline").read_bytes().replace(b"\0", b" ").decode() for q in children if alive(q)}
    for q in left:                  # orphans of the dead launcher: out of the fixture's reach
        os.kill(q, signal.SIGKILL)
    assert not left
    with AnyReader([tmp_path / "bag"]) as reader:        # closed: its metadata written
        assert reader.message_count > 0


def test_a_bad_suite_or_option_is_refused_with_the_reason(tmp_path):
    f = suite(tmp_path, [{"name": "plant"}])
    r = subprocess.run(LAUNCH + ["--suite", str(f)], capture_output=True, text=True, timeout=60, cwd=REPO)
    assert r.returncode == 2 and "nodes[0]" in r.stderr and "module" in r.stderr
    r = subprocess.run(LAUNCH + ["--suite", str(CONFIG / "suite_crane.yaml"), "--without", "plnt"],
                       capture_output=True, text=True, timeout=60, cwd=REPO)
    assert r.returncode == 2 and "plnt" in r.stderr


def _fake_launch_modules(monkeypatch):
    """Stand-ins for launch and launch_ros (not on PyPI) that record what a launch file builds."""
    import types

    class Recorded:
        def __init__(self, *args, **kwargs):
            self.args, self.kwargs = args, kwargs
    mods = {"launch": types.ModuleType("launch"), "launch.actions": types.ModuleType("launch.actions"),
            "launch.conditions": types.ModuleType("launch.conditions"),
            "launch.substitutions": types.ModuleType("launch.substitutions"),
            "launch_ros": types.ModuleType("launch_ros"), "launch_ros.actions": types.ModuleType("launch_ros.actions")}
    mods["launch"].LaunchDescription = type("LaunchDescription", (Recorded,), {})
    for name in ("DeclareLaunchArgument", "SetEnvironmentVariable"):
        setattr(mods["launch.actions"], name, type(name, (Recorded,), {}))
    mods["launch.conditions"].IfCondition = type("IfCondition", (Recorded,), {})
    for name in ("EnvironmentVariable", "LaunchConfiguration"):
        setattr(mods["launch.substitutions"], name, type(name, (Recorded,), {}))
    mods["launch_ros.actions"].Node = type("Node", (Recorded,), {})
    for k, m in mods.items():
        monkeypatch.setitem(sys.modules, k, m)


@pytest.mark.parametrize("launch_file, suite", [("crane_can", "suite_crane_can"), ("wheel_loader", "suite_wheel_loader"),
                                                ("excavator", "suite_excavator")])
def test_a_launch_file_starts_its_suite_files_nodes(monkeypatch, launch_file, suite):
    """The launch files are built from the suite files: every node's package and console script
    exist, its parameters are the suite file's, and DDS defaults to loopback."""
    import importlib.util
    from importlib.metadata import entry_points

    from hydrodamp_bringup.suite import load_suite
    _fake_launch_modules(monkeypatch)
    path = REPO / "src" / "hydrodamp_bringup" / "launch" / f"{launch_file}.launch.py"
    spec = importlib.util.spec_from_file_location(launch_file, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    ld = mod.generate_launch_description()
    actions = ld.args[0]
    env = [a for a in actions if type(a).__name__ == "SetEnvironmentVariable"]
    assert env and env[0].args[0] == "ROS_AUTOMATIC_DISCOVERY_RANGE" and env[0].args[1].kwargs["default_value"] == "LOCALHOST"
    nodes = [a.kwargs for a in actions if type(a).__name__ == "Node"]
    scripts = {ep.name: ep.value for ep in entry_points(group="console_scripts")}
    specs = [s for s in load_suite(suite) if s.enabled]
    assert len(nodes) == len(specs)
    for node, s in zip(nodes, specs):
        assert scripts[node["executable"]] == f"{s.module}:main" and node["package"] == s.module.split(".")[0]
        assert node["parameters"] == [s.params]


def test_the_crane_launch_file_compiles():
    src = (REPO / "src" / "hydrodamp_bringup" / "launch" / "crane.launch.py").read_text()
    compile(src, "crane.launch.py", "exec")             # launch_ros is not on PyPI: syntax only here
    assert "generate_launch_description" in src and "LOCALHOST" in src


def test_the_can_suite_runs_a_recorded_drive_through_bridge_estimator_controller_and_recorder(processes, tmp_path):
    """config/suite_crane_can.yaml with the bridge replaying the shipped CAN log of the simulated crane:
    the suite's topics come from the bus, the controller answers them, and all of it is recorded."""
    from rosbags.highlevel import AnyReader
    blf = REPO / "src" / "hydrodamp_can_bridge" / "test" / "data" / "crane_cycle2_1000kg.blf"
    bag = tmp_path / "bag"
    p, log = run_launcher(["--suite", "suite_crane_can", "-p", f"can_bridge.replay_log:={blf}",
                           "-p", f"recorder.output:={bag}"], processes, "launch_can")
    end = time.monotonic() + 90
    while time.monotonic() < end and not all(k in log.read_text() for k in ("recording", "[can_bridge]", "H9 estimator",
                                                                              "damping controller")):
        time.sleep(0.2)
    time.sleep(6.0)
    text = log.read_text()
    children = pids(text)
    assert len(children) == 4 and all(alive(q) for q in children), text
    os.kill(p.pid, signal.SIGINT)
    p.wait(30)
    text = log.read_text()
    assert p.returncode == 0, text
    assert not any(alive(q) for q in children)
    with AnyReader([bag]) as r:
        counts = {c.topic: c.msgcount for c in r.connections}
    for topic in ("/hydrodamp/outer_boom/pressure/raise", "/hydrodamp/operator/joy", "/hydrodamp/valve/command"):
        assert counts.get(topic, 0) > 500, (topic, counts)
    # the estimator steps the newest sample and skips what it cannot keep up with (counted as missed
    # on its diagnostics): beside the bridge, controller and recorder it stepped 1509 of 4887 samples
    # alone on this 2-core machine, 275 of 7450 in a full parallel test run
    assert counts.get("/hydrodamp/estimator/joint_states", 0) > 100, counts
