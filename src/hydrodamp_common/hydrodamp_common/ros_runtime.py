"""What every hydrodamp node process shares: the loopback default, QoS, parameter tables and
descriptors, stamps, and one runner that owns arguments, init, spin, signals and teardown.

A node module declares its parameters in one table at module level (name, default, ``describe(...)``);
the node declares them from it (:func:`declare_table`) and ``--help`` prints the same table, so the
help, the declaration and the docs read one source. :func:`spin_node` parses the node's own
arguments before ``rclpy.init`` (``--help`` prints and exits 0 without starting anything; an
unknown flag exits 2), and after the node is built refuses, with one line and exit 2, a ``-p`` name
the node does not declare and a value outside a declared range.
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import threading
import time
from pathlib import Path

import rclpy
import yaml
from builtin_interfaces.msg import Time as TimeMsg
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.duration import Duration
from rclpy.exceptions import InvalidHandle, ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import remove_ros_args

from .dds import loopback_default
from .errors import ConfigError
from .stop_request import StopRequest

__all__ = ["SENSOR_PUB_QOS", "SENSOR_QOS", "STOP_POLL_S", "declare_table", "describe", "loopback_default",
           "make_executor", "monotonic_or_sim_clock", "seconds_of", "set_realtime_priority", "spin_node", "stamp_of"]

SENSOR_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# What the publishers of the 500 Hz topics keep for reliable readers that fall behind: 0.5 s. A
# KEEP_LAST writer overwrites what a reader has not acknowledged yet; with 10 samples (20 ms) the
# 600 s recording bench lost 0.05 % of the sensor topics when the recorder's DDS threads, at normal
# priority, waited behind the two SCHED_FIFO processes.
SENSOR_PUB_QOS = QoSProfile(depth=250, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)

# Longest a stop request waits for the executor's wait to return (the Python-level signal handler
# only runs once the main thread is back in the interpreter).
STOP_POLL_S = 0.1
# A node's teardown (bag closed, DDS entities destroyed) that takes longer than this has hung: the
# process exits 1 and says so. A launcher waits its grace (5 s) before SIGKILL; run alone, the
# node has no other way out, its signals being ignored during the teardown (spin_node).
TEARDOWN_LIMIT_S = 15.0
# s a stopping node waits, at most, for its readers to acknowledge its last messages
ACK_LIMIT_S = 1.0

# Parameters rclpy or the runner declare on every node (not in the nodes' tables).
RUNNER_PARAMETERS = ("use_sim_time", "realtime_priority", "start_type_description_service")


def describe(text: str, lo: float | None = None, hi: float | None = None, step: float = 0.0,
             integer: bool = False, read_only: bool = False) -> ParameterDescriptor:
    """A parameter's descriptor: description, and the range rclpy enforces (declaration and live sets)."""
    d = ParameterDescriptor(description=text, read_only=read_only)
    if lo is not None:
        if integer:
            d.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi), step=int(step))]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=step)]
    return d


def declare_table(node, table) -> None:
    """Declare every (name, default, descriptor) of a node module's parameter table."""
    for name, default, desc in table:
        node.declare_parameter(name, default, desc)


def monotonic_or_sim_clock(node):
    """The function a node reads its own time with, in s: the ROS clock when it runs on ``/clock``
    (``use_sim_time``: a lockstep graph, where ages and timeouts count in simulated time), else the
    monotonic wall clock (a machine, or the simulator in real time: sensor stamps may come from
    another clock, but arrival times do not)."""
    if node.get_parameter("use_sim_time").value:
        clock = node.get_clock()
        return lambda: clock.now().nanoseconds * 1e-9
    return time.monotonic


def stamp_of(seconds: float) -> TimeMsg:
    """A stamp of ``seconds``, rounded to the nanosecond (a value a hair below a whole second rounds
    up into the next second, not back to the start of its own: 1.9999999999 s is 2 s, 0 ns)."""
    ns = round(seconds * 1e9)
    return TimeMsg(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000))


