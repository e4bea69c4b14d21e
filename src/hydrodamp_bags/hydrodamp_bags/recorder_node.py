"""ROS 2 node: records every topic of the suite to a rosbag2 directory with MCAP storage.

Topics matching ``topics`` (a regular expression; by default all of /hydrodamp/**, /diagnostics and
/clock) are discovered at start and every ``discovery_period_s`` after, and subscribed raw (the CDR
bytes, no deserialisation) with a deep reliable queue, matching a publisher's transient-local
durability where it offers one. Callbacks only hand the bytes to :class:`BagWriter`'s queue; the
receive time is the message's log time, as rosbag2's recorder does: DDS's receive stamp (the
system clock), or on /clock the node's clock when the callback runs - one clock either way, never
going back on a topic. SIGINT and SIGTERM close the bag; after a SIGKILL ``bag_recover BAG`` makes a
readable bag of what was flushed (and fsynced: :mod:`writer`). Dropped messages (the writer's
queue full) are counted on /diagnostics, and so are the messages DDS lost before the recorder took
them (a subscription's ``reader_depth`` overflowed while the recorder was starved; counted from the
writers' sequence numbers, :mod:`dds_losses`); either is a WARN and is said again when the bag closes. A writer that fails (disk full,
an I/O error) is an ERROR on /diagnostics within ``WRITER_CHECK_S`` and ends the recorder: one line,
exit 1.

Message types are resolved only from the standard message packages (``MESSAGE_PACKAGES``): a peer on
the DDS domain must not make the recorder import a module of its choosing. A topic of another type is
not recorded (rclpy cannot subscribe, even raw, without the type's support library) and is named on
/diagnostics (``not_recorded``).
"""
from __future__ import annotations

import importlib
import re
import sys
import time
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hydrodamp_common.errors import BagError
from hydrodamp_common.ros_runtime import declare_table, describe, spin_node

from .dds_losses import DdsLosses
from .writer import BagWriter, offered_qos

DEFAULT_TOPICS = r"^/hydrodamp/.*|^/diagnostics$|^/clock$"
WRITER_CHECK_S = 0.1      # s: how soon a failed writer is reported and ends the recorder
# the message packages of ros-jazzy-common-interfaces and rclpy's own that the suite's topics use
MESSAGE_PACKAGES = frozenset({"std_msgs", "sensor_msgs", "geometry_msgs", "diagnostic_msgs", "rosgraph_msgs",
                              "builtin_interfaces", "rcl_interfaces", "nav_msgs", "trajectory_msgs",
                              "visualization_msgs", "shape_msgs", "stereo_msgs", "actionlib_msgs", "std_srvs"})
_TYPE_NAME = re.compile(r"[a-z][a-z0-9_]*/msg/[A-Z][A-Za-z0-9]*")


def message_class(type_name: str):
    """'sensor_msgs/msg/FluidPressure' -> the rclpy message class.

    Raises:
        ValueError: not a message type of the allowed packages (nothing is imported then)."""
    if not _TYPE_NAME.fullmatch(type_name) or type_name.split("/")[0] not in MESSAGE_PACKAGES:
        raise ValueError(f"{type_name}: not a message type of the allowed packages")
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


PARAMETERS = (
    ("output", "", describe("bag directory to create; empty = out/bags/<date-time>")),
    ("topics", DEFAULT_TOPICS, describe("regular expression of the topics to record")),
    ("discovery_period_s", 0.5, describe("how often new topics are looked for", 0.05, 60.0)),
    ("reader_depth", 1000, describe("messages each topic's subscription holds until the recorder takes them; "
     "DDS drops the oldest beyond (counted as lost)", 10, 1_000_000, integer=True)),
    ("queue_size", 200000, describe("messages waiting for the writer before new ones are dropped",
     1000, 10_000_000, integer=True)),
    ("flush_period_s", 1.0, describe("close the MCAP chunk and flush this often (what a SIGKILL can lose)", 0.1, 60.0)),
    ("split_seconds", 0.0, describe("start a new bag after this long; 0 = never", 0.0, 1e6)),
    ("split_mb", 0.0, describe("start a new bag after this size; 0 = never", 0.0, 1e6)),
)


