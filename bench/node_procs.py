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