def seconds_of(stamp: TimeMsg) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def make_executor(kind: str | None = None, poll_period_s: float = 0.0):
    """'lean' (``lean_executor.LeanExecutor``, the default), 'single' (rclpy's
    SingleThreadedExecutor) or 'events' (rclpy's experimental C++ EventsExecutor), chosen by
    HYDRODAMP_EXECUTOR.

    Measured with plant, estimator and controller at 500 Hz on this 2-core machine
    (bench/loop_latency.py, 20 s): 'single' 65 / 71 / 60 % of a core, sample -> command p50 4.0 ms,
    p99 9.1 ms, 67 % of the samples reached the controller; 'lean' 48 / 52 / 43 %, p50 1.2 ms,
    p99 5.8 ms, 96 %. The EventsExecutor is as cheap, but in the estimator node's bad-input test
    (bursts of samples from the test) the node published no diagnostics for seconds, and reported a
    state it had left (timers starved behind the subscriptions, as far as we can tell), and its
    spin() stalled after a few 500 Hz timer ticks: a staleness watchdog that can starve is not a
    safe default. The lean executor runs ready timers before any subscription; ``poll_period_s``
    is its minimum time between waits (for nodes that trade latency for CPU, see LeanExecutor).

    Raises:
        ConfigError: HYDRODAMP_EXECUTOR names no executor."""
    kind = kind or os.environ.get("HYDRODAMP_EXECUTOR", "lean")
    if kind == "lean":
        from hydrodamp_common.lean_executor import LeanExecutor
        return LeanExecutor(poll_period_s=poll_period_s, max_batch=1000 if poll_period_s > 0 else 64)
    if kind == "events":
        from rclpy.experimental import EventsExecutor
        return EventsExecutor()
    if kind != "single":
        raise ConfigError("HYDRODAMP_EXECUTOR", kind, "must be 'lean', 'single' or 'events'")
    from rclpy.executors import SingleThreadedExecutor
    return SingleThreadedExecutor()


def set_realtime_priority(priority: int) -> str:
    """SCHED_FIFO at ``priority`` (1-99) for every thread of this process, as ``chrt -f`` would
    for a whole process: the Python threads and the DDS threads that rclpy started. Threads
    started later inherit it from the thread that starts them. Returns what was done, for the log;
    never raises (without the permission the node runs as before, and says so).

    Why: with plant, estimator and controller on two cores, a sample waited behind the estimator
    often enough that the controller's sample -> command p99 was 3.5-4.3 ms (p50 1.2); with the
    plant and controller at SCHED_FIFO 50 it is 1.3 ms (bench/loop_latency.py). Linux's RT
    throttling (sched_rt_runtime_us, 95 % by default) keeps a runaway FIFO thread from locking
    the machine up."""
    if priority <= 0:
        return ""
    try:
        param = os.sched_param(priority)
        tids = [int(t) for t in os.listdir("/proc/self/task")]
        for tid in tids:
            try:
                os.sched_setscheduler(tid, os.SCHED_FIFO, param)
            except ProcessLookupError:
                pass   # a thread that has just ended
        return f"SCHED_FIFO {priority} for {len(tids)} threads"
    except (AttributeError, OSError) as e:
        return f"realtime_priority {priority} not applied ({e}); running with the normal scheduler"


def _refuse_live_runner_parameters(params) -> SetParametersResult:
    """``realtime_priority`` and ``use_sim_time`` are read at start-up only: a live switch of the
    clock would stop a node's timers (no /clock on a machine) and turn every age its supervisor
    computes into nonsense; simulated time is for a graph started in simulation."""
    for p in params:
        if p.name in ("realtime_priority", "use_sim_time"):
            return SetParametersResult(successful=False, reason=f"{p.name} is read at start-up only")
    return SetParametersResult(successful=True)


def range_text(desc: ParameterDescriptor) -> str:
    if desc.floating_point_range:
        r = desc.floating_point_range[0]
        return f"{r.from_value:g}..{r.to_value:g}"
    if desc.integer_range:
        r = desc.integer_range[0]
        return f"{r.from_value}..{r.to_value}"
    return ""


def parameter_help(table) -> str:
    """The parameter table as ``--help`` prints it."""
    lines = ["parameters (--ros-args -p NAME:=VALUE, or --params-file FILE):"]
    for name, default, desc in table:
        rng = range_text(desc)
        head = f"  {name} (default {default!r}{', range ' + rng if rng else ''})"
        lines.append(head)
        lines.append(f"      {desc.description}")
    lines.append("  realtime_priority (default 0, range 0..99)")
    lines.append("      SCHED_FIFO priority of this node's process (1-99, as chrt -f); 0 = the normal scheduler")
    return "\n".join(lines)


def node_argument_parser(factory) -> argparse.ArgumentParser:
    """The node's own command line (before ``--ros-args``): only ``--help``; its text is the node
    module's docstring and its parameter table."""
    module = sys.modules.get(factory.__module__)
    doc = (module.__doc__ or "").strip() if module else ""
    table = getattr(factory, "PARAMETERS", ())
    prog = getattr(factory, "PROG", None) or Path(sys.argv[0]).stem
    return argparse.ArgumentParser(
        prog=prog, usage=f"{prog} [-h] [--ros-args -p NAME:=VALUE ... | --params-file FILE]",
        description=doc + "\n\nExit code: 0 stopped on request (Ctrl-C, SIGTERM, or done); 1 the node failed; "
                          "2 bad input (argument, parameter or configuration file).",
        epilog=parameter_help(table) + getattr(factory, "HELP_NOTE", ""),
        formatter_class=argparse.RawDescriptionHelpFormatter)


