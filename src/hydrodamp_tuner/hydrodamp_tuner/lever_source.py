"""The live tuner's lever: an episode's lever profile played on ``/hydrodamp/tuner/joy`` at 100 Hz.

The lever is played from its own thread on absolute deadlines, an episode starting on one, each
sample the profile at the sample's own time. From an executor timer, in the process that also takes
the targets' 1000 messages/s, the excavator's one-second lowering before a stop lasted 1.000-1.105 s
(bag stamps), and 10 ms of motion moves its final angle by 0.15 deg, half the stop cost's tolerance.
With ``--hold-enable`` (the simulator) the same thread holds the dead-man.
"""
from __future__ import annotations

import math
import threading
import time
import traceback
from typing import Callable

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import Joy
from std_msgs.msg import Bool

from hydrodamp_common.errors import TuningError
from hydrodamp_common.topics import TUNER_JOY, TUNING_ENABLE

LEVER_PERIOD_S = 0.01
LEVER_OVERRUN = 10            # periods late: the missed deadlines are skipped (on the same grid)


class LeverSource:
    """Publishes the lever of the profile given to :meth:`play` (zero without one, once it has run
    out, while ``aborted`` is set or the enable is released)."""

    def __init__(self, node: Node, names: list[str], now: Callable[[], float], enabled: Callable[[], bool],
                 aborted: threading.Event, sim_time: bool, hold_enable: bool, log):
        self.node, self.names, self.now, self.enabled, self.aborted = node, names, now, enabled, aborted
        self.sim_time, self.log = sim_time, log
        self.pub = node.create_publisher(Joy, TUNER_JOY.pattern, 10)
        self.pub_enable = node.create_publisher(Bool, TUNING_ENABLE.pattern, 10) if hold_enable else None
        self.lock = threading.Lock()
        self.profile = None
        self.pending = None                      # the profile the next deadline starts
        self.t_start = 0.0                       # the deadline the profile started on (now())
        self.stop = threading.Event()
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._loop, name="tuner_lever", daemon=True)

    def start(self) -> None:
        """Start the thread: once the node is whole (under load a constructor took longer than a
        period, and a first sample that met a tuner without its publishers killed the thread)."""
        self.thread.start()

    def play(self, profile) -> None:
        """The profile starts on the next deadline."""
        with self.lock:
            self.pending = profile

    def halt(self) -> None:
        with self.lock:
            self.profile = self.pending = None

    def check(self) -> None:
        """Raises TuningError if the thread has died: without it no lever and, with ``--hold-enable``,
        no enable reaches the controller, and every wait would run to its timeout."""
        if not self.thread.is_alive() and not self.stop.is_set():
            raise TuningError(f"the lever thread ({TUNER_JOY.pattern}) failed: {self.error!r}")

    def close(self) -> None:
        """Stop the thread (before the node is destroyed)."""
        self.stop.set()
        self.thread.join(timeout=1.0)

    def _loop(self) -> None:
        """:meth:`publish` on a grid of absolute deadlines of ``now`` (on /clock polled: simulated
        time runs at the graph's pace). A new episode starts on a deadline, so the profile's edges,
        at multiples of the period, fall on deadlines; a late wake-up publishes the profile at its
        own time, and missed deadlines are skipped on the same grid."""
        next_t = self.now()
        while not self.stop.is_set():
            next_t += LEVER_PERIOD_S
            delay = next_t - self.now()
            if self.sim_time:
                while delay > 0.0 and not self.stop.is_set():
                    time.sleep(min(delay, 5e-4))
                    delay = next_t - self.now()
            elif delay > 0.0:
                time.sleep(delay)
            if delay < -LEVER_OVERRUN * LEVER_PERIOD_S:
                next_t += LEVER_PERIOD_S * math.floor(-delay / LEVER_PERIOD_S)
            try:
                self.publish(next_t)
            except Exception as e:
                if not rclpy.ok():      # the context shutting down under the thread
                    return
                self.error = e          # the tuning thread raises it (check), not waits on
                traceback.print_exc(file=self.log)
                return

    def publish(self, deadline: float) -> None:
        if self.pub_enable is not None:
            self.pub_enable.publish(Bool(data=True))
        msg = Joy()
        msg.header.stamp = self.node.get_clock().now().to_msg()
        with self.lock:
            if self.pending is not None:            # the episode starts on this deadline
                self.profile, self.t_start, self.pending = self.pending, deadline, None
            prof, t = self.profile, self.now() - self.t_start
        if prof is None or self.aborted.is_set() or t > prof.duration or not self.enabled():
            msg.axes = [0.0] * len(self.names)
        else:
            msg.axes = [float(c) for c in prof.command(t, self.names)]
        self.pub.publish(msg)
