"""ROS 2 node: plays a recorded bag (rosbag2 directory, MCAP or sqlite3) with its original timing.

Messages are published as recorded (the CDR bytes, not re-serialised), paced by their log times
divided by ``rate``; ``topics`` (a regular expression) selects what is played, so the tuner can
replay only the operator's commands (``^/hydrodamp/operator/joy$``) into a live graph. With
``clock:=true`` it also publishes /clock with the bag's time for nodes run with use_sim_time.
``loop`` repeats; ``exit_when_done`` ends the process after the last message.

A bag's levers and pressures drive whatever listens: the player refuses to play into a graph where a
damping controller runs (a node named ``hydrodamp_controller``, checked for a second before the first message
and every 0.1 s while playing) and ends with exit 1, unless started with ``into_live_graph:=true``;
then it says so on /diagnostics (WARN) for as long as it plays.
"""
from __future__ import annotations

import math
import re
import threading
import time
from contextlib import ExitStack
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from hydrodamp_bags.reader import open_reader
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.ros_runtime import declare_table, describe, spin_node, stamp_of

from .recorder_node import message_class

PARAMETERS = (
    ("bag", "", describe("rosbag2 directory to play")),
    ("topics", ".*", describe("regular expression of the topics to play")),
    ("rate", 1.0, describe("playback speed: 1 = as recorded", 0.01, 100.0)),
    ("clock", False, describe("publish /clock with the bag's time (for use_sim_time)")),
    ("start_delay_s", 1.0, describe("wait before the first message (discovery)", 0.0, 60.0)),
    ("min_subscribers", 0, describe("then wait until every played topic has this many subscribers "
     "(0: do not wait)", 0, 100, 1, integer=True)),
    ("loop", False, describe("repeat the bag")),
    ("exit_when_done", True, describe("end the process after the last message (when not looping)")),
    ("into_live_graph", False, describe("play even while a damping controller runs in the graph (its levers and "
     "pressures then drive the controller, and the machine if it is on); said on /diagnostics",
                                        read_only=True)),
)
CONTROLLER_NODE = "hydrodamp_controller"
GRAPH_CHECK_S = 0.1       # s: how often the graph is looked at again while playing
# s the graph is watched, after the subscribers matched, before the first message: a node's name
# reaches the graph later than its endpoints do (in a cold fresh-clone run the player met the
# controller's name only after it had played for a second)
GRAPH_SETTLE_S = 1.0


class PlayerNode(Node):
    NODE_NAME = "hydrodamp_player"
    PARAMETERS = PARAMETERS

    def __init__(self, **node_kwargs) -> None:
        super().__init__(self.NODE_NAME, **node_kwargs)
        declare_table(self, PARAMETERS)
        gp = self.get_parameter
        self.bag = Path(gp("bag").value)
        self._bag = ExitStack()
        self.pattern = re.compile(gp("topics").value)
        self.rate, self.clock = gp("rate").value, gp("clock").value
        self.delay, self.loop, self.exit_when_done = gp("start_delay_s").value, gp("loop").value, gp("exit_when_done").value
        self.min_subscribers = gp("min_subscribers").value
        self.into_live_graph = gp("into_live_graph").value
        self.t_warned = -math.inf
        self.failed = False
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.reader = self._bag.enter_context(open_reader(self.bag))   # a damaged bag is refused here (exit 2)
        self.conns = [c for c in self.reader.connections if self.pattern.search(c.topic)]
        qos = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
        self.pubs = {}
        for c in self.conns:
            if c.topic not in self.pubs:
                self.pubs[c.topic] = self.create_publisher(message_class(c.msgtype), c.topic, qos)
        self.pub_clock = self.create_publisher(Clock, "/clock", 10) if self.clock else None
        self.played = 0
        self.done = threading.Event()
        self.running = threading.Event()
        self.thread = threading.Thread(target=self._play, name="player", daemon=True)
        self.get_logger().info(f"playing {len(self.pubs)} topics of {self.bag} at x{self.rate:g}")

    def start(self) -> None:
        self.running.set()
        self.thread.start()

    def stop(self) -> None:
        self.running.clear()
        if self.thread.is_alive():
            self.thread.join(2.0)
        try:
            self._bag.close()
        except ConfigError:
            pass     # a bag damaged past what was played: nothing more to read anyway

    def _play(self) -> None:
        time.sleep(self.delay)
        # a fixed delay is not always enough for discovery on a loaded machine: what was published
        # before a subscriber matched is lost
        while self.running.is_set() and any(pub.get_subscription_count() < self.min_subscribers
                                            for pub in self.pubs.values()):
            time.sleep(0.05)
        settle_end = time.monotonic() + GRAPH_SETTLE_S
        while self.running.is_set() and time.monotonic() < settle_end:
            if not self._graph_allows_playing():
                return
            time.sleep(GRAPH_CHECK_S)
        t_check = -GRAPH_CHECK_S
        while self.running.is_set():
            t_bag0 = t_wall0 = None
            for conn, t_ns, raw in self.reader.messages(connections=self.conns):
                if not self.running.is_set():
                    return
                if time.monotonic() - t_check >= GRAPH_CHECK_S:
                    t_check = time.monotonic()
                    if not self._graph_allows_playing():
                        return
                if t_bag0 is None:
                    t_bag0, t_wall0 = t_ns, time.monotonic()
                due = t_wall0 + (t_ns - t_bag0) * 1e-9 / self.rate
                wait = due - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                if self.pub_clock is not None:
                    self.pub_clock.publish(Clock(clock=stamp_of(t_ns * 1e-9)))
                self.pubs[conn.topic].publish(bytes(raw))      # the recorded CDR, as is
                self.played += 1
            if not self.loop:
                break
        self.done.set()
        if self.exit_when_done and not self.loop:
            self.get_logger().info(f"played {self.played} messages")
            rclpy.try_shutdown()


    def _graph_allows_playing(self) -> bool:
        """False (and the process ends, exit 1) when a controller runs and ``into_live_graph`` is off."""
        live = CONTROLLER_NODE in self.get_node_names()
        if not live:
            return True
        if self.into_live_graph and time.monotonic() - self.t_warned < 1.0:
            return True                      # said once a second, not at every look
        self.t_warned = time.monotonic()
        st = DiagnosticStatus(name="hydrodamp_player", hardware_id=str(self.bag), level=DiagnosticStatus.WARN)
        if self.into_live_graph:
            st.message = f"playing {self.bag.name} into a live graph: {CONTROLLER_NODE} takes its levers and pressures"
        else:
            st.level = DiagnosticStatus.ERROR
            st.message = (f"refused to play {self.bag.name}: {CONTROLLER_NODE} runs in this graph and would act on "
                          "the bag's levers and pressures (into_live_graph:=true to play anyway)")
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)
        if self.into_live_graph:
            return True
        self.get_logger().fatal(st.message)
        self.failed = True
        rclpy.try_shutdown()
        return False


def main(argv: list[str] | None = None) -> int:
    return spin_node(PlayerNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
