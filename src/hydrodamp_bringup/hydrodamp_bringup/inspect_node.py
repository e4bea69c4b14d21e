"""``hydrodamp inspect``: a live view of the running suite, for commissioning without ros2cli.

Every topic under ``/hydrodamp`` (found as the nodes come up) with its type, rate and the age of its
last message; per section of the machine the workport pressures, the operator's lever, the valve
command and the correction (command - lever), the controller supervisor's mode, table, gains and
reason; the load estimate; and the last ``/diagnostics`` status of every node. The screen refreshes
in place once a second until Ctrl-C; ``--once`` listens ``--wait-s`` and prints one plain snapshot.

DDS stays on loopback unless the environment says otherwise (ROS_AUTOMATIC_DISCOVERY_RANGE).

    hydrodamp inspect [--machine crane] [--once [--wait-s 3]]
"""
from __future__ import annotations

import sys
import time

from hydrodamp_common import cli
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.dds import loopback_default
from hydrodamp_common.description import load_machine
from hydrodamp_common.topics import ESTIMATOR_LOAD, NAMESPACE, OPERATOR_JOY, VALVE_COMMAND

from .inspect_view import TopicStats, View, render

CLEAR = "\x1b[H\x1b[2J"


def run_view(view: View, once: bool, wait_s: float, period_s: float = 1.0, out=sys.stdout) -> int:
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message

    from hydrodamp_bags.recorder_node import message_class

    rclpy.init()
    node = Node("hydrodamp_inspect")
    # best effort matches every publisher (reliable ones too) and never holds a writer back
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
    subs = {}
    decoders = {}
    names = set(view.sections)

    def handler(topic: str, cls):
        def on_raw(raw: bytes) -> None:
            view.topics[topic].arrived(time.monotonic())
            dec = decoders.get(topic)
            if dec is not None:
                dec(deserialize_message(raw, cls))
        return on_raw

    def decoder(topic: str):
        parts = topic.strip("/").split("/")
        if len(parts) == 4 and parts[0] == "hydrodamp" and parts[2] == "pressure" and parts[1] in names:
            return lambda m, s=parts[1], side=parts[3]: view.on_pressure(s, side, m.fluid_pressure)
        if topic == OPERATOR_JOY.pattern:
            return lambda m: view.on_joy(m.axes)
        if topic == VALVE_COMMAND.pattern:
            return lambda m: view.on_command(m.data)
        if topic == ESTIMATOR_LOAD.pattern:
            return lambda m: setattr(view, "load_kg", m.data)
        return None

    def on_diag(msg) -> None:
        for st in msg.status:
            view.on_diagnostic(st.name, int.from_bytes(st.level, "little") if isinstance(st.level, bytes) else int(st.level),
                               st.message, {kv.key: kv.value for kv in st.values})

    from diagnostic_msgs.msg import DiagnosticArray
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 50)

    def discover() -> None:
        for topic, types in node.get_topic_names_and_types():
            if topic in subs or not topic.startswith(NAMESPACE + "/") or len(types) != 1:
                continue
            try:
                cls = message_class(types[0])
            except (ImportError, AttributeError, ValueError):
                subs[topic] = None
                continue
            view.topics[topic] = TopicStats(types[0].replace("/msg/", "/"))
            decoders[topic] = decoder(topic)
            subs[topic] = node.create_subscription(cls, topic, handler(topic, cls), qos, raw=True)

    try:
        end = time.monotonic() + wait_s
        next_draw = time.monotonic()
        while True:
            discover()
            rclpy.spin_once(node, timeout_sec=0.02)
            now = time.monotonic()
            if once:
                if now >= end:
                    print(render(view, now), file=out)
                    return 0
            elif now >= next_draw:
                print(CLEAR + render(view, now), file=out, flush=True)
                next_draw = now + period_s
    except KeyboardInterrupt:
        return 0
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp inspect", __doc__)
    ap.add_argument("--machine", default="crane", help="machine description (its sections): a name in config/ or a path")
    ap.add_argument("--once", action="store_true", help="print one snapshot after --wait-s and exit")
    ap.add_argument("--wait-s", type=float, default=3.0, help="--once: how long to listen first")
    a = ap.parse_args(argv)

    def body() -> int:
        machine = load_machine(resolve_config(a.machine))
        loopback_default()
        return run_view(View(machine.name, machine.section_names), a.once, a.wait_s)
    return cli.run("hydrodamp inspect", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
