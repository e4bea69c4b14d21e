"""A suite of nodes as separate processes: what to start (a suite file), starting, watching, stopping.

Every node runs in its own process group with DDS on loopback by default
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST unless the caller's environment says otherwise); its output
is forwarded line by line prefixed with its name. No process is left behind: each is waited for,
and on Linux each gets SIGINT when the launcher itself dies (killed, SIGKILL included): a node of its
own process group outlives a killed launcher otherwise, and a plant or controller left running keeps
publishing into the next session on the same domain.
Used by ``hydrodamp launch`` (:mod:`launcher`) and the demo.
"""
from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from hydrodamp_common.config_files import read_yaml, resolve_config
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.stop_request import StopRequest
from hydrodamp_common.strict_keys import VALUE, Each, Keys, ListOf, check_keys


@dataclass
class NodeSpec:
    name: str
    module: str
    params: dict = field(default_factory=dict)
    enabled: bool = True

    def command(self) -> list[str]:
        args = [sys.executable, "-m", self.module, "--ros-args"]
        for k, v in self.params.items():
            if isinstance(v, bool):
                v = "true" if v else "false"
            elif isinstance(v, (list, tuple)):
                v = "[" + ",".join(str(x) for x in v) + "]"
            args += ["-p", f"{k}:={v}"]
        return args


def executable_of(module: str) -> tuple[str, str]:
    """(package, console script) that runs ``module``'s ``main``: what ``ros2 run`` and a launch
    file's Node need for a suite file's node."""
    from importlib.metadata import entry_points
    for ep in entry_points(group="console_scripts"):
        if ep.value == f"{module}:main":
            return module.split(".")[0], ep.name
    raise ConfigError("module", module, "no console script of the suite runs it (see the packages' setup.py)")


SUITE_KEYS = Keys({"nodes": ListOf(Keys({"name": VALUE, "module": VALUE, "params": Each(VALUE, "parameter"),
                                          "enabled": VALUE},
                                         {"name": "the node's name in the suite (-p name.param:=...)",
                                          "module": "the node's Python module (python -m)",
                                          "params": "its ROS parameters (checked by the node's own ranges)",
                                          "enabled": "false: listed, not started"}))},
                  {"nodes": "the nodes the launcher starts, in this order"})


def load_suite(path: str | Path) -> list[NodeSpec]:
    """A suite file, by path or by name in config/ (``suite_wheel_loader``)."""
    path = resolve_config(str(path))
    data = read_yaml(path)
    check_keys(data, SUITE_KEYS, str(path))
    nodes = data.get("nodes")
    if not isinstance(nodes, list) or not nodes:
        raise ConfigError("nodes", nodes, "must be a list of nodes", str(path))
    out, seen = [], set()
    for i, n in enumerate(nodes):
        if not isinstance(n, dict) or not isinstance(n.get("name"), str) or not isinstance(n.get("module"), str):
            raise ConfigError(f"nodes[{i}]", n, "needs a name and a module", str(path))
        if n["name"] in seen:
            raise ConfigError(f"nodes[{i}].name", n["name"], "used twice", str(path))
        seen.add(n["name"])
        params = n.get("params") or {}
        if not isinstance(params, dict):
            raise ConfigError(f"nodes[{i}].params", params, "must be a mapping", str(path))
        out.append(NodeSpec(n["name"], n["module"], dict(params), bool(n.get("enabled", True))))
    return out


PR_SET_PDEATHSIG = 1        # linux/prctl.h


def dies_with_this_process() -> Callable[[], None] | None:
    """A ``preexec_fn`` that has the child get SIGINT (its clean stop: the recorder closes its bag)
    when the process that starts it dies (prctl PR_SET_PDEATHSIG), or None off Linux. The signal
    follows the starting *thread*: start children from the thread that lives as long as they do."""
    if not sys.platform.startswith("linux"):
        return None
    prctl = ctypes.CDLL(None, use_errno=True).prctl       # loaded here: the child only calls it
    parent = os.getpid()

    def preexec() -> None:
        prctl(PR_SET_PDEATHSIG, int(signal.SIGINT))
        if os.getppid() != parent:        # the parent died before the prctl took
            os._exit(1)
    return preexec


class Suite:
    def __init__(self, specs: list[NodeSpec], grace: float = 5.0, out=sys.stdout):
        self.specs, self.grace, self.out = [s for s in specs if s.enabled], grace, out
        self.procs: dict[str, subprocess.Popen] = {}
        self.stopping = StopRequest()      # the launcher's SIGINT/SIGTERM handler
        self.failed: tuple[str, int] | None = None
        self._lock = threading.Lock()

    def _say(self, text: str) -> None:
        with self._lock:
            print(text, file=self.out, flush=True)

    def _forward(self, name: str, stream) -> None:
        for line in iter(stream.readline, ""):
            self._say(f"[{name}] {line.rstrip()}")

    def start(self) -> None:
        env = dict(os.environ)
        env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")   # the loopback rule (docs/architecture.md)
        preexec = dies_with_this_process()
        for s in self.specs:
            p = subprocess.Popen(s.command(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 env=env, start_new_session=True, bufsize=1, preexec_fn=preexec)
            self.procs[s.name] = p
            threading.Thread(target=self._forward, args=(s.name, p.stdout), daemon=True).start()
            self._say(f"[hydrodamp] started {s.name} (pid {p.pid}): {' '.join(s.command()[2:])}")

    def watch(self) -> int:
        """Until Ctrl-C / SIGTERM or a node ends; then stop all. Returns the exit code."""
        while not self.stopping.requested:
            for name, p in self.procs.items():
                rc = p.poll()
                if rc is not None:
                    self.failed = (name, rc)
                    self._say(f"[hydrodamp] {name} ended with exit code {rc}: stopping the suite")
                    self.stopping.requested = True
                    break
            time.sleep(0.1)
        self.stop_all()
        if self.failed is None:
            return 0
        return self.failed[1] or 1

    def stop_all(self) -> None:
        alive = [(n, p) for n, p in self.procs.items() if p.poll() is None]
        for _, p in alive:
            try:
                os.killpg(p.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + self.grace
        for n, p in alive:
            try:
                p.wait(max(deadline - time.monotonic(), 0.1))
            except subprocess.TimeoutExpired:
                self._say(f"[hydrodamp] {n} did not stop within {self.grace:g} s: killed")
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        for n, p in self.procs.items():
            self._say(f"[hydrodamp] {n} stopped (exit code {p.returncode})")
