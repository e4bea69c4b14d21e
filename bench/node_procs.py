"""What the multi-process benchmarks share: start a node in its own process group, stop it, CPU time."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

SUITE = Path(__file__).resolve().parents[1] / "config" / "suite_crane.yaml"


def suite_priority(name: str) -> int:
    """The crane suite's ``realtime_priority`` for node ``name`` (0 = normal scheduler): the benchmarks
    run the nodes with the scheduling the launcher gives them (``--normal-scheduler`` in them drops it)."""
    import yaml
    for n in yaml.safe_load(SUITE.read_text())["nodes"]:
        if n["name"] == name:
            return int((n.get("params") or {}).get("realtime_priority", 0))
    return 0


def node(module: str, *params: str) -> subprocess.Popen:
    """``python -m module --ros-args -p ...`` in its own process group, output discarded."""
    args = [sys.executable, "-m", module, "--ros-args"] + [a for p in params for a in ("-p", p)]
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)


def stop(*procs: subprocess.Popen, timeout: float = 10.0) -> None:
    """SIGINT to every group at once, then wait; SIGKILL whatever has not ended after ``timeout``."""
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
    for p in procs:
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a live process, s (/proc/<pid>/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        parts = f.read().rsplit(")", 1)[1].split()
    return (int(parts[11]) + int(parts[12])) / os.sysconf("SC_CLK_TCK")


def live_result(stderr: str, out: Path, point: str, section_names, plan) -> tuple[str, list[float]]:
    """What ``tuner live`` wrote for ``point`` into ``out``: (its episode count as printed, the
    written gains in the plan's order). A run whose every episode cost the open loop's (J / J_ol
    within 2 % of 1) is refused: the controller ran its fallback, and it would not measure live
    tuning."""
    import re

    from hydrodamp_controller.gain_schedule import load_schedule
    live_j = [float(x) for x in re.findall(r" it \d+/\d+: .* J/J_ol ([\d.]+)", stderr)]
    if not live_j or max(abs(j - 1.0) for j in live_j) < 0.02:
        raise SystemExit("no live episode cost other than the open loop: the controller ran its fallback, this "
                         "would not measure live tuning")
    m = re.search(rf"{point}: (\d+) episodes", stderr)
    live = load_schedule(out / "schedule.yaml", section_names, allow_flagged=True)
    rec = next(p for p in live.tuning["points"] if p["episode"] == point)
    return (m.group(1) if m else "?"), [rec["gains"][b.name] for b in plan.gains]