def widen_integer_overrides(factory, argv: list[str]) -> list[str]:
    """``-p load_kg:=120`` for a parameter declared as a double becomes ``120.0``: rcl types a value
    by how it is written, and a commissioning engineer who types a whole number means the number."""
    floats = {name for name, default, _ in getattr(factory, "PARAMETERS", ())
              if isinstance(default, float) or (isinstance(default, list) and default and isinstance(default[0], float))}
    if "--ros-args" not in argv or not floats:
        return argv
    out = list(argv)
    start = out.index("--ros-args") + 1
    for i in range(start, len(out) - 1):
        if out[i] in ("-p", "--param"):
            key, sep, text = out[i + 1].partition(":=")
            name = key.split(":", 1)[-1]
            if sep and name in floats and re.fullmatch(r"[+-]?\d+", text.strip()):
                out[i + 1] = f"{key}:={int(text)}.0"
            elif sep and name in floats and re.fullmatch(r"\[\s*[+-]?\d+(\s*,\s*[+-]?\d+)*\s*\]", text.strip()):
                out[i + 1] = f"{key}:=[" + ",".join(f"{int(v)}.0" for v in text.strip()[1:-1].split(",")) + "]"
    return out


def parameter_overrides(argv: list[str], node_name: str) -> dict[str, object]:
    """The parameters a command line sets for ``node_name``, name -> value (``-p``/``--param``, YAML
    values as rcl reads them, and the ``ros__parameters`` of ``--params-file`` files for that node
    or ``/**``).

    Raises:
        ConfigError: a params file that cannot be read."""
    out: dict[str, object] = {}
    if "--ros-args" not in argv:
        return out
    tokens = argv[argv.index("--ros-args") + 1:]
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        if tok in ("-p", "--param") and i + 1 < len(tokens):
            key, _, text = tokens[i + 1].partition(":=")
            if ":" in key:                       # node-specific: node_name:param
                target, key = key.split(":", 1)
                if target.lstrip("/") != node_name:
                    key = ""
            if key:
                try:
                    out[key] = yaml.safe_load(text)
                except yaml.YAMLError:
                    out[key] = text
            i += 2
            continue
        if tok == "--params-file" and i + 1 < len(tokens):
            path = Path(tokens[i + 1])
            try:
                data = yaml.safe_load(path.read_text()) or {}
            except (OSError, yaml.YAMLError) as e:
                raise ConfigError("--params-file", str(path), f"cannot be read as YAML ({e})") from None
            for target, body in (data.items() if isinstance(data, dict) else []):
                if str(target).lstrip("/") in (node_name, "**") and isinstance(body, dict):
                    out.update(_flatten(body.get("ros__parameters") or {}))
            i += 2
            continue
        i += 1
    return out


def _flatten(d: dict, prefix: str = "") -> dict[str, object]:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        out.update(_flatten(v, key + ".") if isinstance(v, dict) else {key: v})
    return out


def check_table_overrides(factory, argv: list[str]) -> None:
    """Before anything starts: every ``-p`` name is in the node's table (or matches one of its
    ``PARAMETER_PATTERNS``), and every numeric value lies in its declared range.

    Raises:
        ConfigError: the first unknown name or out-of-range value, with the reason."""
    table = getattr(factory, "PARAMETERS", None)
    name = getattr(factory, "NODE_NAME", None)
    if table is None or name is None:
        return
    known = {n: (d, desc) for n, d, desc in table}
    patterns = [re.compile(p) for p in getattr(factory, "PARAMETER_PATTERNS", ())]
    for key, value in parameter_overrides(argv, name).items():
        if key in RUNNER_PARAMETERS or any(p.fullmatch(key) for p in patterns):
            continue
        if key not in known:
            raise ConfigError("-p", key, f"not a parameter of {name} (its parameters: {', '.join(sorted(known))})")
        desc = known[key][1]
        rng = (desc.floating_point_range or desc.integer_range or [None])[0]
        if rng is not None and isinstance(value, (int, float)) and not isinstance(value, bool) \
                and not rng.from_value <= value <= rng.to_value:
            raise ConfigError(key, value, f"outside the allowed range [{rng.from_value:g}, {rng.to_value:g}]")


