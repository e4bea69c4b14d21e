"""A single-threaded rclpy executor that serves a 500 Hz node without the stock executor's per-message cost.

rclpy's SingleThreadedExecutor runs one callback per ``spin_once`` and, for each, creates a timeout
timer, builds a new wait set from every entity of every node and wraps the callback in a Task
coroutine: about 100 us per message on this machine, which with four 500 Hz processes of the crane
suite is more than the two cores have. The C++ EventsExecutor is cheap, but its timers
starved behind bursts of subscription events in our tests, and a staleness watchdog that can starve
is no safe default.

This executor keeps the stock one's semantics for everything the suite's nodes use and changes how
work is fetched:

- the entities of the nodes are gathered once and again only after ``wake()`` (rclpy wakes the
  executor whenever a node creates or destroys an entity, and when a node is added); one wait set is
  kept and refilled (``clear_entities`` + add); ``wait`` takes the timeout itself (no timeout timer);
- waitables (the QoS-event handlers rclpy attaches to every publisher and subscription, about two
  per topic) join the wait only every ``waitable_period_s``: their events stay latched in rcl, so an
  incompatible-QoS warning comes at most that late, and the 500 Hz wakes do not pay for ~30 Python
  ``is_ready`` calls each;
- after a wait, *all* ready work is done in a fixed order: timers first (a watchdog never waits
  behind a burst), then services and clients, then every ready subscription drained of up to
  ``max_batch`` messages (a subscription that keeps up at 500 Hz then costs one wait per burst,
  not one per message), then waitables (QoS events) and guard conditions;
- optionally (``poll_period_s``) waits no more often than that: a node that needs no low latency
  (the recorder) then takes each topic's whole backlog in one wake instead of one message per wake;
  its queues must hold a period's messages, and its timers run up to a period late;
- callbacks are called directly, not through Task coroutines. A callback that returns a coroutine,
  waitables' ``execute`` coroutines and ``create_task`` work run as rclpy Tasks at the end of the
  same call, as the stock executor would run them.

Callback groups are not consulted: in one thread every callback is mutually exclusive anyway.
Entities are not held (``with handle``) across the wait as the stock executor does: the suite's
nodes create and destroy entities only in callbacks of this executor's thread or while it is not
spinning, and each such change wakes the executor, which gathers the entities again before it waits.
"""
from __future__ import annotations

import inspect
import time
from typing import Optional, Union

from rclpy.exceptions import InvalidHandle
from rclpy.executors import Executor, ExternalShutdownException, TimeoutObject
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.subscription import Subscription
from rclpy.utilities import timeout_sec_to_nsec
from rclpy.waitable import NumberOfEntities


