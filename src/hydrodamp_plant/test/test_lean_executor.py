"""The suite's executor (lean_executor.LeanExecutor) in one process, in a context of its own:
services and clients, timers that a burst of messages does not starve, entities created while
spinning, the QoS-event waitables, and the poll period."""
import os
import threading
import time

import pytest

rclpy = pytest.importorskip("rclpy")
from rcl_interfaces.srv import SetParameters
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64

from hydrodamp_common.lean_executor import LeanExecutor

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(20 + os.getpid() % 70))


@pytest.fixture
def context():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)


def spin_until(ex, cond, timeout=5.0) -> bool:
    end = time.monotonic() + timeout
    while not cond() and time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    return cond()


def test_a_parameter_is_set_through_the_parameter_service(context):
    server = rclpy.create_node("lean_server", context=context)
    server.declare_parameter("gain", 0.0)
    client_node = rclpy.create_node("lean_client", context=context)
    ex = LeanExecutor(context=context)
    ex.add_node(server)
    ex.add_node(client_node)
    cli = client_node.create_client(SetParameters, "/lean_server/set_parameters")
    assert spin_until(ex, cli.service_is_ready)
    req = SetParameters.Request(parameters=[Parameter("gain", value=0.25).to_parameter_msg()])
    future = cli.call_async(req)
    ex.spin_until_future_complete(future, timeout_sec=5.0)
    assert future.done() and future.result().results[0].successful
    assert server.get_parameter("gain").value == 0.25


def test_a_timer_keeps_its_period_while_a_burst_is_drained(context):
    node = rclpy.create_node("lean_burst", context=context)
    got, ticks = [], []
    qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(Float64, "/lean/burst", lambda m: (got.append(m.data), time.sleep(2e-4)), qos)
    node.create_timer(0.02, lambda: ticks.append(time.monotonic()))
    pub_node = rclpy.create_node("lean_burst_pub", context=context)
    pub = pub_node.create_publisher(Float64, "/lean/burst", qos)
    ex = LeanExecutor(context=context)
    ex.add_node(node)
    assert spin_until(ex, lambda: pub.get_subscription_count() > 0)

    def burst():
        for i in range(3000):
            pub.publish(Float64(data=float(i)))
    th = threading.Thread(target=burst)
    ticks.clear()
    th.start()
    # 3000 callbacks of >= 0.2 ms each: >= 0.6 s of work queued faster than it is done
    assert spin_until(ex, lambda: len(got) == 3000, timeout=20.0)
    th.join()
    assert got == [float(i) for i in range(3000)]
    gaps = [b - a for a, b in zip(ticks, ticks[1:])]
    assert len(ticks) >= 20
    # an executor that drains the burst first starves the timer for the whole >= 0.6 s; 0.3 s leaves
    # room for the scheduler of a loaded 2-core machine (one run beside a busy probe saw 0.21 s)
    assert max(gaps) < 0.3, f"timer starved for {max(gaps) * 1e3:.0f} ms behind the burst"


def test_a_subscription_created_in_a_callback_is_served(context):
    node = rclpy.create_node("lean_late", context=context)
    got = []
    created = []

    def create_once():
        if not created:
            created.append(node.create_subscription(Float64, "/lean/late", lambda m: got.append(m.data), 10))
    node.create_timer(0.05, create_once)
    pub = node.create_publisher(Float64, "/lean/late", 10)
    ex = LeanExecutor(context=context)
    ex.add_node(node)
    assert spin_until(ex, lambda: bool(created) and pub.get_subscription_count() > 0)
    end = time.monotonic() + 5.0
    while len(got) < 5 and time.monotonic() < end:
        pub.publish(Float64(data=1.5))
        ex.spin_once(timeout_sec=0.02)
    assert len(got) >= 5 and set(got) == {1.5}


def test_an_incompatible_qos_event_reaches_its_callback(context):
    node = rclpy.create_node("lean_qos", context=context)
    events = []
    node.create_subscription(Float64, "/lean/qos", lambda m: None,
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
                             event_callbacks=SubscriptionEventCallbacks(incompatible_qos=events.append))
    node.create_publisher(Float64, "/lean/qos", QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    ex = LeanExecutor(context=context, waitable_period_s=0.1)
    ex.add_node(node)
    assert spin_until(ex, lambda: bool(events))
    assert events[0].total_count >= 1


def test_the_poll_period_takes_the_backlog_in_few_wakes(context):
    node = rclpy.create_node("lean_poll", context=context)
    got = []
    node.create_subscription(Float64, "/lean/poll", lambda m: got.append(m.data), QoSProfile(depth=1000))
    pub_node = rclpy.create_node("lean_poll_pub", context=context)
    pub = pub_node.create_publisher(Float64, "/lean/poll", QoSProfile(depth=1000))
    ex = LeanExecutor(context=context, poll_period_s=0.02, max_batch=1000)
    ex.add_node(node)
    assert spin_until(ex, lambda: pub.get_subscription_count() > 0)
    stop = threading.Event()

    def publish_at_500_hz():
        i = 0
        while not stop.is_set():
            pub.publish(Float64(data=float(i)))
            i += 1
            time.sleep(0.002)
    th = threading.Thread(target=publish_at_500_hz)
    th.start()
    try:
        got.clear()
        t0, wakes = time.monotonic(), 0
        while time.monotonic() - t0 < 1.0:
            ex.spin_once(timeout_sec=0.1)
            wakes += 1
    finally:
        stop.set()
        th.join()
    assert len(got) > 200                 # the publisher's thread gets a few hundred out in 1 s
    assert wakes <= 1.0 / 0.02 + 5, f"{wakes} waits in 1 s with a 20 ms poll period"
    assert got == sorted(got) and len(set(got)) == len(got)


def test_a_subscription_that_destroys_itself_mid_burst_ends_cleanly(context):
    node = rclpy.create_node("lean_self_destroy", context=context)
    got = []
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    holder = []

    def once(m):
        got.append(m.data)
        node.destroy_subscription(holder[0])
    holder.append(node.create_subscription(Float64, "/lean/once", once, qos))
    pub = node.create_publisher(Float64, "/lean/once", qos)
    ex = LeanExecutor(context=context)
    ex.add_node(node)
    assert spin_until(ex, lambda: pub.get_subscription_count() > 0)
    for i in range(20):
        pub.publish(Float64(data=float(i)))
    time.sleep(0.2)
    for _ in range(10):
        ex.spin_once(timeout_sec=0.02)
    assert got == [0.0]
    assert not list(node.subscriptions)