class RecorderNode(Node):
    NODE_NAME = "hydrodamp_recorder"
    PARAMETERS = PARAMETERS

    def __init__(self, **node_kwargs) -> None:
        super().__init__(self.NODE_NAME, **node_kwargs)
        declare_table(self, PARAMETERS)
        gp = self.get_parameter
        out = gp("output").value or str(Path("out") / "bags" / time.strftime("%Y%m%d-%H%M%S"))
        self.pattern = re.compile(gp("topics").value)
        self.writer = BagWriter(out, queue_size=gp("queue_size").value, flush_period_s=gp("flush_period_s").value,
                                split_seconds=gp("split_seconds").value, split_bytes=int(gp("split_mb").value * 2**20))
        self.subs: dict[str, object] = {}
        self.reader_depth = gp("reader_depth").value
        self.received = 0
        self.losses = DdsLosses()
        self.sim_time = bool(self.get_parameter("use_sim_time").value)
        self.last_log_ns: dict[str, int] = {}
        self.not_recorded: list[str] = []
        self.failed = False
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.discover()
        self.create_timer(gp("discovery_period_s").value, self.discover)
        self.create_timer(WRITER_CHECK_S, self.check_writer)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f"recording {self.pattern.pattern!r} to {out}")

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if self.subs.get(topic) is not None:
                self.losses.writers(topic, self.count_publishers(topic))
            if topic in self.subs or not self.pattern.search(topic) or len(types) != 1:
                continue
            try:
                cls = message_class(types[0])
            except (ImportError, AttributeError, ValueError) as e:
                self.get_logger().warning(f"{topic}: not recorded ({e})")
                self.subs[topic] = None
                self.not_recorded.append(f"{topic} ({types[0]})")
                continue
            latched = any(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                          for i in self.get_publishers_info_by_topic(topic))
            qos = QoSProfile(depth=self.reader_depth, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self.writer.add_topic(topic, types[0], offered_qos(transient_local=latched))
            self.losses.writers(topic, self.count_publishers(topic))
            self.subs[topic] = self.create_subscription(
                cls, topic, lambda data, info, t=topic: self.on_message(t, data, info), qos, raw=True)

    def on_message(self, topic: str, data: bytes, info: dict) -> None:
        """Logged at its receive time on one clock: DDS's receive stamp (the system clock, the node's
        clock) or, on /clock, the node's simulated clock as the callback runs (the wall-clock delay
        since DDS received it belongs to another clock: subtracting it made the log times go back
        hundreds of times per topic); never before the topic's last (a sample the executor took
        late is logged with the one before it)."""
        self.received += 1
        self.losses.received(topic, info.get("publication_sequence_number"))
        t = self.get_clock().now().nanoseconds if self.sim_time else info["received_timestamp"]
        # before the first /clock the node clock reads 0: what arrives then is logged at 0, the
        # start of the simulation (negative times cannot be stored)
        t = max(t, self.last_log_ns.get(topic, 0), 0)
        self.last_log_ns[topic] = t
        self.writer.write(topic, t, data)

    def check_writer(self) -> None:
        """A failed writer ends the recording at once, loudly: nothing more it receives is kept."""
        if self.writer.error is None or self.failed:
            return
        self.failed = True
        self.publish_diagnostics()
        self.get_logger().fatal(f"bag writer failed, recording stopped: {self.writer.error!r}")
        rclpy.try_shutdown()

    def stop(self) -> None:
        try:
            stats = self.writer.close()
        except BagError as e:
            self.failed = True
            print(f"recorder: {e}", file=sys.stderr, flush=True)
            return
        self.get_logger().info(f"closed {', '.join(stats.bags)}: {stats.written} messages, {stats.dropped} dropped, "
                               f"{self.losses.total} lost in DDS")
        if self.losses.total:     # said where the engineer looks when the recording ends, not only in the log
            print(f"recorder: {self.losses.total} messages lost before the recorder took them "
                  f"({self.lost_topics()}): raise reader_depth or give the recorder more CPU", file=sys.stderr, flush=True)

    def lost_topics(self) -> str:
        return ", ".join(f"{t}: {n}" for t, n in self.losses.by_topic().items())

    def publish_diagnostics(self) -> None:
        s = self.writer.stats
        st = DiagnosticStatus(name="hydrodamp_recorder", hardware_id=s.bags[-1] if s.bags else "")
        lost = self.losses.total
        st.level = DiagnosticStatus.WARN if s.dropped or lost else DiagnosticStatus.OK
        st.message = "; ".join([f"{s.dropped} messages dropped"] * bool(s.dropped)
                               + [f"{lost} messages lost in DDS before the recorder took them"] * bool(lost)) or "recording"
        if self.writer.error is not None:
            st.level = DiagnosticStatus.ERROR
            st.message = f"bag writer failed, recording stopped: {self.writer.error!r}"
        vals = {"topics": str(sum(1 for v in self.subs.values() if v is not None)), "received": str(self.received),
                "written": str(s.written), "dropped": str(s.dropped), "lost": str(lost), "lost_topics": self.lost_topics(),
                "unchecked_topics": ", ".join(self.losses.unchecked()),
                "queued": str(self.writer.queued),
                "bag": s.bags[-1] if s.bags else "", "not_recorded": ", ".join(self.not_recorded)}
        st.values = [KeyValue(key=k, value=v) for k, v in vals.items()]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


# The recorder needs no low latency: it waits for new messages at most every 5 ms and takes each
# topic's backlog at once (its queues hold 2 s). With one wake per message it took 40 % of a core
# with the whole suite running (bench/record_throughput.py); the log time stays the receive time
# of each message (its MessageInfo), not the time of the wake.
POLL_PERIOD_S = 0.005


def main(argv: list[str] | None = None) -> int:
    return spin_node(RecorderNode, argv, poll_period_s=POLL_PERIOD_S)


if __name__ == "__main__":
    raise SystemExit(main())
