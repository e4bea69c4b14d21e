"""`hydrodamp`: the suite's command. Start the nodes of a suite file as separate processes, watch
them and stop them all; or run one of the suite-level tools.

    hydrodamp launch [--suite suite_crane] [--without recorder] [-p controller.mode:=open_loop]
    hydrodamp report BAG [BAG ...] [--out DIR]      (tables and plots of recorded bags)
    hydrodamp demo [--out DIR]                      (the main job, as `make demo`)
    hydrodamp calibrate BAG [BAG ...] --machine D   (fit a description to open-loop bags)
    hydrodamp valve-test --machine D                (measure the valve's overlaps on the machine)
    hydrodamp inspect [--once]                      (live view of the running suite)
    hydrodamp param NODE [NAME [VALUE]]             (read or set a running node's parameters)

``launch``: every node runs in its own process group with DDS on loopback by default
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST unless the caller's environment says otherwise); its
output is forwarded line by line prefixed with its name. If any node ends while the suite runs, that
is reported with its exit code and the others are stopped (SIGINT, then SIGKILL after ``--grace``);
on Ctrl-C or SIGTERM all of them are stopped the same way.

Exit code: 0 after a clean Ctrl-C; the first failing node's code (or 1) if a node ended; 2 bad input.
"""
from __future__ import annotations

import argparse
import signal
import sys

from hydrodamp_common.cli import HelpFormatter, add_debug, run
from hydrodamp_common.errors import ConfigError

from .suite import Suite, load_suite

# sub-commands that are whole programs of their own: `hydrodamp X ARGS` runs `X.main(ARGS)`
TOOLS = {"report": "table and plots of recorded bags (hydrodamp report -h)",
         "demo": "the main job: the crane's test conditions, open loop against damped (hydrodamp demo -h)",
         "calibrate": "fit a machine description to recorded open-loop bags (hydrodamp calibrate -h)",
         "valve-test": "measure the valve's thresholds on the running machine (hydrodamp valve-test -h)",
         "inspect": "live view of the running suite: topics, rates, sections, diagnostics (hydrodamp inspect -h)",
         "param": "read or set a running node's parameters (hydrodamp param -h)"}


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="hydrodamp", description=__doc__, formatter_class=HelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    la = sub.add_parser("launch", help="start the suite from a suite file", formatter_class=HelpFormatter)
    la.add_argument("--suite", default="suite_crane", help="suite file: a name in config/ or a path")
    la.add_argument("--without", nargs="*", default=[], help="node names not to start")
    la.add_argument("-p", dest="params", action="append", default=[], metavar="NODE.PARAM:=VALUE",
                    help="override a node's parameter (repeatable)")
    la.add_argument("--grace", type=float, default=5.0, help="seconds a node gets to stop before SIGKILL")
    add_debug(la)
    for name, text in TOOLS.items():
        sub.add_parser(name, help=text, add_help=False)
    return ap


def tool_main(name: str):
    """The ``main`` of a sub-command that is a program of its own (imported only when asked for:
    they pull in rosbags and matplotlib)."""
    import importlib
    module = {"inspect": "hydrodamp_bringup.inspect_node", "param": "hydrodamp_bringup.param_tool",
              "calibrate": "hydrodamp_tuner.calibrate_cli", "valve-test": "hydrodamp_tuner.valve_test_cli"}.get(name, f"hydrodamp_bringup.{name}")
    return importlib.import_module(module).main


def launch(a) -> int:
    specs = load_suite(a.suite)
    names = {s.name for s in specs}
    for w in a.without:
        if w not in names:
            raise ConfigError("--without", w, f"no such node in the suite ({', '.join(sorted(names))})")
    for s in specs:
        if s.name in a.without:
            s.enabled = False
    for item in a.params:
        key, sep, value = item.partition(":=")
        node, dot, param = key.partition(".")
        if not sep or not dot or node not in names:
            raise ConfigError("-p", item, "must be NODE.PARAM:=VALUE with a node of the suite")
        next(s for s in specs if s.name == node).params[param] = value
    suite = Suite(specs, a.grace)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, suite.stopping)
    suite.start()
    return suite.watch()


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in TOOLS:
        return tool_main(argv[0])(argv[1:])
    a = build_parser().parse_args(argv)
    return run("hydrodamp", lambda: launch(a), a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
