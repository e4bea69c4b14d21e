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


class Processes:
    """Starts node processes in their own process groups and kills every one of them at teardown."""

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
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        return p.returncode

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