class LeanExecutor(Executor):
    """Drop-in for SingleThreadedExecutor in the suite's node processes (see module docstring)."""

    def __init__(self, *, context=None, max_batch: int = 64, waitable_period_s: float = 0.1,
                 poll_period_s: float = 0.0) -> None:
        super().__init__(context=context)
        self._max_batch = max_batch
        self._poll_period_s = poll_period_s
        self._last_wake = 0.0
        self._waitable_period_s = waitable_period_s
        self._next_waitables = 0.0
        self._changed = True
        self._wait_sets: dict[tuple[int, ...], object] = {}

    def wake(self) -> None:
        self._changed = True
        super().wake()

    def spin_once(self, timeout_sec: Optional[float] = None) -> None:
        self._spin_once_impl(timeout_sec)

    def spin_once_until_future_complete(self, future, timeout_sec: Optional[Union[float, TimeoutObject]] = None) -> None:
        self._spin_once_impl(timeout_sec)

    # -- the entities, gathered when they change -------------------------------------------------------

    def _gather(self) -> None:
        self._changed = False
        subs, timers, services, clients, waitables = [], [], [], [], []
        guards = [g for g in (self._guard, self._sigint_gc) if g is not None]
        for node in self.get_nodes():
            subs.extend(node.subscriptions)
            timers.extend(node.timers)
            services.extend(node.services)
            clients.extend(node.clients)
            waitables.extend(node.waitables)
            guards.extend(node.guards)
        self._subs = {s.handle.pointer: s for s in subs}
        self._timers = {t.handle.pointer: t for t in timers}
        self._services = {s.handle.pointer: s for s in services}
        self._clients = {c.handle.pointer: c for c in clients}
        self._guards = {g.handle.pointer: g for g in guards}
        self._waitables = waitables
        count = NumberOfEntities(len(subs), len(guards), len(timers), len(clients), len(services))
        plain = (count.num_subscriptions, count.num_guard_conditions, count.num_timers,
                 count.num_clients, count.num_services, count.num_events)
        for w in waitables:
            count += w.get_num_entities()
        full = (count.num_subscriptions, count.num_guard_conditions, count.num_timers,
                count.num_clients, count.num_services, count.num_events)
        self._sizes = {False: plain, True: full}   # wait-set sizes without and with the waitables

    def _wait_set(self, with_waitables: bool):
        sizes = self._sizes[with_waitables]
        ws = self._wait_sets.get(sizes)
        if ws is None:
            ws = self._wait_sets[sizes] = _rclpy.WaitSet(*sizes, self._context.handle)
        ws.clear_entities()
        for s in self._subs.values():
            ws.add_subscription(s.handle)
        for c in self._clients.values():
            ws.add_client(c.handle)
        for s in self._services.values():
            ws.add_service(s.handle)
        for t in self._timers.values():
            ws.add_timer(t.handle)
        for g in self._guards.values():
            ws.add_guard_condition(g.handle)
        if with_waitables:
            for w in self._waitables:
                w.add_to_wait_set(ws)
        return ws

    # -- one wait and everything it found ready ------------------------------------------------------

    def _spin_once_impl(self, timeout_sec) -> None:
        if self._is_shutdown:
            return
        if isinstance(timeout_sec, TimeoutObject):
            timeout_sec = timeout_sec.timeout
        if self._changed:
            self._gather()
        now = time.monotonic()
        if self._poll_period_s > 0.0 and now - self._last_wake < self._poll_period_s:
            time.sleep(self._poll_period_s - (now - self._last_wake))
            now = time.monotonic()
        with_waitables = bool(self._waitables) and now >= self._next_waitables
        if with_waitables:
            self._next_waitables = now + self._waitable_period_s
            timeout_ns = timeout_sec_to_nsec(timeout_sec)
        else:   # wake in time for the next look at the waitables
            t = self._next_waitables - now
            timeout_ns = timeout_sec_to_nsec(t if timeout_sec is None or timeout_sec < 0 else min(t, timeout_sec))
        try:
            ws = self._wait_set(with_waitables)
        except InvalidHandle:   # an entity went away since the gather: gather again next time
            self._changed = True
            return
        ws.wait(timeout_ns)
        self._last_wake = time.monotonic()
        if self._is_shutdown:
            return
        if not self._context.ok():
            raise ExternalShutdownException()

        self._dispatch(ws, with_waitables)
        self._run_tasks()

    def _dispatch(self, ws, with_waitables: bool) -> None:
        """Everything the wait found ready, in the order of the module docstring. A callback that
        creates or destroys an entity wakes the executor (``_changed``): the tables are stale
        then, so the rest waits for the next call (still ready in rcl: nothing is lost)."""
        for p in ws.get_ready_entities('timer'):
            t = self._timers.get(p)
            if t is not None and t.handle.is_timer_ready():
                t.handle.call_timer()
                self._call(t.callback)
                if self._changed:
                    return
        for p in ws.get_ready_entities('service'):
            s = self._services.get(p)
            if s is not None:
                request, header = s.handle.service_take_request(s.srv_type.Request)
                if header is not None:
                    s.send_response(s.callback(request, s.srv_type.Response()), header)
        for p in ws.get_ready_entities('client'):
            c = self._clients.get(p)
            if c is not None:
                self._deliver_response(c)
        for p in ws.get_ready_entities('subscription'):
            s = self._subs.get(p)
            if s is not None:
                self._drain(s)
                if self._changed:
                    return
        if with_waitables:
            for w in self._waitables:
                if w.is_ready(ws):
                    self.create_task(w.execute, w.take_data())
        for p in ws.get_ready_entities('guard_condition'):
            g = self._guards.get(p)
            if g is not None and g.callback is not None:
                self._call(g.callback)

    def _drain(self, sub) -> None:
        message_only = sub._callback_type is Subscription.CallbackType.MessageOnly
        for _ in range(self._max_batch):
            taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                return
            if message_only:
                self._call(sub.callback, taken[0])
            else:
                self._call(sub.callback, *taken)
            if self._changed:
                return      # the callback created or destroyed an entity (maybe this one)

    def _deliver_response(self, client) -> None:
        header, response = client.handle.take_response(client.srv_type.Response)
        if header is None:
            return
        try:
            future = client.get_pending_request(header.request_id.sequence_number)
        except KeyError:
            return   # the request was cancelled
        future._set_executor(self)
        future.set_result(response)

    def _call(self, callback, *args) -> None:
        result = callback(*args)
        if inspect.iscoroutine(result):
            self.create_task(result)

    def _run_tasks(self) -> None:
        """Run the Tasks that create_task, futures' done callbacks and async callbacks left."""
        with self._tasks_lock:
            if not self._tasks:
                return
            tasks = list(self._tasks)
        for task, _, _ in tasks:
            if not task.executing() and not task.done():
                task()
                if task.exception() is not None:
                    raise task.exception()
        with self._tasks_lock:
            self._tasks = [t for t in self._tasks if not t[0].done() and not t[0].cancelled()]
