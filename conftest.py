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


def _domain_id() -> str:
    """A DDS domain for this pytest process. Under pytest-xdist each worker gets its own (the
    workers inherit the controller's environment, so a domain set there would be shared and two
    workers' plant nodes would feed each other's controllers): 100 + 5*run + worker, where run
    comes from the run's id so that two runs side by side stay apart too. Fast DDS's port formula
    allows domains up to 232."""
    worker = os.environ.get("PYTEST_XDIST_WORKER")
    if worker is None:
        return os.environ.get("ROS_DOMAIN_ID") or str(20 + os.getpid() % 70)
    run = int(os.environ.get("PYTEST_XDIST_TESTRUNUID", "0")[:8] or "0", 16) % 25
    return str(100 + 5 * run + int(worker.removeprefix("gw")) % 5)


os.environ["ROS_DOMAIN_ID"] = _domain_id()


def warm_numba_cache() -> float:
    """Compile every machine's simulator, estimator and controller once (numba ``cache=True``
    writes the machine code next to the sources), so that the test processes and the nodes they
    start load it instead of each compiling the same functions: on a fresh clone with parallel
    workers, every process compiled them at once and the tests timed out behind it. Seconds taken."""
    import numpy as np

    from hydrodamp_common.description import load_machine
    from hydrodamp_controller.controller import DampingController
    from hydrodamp_controller.gain_schedule import load_schedule
    from hydrodamp_estimator.h9 import H9Estimator
    from hydrodamp_plant.simulator import make_simulator
    t0 = time.monotonic()
    for name in ("crane", "excavator", "wheel_loader"):
        m = load_machine(CONFIG / f"{name}.yaml")
        sim = make_simulator(m, seed=0, noise=True)
        n = len(m.section_names)
        lever = np.full(n, 0.5)
        for _ in range(5):
            sim.step(lever, 0.002)
        rd = sim.read_sensors()
        ctl = DampingController.for_machine(m, 0.002, load_schedule(CONFIG / f"gain_schedule_{name}.yaml", m.section_names))
        ctl.step(lever, rd.p_wr, rd.p_wl, np.zeros(n), 500.0, 0.0, np.full(n, 0.5), 0.0, True, 0.0, 0.0, False,
                 np.zeros(n), rd.p_supply)
        if name != "wheel_loader":
            est = H9Estimator(m, 0.002)
            for _ in range(3):
                est.step(rd.p_wr, rd.p_wl, lever, rd.p_supply, rd.p_tank)
    return time.monotonic() - t0


# Tests that run nodes in real time (over DDS, or a bus thread in-process). Under pytest-xdist they
# run one after another on one worker, the CPU-bound tests beside them on the other at a low
# priority: two real-time graphs at once on two cores missed their deadlines (stale samples,
# timeouts), and so did one graph beside a CPU-bound test at the same priority. The grouping is by
# module, from the node id alone, because the scheduler in the controlling process never sees the
# tests' fixtures or marks (xdist's own `--dist loadgroup` relies on a node-id rewrite that pytest
# 9.2 ignores: pytest-xdist#1386); a test that takes a real-time fixture outside these modules is a
# collection error.
REALTIME = "realtime"
REALTIME_FIXTURES = {"processes", "ros_node"}
REALTIME_MODULES = {"test_can_bridge_node", "test_lean_executor", "test_crane_graph", "test_excavator_graph",
                    "test_wheel_loader_graph", "test_second_plant_graph", "test_launcher", "test_parameter_fuzz",
                    "test_colcon_build", "test_estimator_node", "test_plant_node", "test_inspect_and_param",
                    "test_commissioning_guide", "test_ros_runtime", "test_recorder", "test_player",
                    "test_tuner_live", "test_controller_node", "test_valve_test_live"}
# CFS weights: a nice-15 thread gets 36/1060 of a core a nice-0 one wants, and every idle moment
BACKGROUND_NICE = 15


def scope_of(nodeid: str) -> str:
    """The unit a worker takes whole: the real-time group, or the test's file (a module's expensive
    fixtures - the damaged files of test_bad_input, a tuned schedule - are built once)."""
    path = nodeid.split("::", 1)[0]
    return REALTIME if Path(path).stem in REALTIME_MODULES else path


def pytest_collection_modifyitems(config, items):
    stray = sorted({item.nodeid.split("::", 1)[0] for item in items if scope_of(item.nodeid) != REALTIME
                    and REALTIME_FIXTURES & set(getattr(item, "fixturenames", ()))})
    if stray:
        raise pytest.UsageError(f"{', '.join(stray)}: uses a real-time fixture ({', '.join(sorted(REALTIME_FIXTURES))}) "
                                "but is not in conftest.REALTIME_MODULES")


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """`-n N` (with `--dist load`, the default, or `loadgroup`): the real-time group first, on one
    worker, each other file whole on any."""
    if config.getoption("dist") not in ("load", "loadgroup"):
        return None
    from xdist.scheduler import LoadScopeScheduling

    class RealTimeFirst(LoadScopeScheduling):
        def _split_scope(self, nodeid: str) -> str:
            return scope_of(nodeid)

        def _assign_work_unit(self, node) -> None:
            if REALTIME in self.workqueue:
                self.workqueue.move_to_end(REALTIME, last=False)
            super()._assign_work_unit(node)
    return RealTimeFirst(config, log)


def pytest_runtest_setup(item):
    """On a worker, a CPU-bound test runs at BACKGROUND_NICE, a real-time one at 0 where the worker
    may raise its priority again (niceness only goes up without privileges: the real-time group is
    handed out first, so its worker meets the CPU-bound tests after it)."""
    if os.environ.get("PYTEST_XDIST_WORKER") is None:
        return
    want = 0 if scope_of(item.nodeid) == REALTIME else BACKGROUND_NICE
    if os.getpriority(os.PRIO_PROCESS, 0) == want:
        return
    if want:
        # with the kernel's autogroups (sched_autogroup_enabled) CFS shares the CPU between
        # sessions first and only then by nice within each: every node a real-time test starts
        # runs in a session of its own, so the worker takes one too and lowers that session's
        # weight (measured: thread nices alone left the graphs' samples 200 ms stale)
        try:
            os.setsid()
        except OSError:
            pass            # already a session leader
    try:
        Path("/proc/self/autogroup").write_text(str(want))
    except OSError:
        pass                # no autogroups, or not allowed to lower the nice again
    # niceness is per thread on Linux: every thread of the worker (BLAS and numba pools started at
    # import spin at the old one); what they start later inherits it
    for tid in os.listdir("/proc/self/task"):
        try:
            os.setpriority(os.PRIO_PROCESS, int(tid), want)
        except (PermissionError, ProcessLookupError):
            pass


def pytest_sessionstart(session):
    # once, in the process that starts the others (pytest-xdist's controller, or a run without it)
    if not hasattr(session.config, "workerinput"):
        took = warm_numba_cache()
        if took > 5.0:
            print(f"\nnumba cache warmed in {took:.0f} s", flush=True)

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
