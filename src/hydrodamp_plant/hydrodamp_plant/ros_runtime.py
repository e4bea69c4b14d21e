"""What every hydrodamp node process shares: loopback default, QoS, parameter descriptors, stamps,
and a spin loop that ends cleanly on SIGINT/SIGTERM.

Lives in hydrodamp_plant because every other package already depends on it for the machine
description; it is the only module of the package besides the nodes that imports rclpy.
"""
from __future__ import annotations

import math
import os
import signal
import sys
import threading

# DDS stays on loopback unless the caller decides otherwise (workplace rule, see README).
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

import rclpy  # noqa: E402
from builtin_interfaces.msg import Time as TimeMsg  # noqa: E402
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult  # noqa: E402
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from rclpy.executors import ExternalShutdownException  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from .machine import ConfigError  # noqa: E402

SENSOR_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# What the publishers of the 500 Hz topics keep for reliable readers that fall behind: 0.5 s. A
# KEEP_LAST writer overwrites what a reader has not acknowledged yet; with 10 samples (20 ms) the
# 600 s recording bench lost 0.05 % of the sensor topics when the recorder's DDS threads, at normal
# priority, waited behind the two SCHED_FIFO processes.
SENSOR_PUB_QOS = QoSProfile(depth=250, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)

# Longest a stop request waits for the executor's wait to return (the Python-level signal handler
# only runs once the main thread is back in the interpreter).
STOP_POLL_S = 0.1


def describe(text: str, lo: float | None = None, hi: float | None = None, step: float = 0.0,
             integer: bool = False) -> ParameterDescriptor:
    d = ParameterDescriptor(description=text)
    if lo is not None:
        if integer:
            d.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi), step=int(step))]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=step)]
    return d


def stamp_of(seconds: float) -> TimeMsg:
    sec = math.floor(seconds)
    return TimeMsg(sec=int(sec), nanosec=int(round((seconds - sec) * 1e9)) % 1_000_000_000)


def seconds_of(stamp: TimeMsg) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def make_executor(kind: str | None = None, poll_period_s: float = 0.0):
    """'lean' (``lean_executor.LeanExecutor``, the default), 'single' (rclpy's
    SingleThreadedExecutor) or 'events' (rclpy's experimental C++ EventsExecutor), chosen by
    HYDRODAMP_EXECUTOR.

    Measured with plant, estimator and controller at 500 Hz on this 2-core machine
    (bench/loop_latency.py, 20 s): 'single' 65 / 71 / 60 % of a core, sample -> command p50 4.0 ms,
    p99 9.1 ms, 67 % of the samples reached the controller; 'lean' 48 / 52 / 43 %, p50 1.2 ms,
    p99 5.8 ms, 96 % (README: 60 s figures, and with the suite's SCHED_FIFO). The EventsExecutor is as cheap, but in test_estimator_node's bad-input test
    (bursts of samples from the test) the node published no diagnostics for seconds, and reported a
    state it had left (timers starved behind the subscriptions, as far as we can tell), and its
    spin() stalled after a few 500 Hz timer ticks: a staleness watchdog that can starve is not a
    safe default. The lean executor runs ready timers before any subscription; ``poll_period_s``
    is its minimum time between waits (for nodes that trade latency for CPU, see LeanExecutor)."""
    kind = kind or os.environ.get("HYDRODAMP_EXECUTOR", "lean")
    if kind == "lean":
        from .lean_executor import LeanExecutor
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


def _refuse_live_realtime_priority(params) -> SetParametersResult:
    if any(p.name == "realtime_priority" for p in params):
        return SetParametersResult(successful=False, reason="realtime_priority is read at start-up only")
    return SetParametersResult(successful=True)


def spin_node(factory, args=None, poll_period_s: float = 0.0) -> int:
    """Init, spin until SIGINT/SIGTERM or external shutdown, clean up. Returns a process exit code.

    rclpy's own SIGINT handling lets KeyboardInterrupt land anywhere, including inside the C++
    message conversion of ``take_message`` or numba's unpickler, where it surfaces as a RuntimeError
    or SystemError and the process exits 1 on a normal stop (seen in CI). Here the signal only sets
    a flag; the loop ends between callbacks and the node is torn down in order.
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()
    node = None
    try:
        node = factory()
        ex = make_executor(poll_period_s=poll_period_s)
        ex.add_node(node)

        def request_stop(signum, frame) -> None:
            # runs once the executor's wait returns (at most STOP_POLL_S); the EventsExecutor has
            # no guard conditions to wake it sooner
            stop.set()
        signal.signal(signal.SIGINT, request_stop)
        signal.signal(signal.SIGTERM, request_stop)
        node.declare_parameter("realtime_priority", 0, describe(
            "SCHED_FIFO priority of this node's process (1-99, as chrt -f); 0 = the normal scheduler",
            0, 99, integer=True))
        node.add_on_set_parameters_callback(_refuse_live_realtime_priority)
        if hasattr(node, "start"):
            node.start()
        rt = set_realtime_priority(node.get_parameter("realtime_priority").value)
        if rt:
            node.get_logger().info(rt)
        while not stop.is_set() and rclpy.ok():
            ex.spin_once(timeout_sec=STOP_POLL_S)
    except ExternalShutdownException:
        pass   # the node shut the context down itself (the operator or player when done)
    except ConfigError as e:
        if node is None:
            print(f"configuration refused: {e}", file=sys.stderr)
        return 2
    finally:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        if node is not None:
            if hasattr(node, "stop"):
                node.stop()
            node.destroy_node()
        rclpy.try_shutdown()
    return 1 if getattr(node, "failed", False) else 0