def check_overrides(node, argv: list[str]) -> None:
    """Refuse a ``-p`` name the node does not declare (rclpy would ignore it silently).

    Raises:
        ConfigError: the first unknown name, with the node's parameters listed."""
    for name in parameter_overrides(argv, node.get_name()):
        if not node.has_parameter(name):
            known = sorted(p for p in node.list_parameters([], 0).names if p not in RUNNER_PARAMETERS)
            raise ConfigError("-p", name, f"not a parameter of {node.get_name()} (its parameters: {', '.join(known)})")


def spin_node(factory, args=None, poll_period_s: float = 0.0) -> int:
    """Parse the node's arguments, init, spin until SIGINT/SIGTERM or external shutdown, clean up.
    Returns the process exit code: 0 stopped on request, 1 failed, 2 bad input.

    rclpy's own SIGINT handling lets KeyboardInterrupt land anywhere, including inside the C++
    message conversion of ``take_message`` or numba's unpickler, where it surfaces as a RuntimeError
    or SystemError and the process exits 1 on a normal stop (seen in CI). Here the signal only sets
    a flag; the loop ends between callbacks and the node is torn down in order: executor shutdown,
    the node's ``stop``, ``destroy_node``, ``rclpy.try_shutdown``. The flag stays the handler until
    the process ends (this is a process's main): a second signal during the teardown (a second
    Ctrl-C; a dead launcher's parent-death signal, sent again as each of its threads exits) killed
    the recorder before it closed its bag; once torn down, both signals are ignored to the exit. A
    teardown that hangs ends the process after ``TEARDOWN_LIMIT_S`` (exit 1).
    """
    argv = list(sys.argv if args is None else args)
    try:
        node_argument_parser(factory).parse_args(remove_ros_args(argv)[1:])
    except SystemExit as e:          # --help (0) or a bad flag (2): nothing was started
        return int(e.code or 0)
    prog = getattr(factory, "PROG", None) or Path(argv[0]).stem
    argv = widen_integer_overrides(factory, argv)
    try:
        check_table_overrides(factory, argv)
    except ConfigError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    loopback_default()
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = StopRequest()
    node = None
    ex = None
    try:
        node = factory()
        ex = make_executor(poll_period_s=poll_period_s)
        ex.add_node(node)

        # the loop sees it once the executor's wait returns (at most STOP_POLL_S); the
        # EventsExecutor has no guard conditions to wake it sooner
        signal.signal(signal.SIGINT, stop)
        signal.signal(signal.SIGTERM, stop)
        node.declare_parameter("realtime_priority", 0, describe(
            "SCHED_FIFO priority of this node's process (1-99, as chrt -f); 0 = the normal scheduler",
            0, 99, integer=True))
        node.add_on_set_parameters_callback(_refuse_live_runner_parameters)
        check_overrides(node, argv)
        if hasattr(node, "start"):
            node.start()
        rt = set_realtime_priority(node.get_parameter("realtime_priority").value)
        if rt:
            node.get_logger().info(rt)
        while not stop.requested and rclpy.ok():
            ex.spin_once(timeout_sec=STOP_POLL_S)
    except ExternalShutdownException:
        pass   # the node shut the context down itself (the operator or player when done)
    except (ConfigError, ParameterException) as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    finally:
        watchdog = threading.Timer(TEARDOWN_LIMIT_S, _hung_teardown, args=(prog,))
        watchdog.daemon = True
        watchdog.start()
        if ex is not None:
            try:
                ex.shutdown(timeout_sec=1.0)
            except (InvalidHandle, _rclpy.RCLError):
                pass   # the context was shut down first (ExternalShutdownException): nothing left to wake
        if node is not None:
            if hasattr(node, "stop"):
                node.stop()
            wait_for_acks(node, ACK_LIMIT_S)
            node.destroy_node()
        rclpy.try_shutdown()
        # stopped: ignored from here on, or the interpreter's exit (which puts SIG_DFL back in place
        # of a Python handler) turns a late signal into a death by SIGINT, exit code -2
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        watchdog.cancel()
    return 1 if getattr(node, "failed", False) else 0


def wait_for_acks(node, limit_s: float) -> None:
    """Wait, at most ``limit_s`` in all, until every reliable reader has acknowledged what the node's
    publishers sent: destroyed at once, a writer takes its last samples with it (a plant's final
    /diagnostics, which a recording is checked against, missed the bag now and then)."""
    end = time.monotonic() + limit_s
    for pub in list(node.publishers):
        left = end - time.monotonic()
        if left <= 0.0:
            return
        try:
            pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9)))
        except (InvalidHandle, _rclpy.RCLError):
            return    # the context is already shut down: nothing more goes out


def _hung_teardown(prog: str) -> None:
    print(f"{prog}: the node's teardown still runs after {TEARDOWN_LIMIT_S:g} s: exiting (1)", file=sys.stderr, flush=True)
    os._exit(1)
