"""Shared pytest fixtures: DDS on loopback with the suite's own domain, and processes cleaned up by PID."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

# Every process that touches rclpy stays on loopback, in a domain of its own (workplace rule).
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(20 + os.getpid() % 70))

REPO = Path(__file__).resolve().parent
CONFIG = REPO / "config"


def descendants(pid: int) -> list[int]:
    """Every process below ``pid``, by the parent PIDs in /proc/<pid>/stat (a launcher's node runs in
    a session of its own, out of reach of a kill of the launcher's group; this kernel has no
    /proc/<pid>/task/<tid>/children). Read it while ``pid`` lives: an orphan's parent becomes init."""
    parent_of: dict[int, int] = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                parent_of[int(d.name)] = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
    out, todo = [], [pid]
    while todo:
        q = todo.pop()
        kids = [c for c, parent in parent_of.items() if parent == q]
        out += kids
        todo += kids
    return out


def alive(pid: int) -> bool:
    """The process runs (a zombie does not)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def stop_tree(p: subprocess.Popen, timeout: float = 5.0) -> tuple[int, list[int]]:
    """SIGINT to ``p``'s process group (its clean stop), SIGKILL after ``timeout``; then every
    descendant still alive after as long again, by PID: nothing ``p`` started outlives the test.
    (``p``'s exit code, the descendants that had to be killed)."""
    kids = descendants(p.pid) if p.poll() is None else []
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGINT)
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    end = time.monotonic() + timeout
    while any(alive(k) for k in kids) and time.monotonic() < end:
        time.sleep(0.05)
    left = [k for k in kids if alive(k)]
    for k in left:
        try:
            os.kill(k, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return p.returncode, left


class Processes:
    """Starts node processes in their own process groups and kills every one of them, and whatever
    they started, at teardown."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.procs: list[tuple[subprocess.Popen, Path]] = []

    def start(self, args: list[str], name: str, env: dict | None = None) -> subprocess.Popen:
        log = self.tmp / f"{name}.log"
        e = dict(os.environ)
        e.update(env or {})
        p = subprocess.Popen(args, stdout=log.open("wb"), stderr=subprocess.STDOUT, env=e,
                             start_new_session=True, cwd=REPO)
        self.procs.append((p, log))
        return p

    def node(self, module: str, name: str, params: dict | None = None) -> subprocess.Popen:
        args = [sys.executable, "-m", module, "--ros-args"]
        for k, v in (params or {}).items():
            if isinstance(v, bool):
                v = "true" if v else "false"
            args += ["-p", f"{k}:={v}"]
        return self.start(args, name)

    def log(self, p: subprocess.Popen) -> str:
        for q, log in self.procs:
            if q is p:
                return log.read_text(errors="replace")
        return ""

    def stop(self, p: subprocess.Popen, timeout: float = 5.0) -> int:
        return stop_tree(p, timeout)[0]

    def cleanup(self) -> None:
        for p, _ in self.procs:
            try:
                self.stop(p, timeout=3.0)
            except ProcessLookupError:
                pass


@pytest.fixture
def processes(tmp_path):
    ps = Processes(tmp_path)
    yield ps
    ps.cleanup()


@pytest.fixture
def ros_node():
    """An rclpy node in the test process (same loopback domain as the started processes)."""
    import rclpy
    from rclpy.node import Node
    rclpy.init()
    node = Node(f"test_{os.getpid()}")
    yield node
    node.destroy_node()
    rclpy.try_shutdown()


class Inbox(list):
    """A subscription callback that keeps every message it gets, in order."""

    def __call__(self, msg):
        self.append(msg)


def spin_until(node, predicate, timeout: float) -> bool:
    import rclpy
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.02)
        if predicate():
            return True
    return predicate()
