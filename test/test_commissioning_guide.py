"""docs/commissioning.md, run as written on the simulator: every ``sh`` block's commands in order.

A line ending in `` &`` starts a process that runs until the guide's ``kill -INT %1`` stops it (which
must end it cleanly, exit 0); every other line must exit 0. The guide's long runs are shortened by
appending the limits they document (the offline tuner's iterations and draws, the calibration's solver
iterations, the live tuner's iterations and confirmations, the valve test's repeats and ramp): the
commands, flags, files and outputs are the guide's own. A command may exit with a code the guide documents
for it (``ALSO_OK``). The working directory is a fresh one with ``config`` and ``src`` linked in, as a
checkout would have them.
"""
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, stop_tree

pytest.importorskip("rclpy")
GUIDE = REPO / "docs" / "commissioning.md"
SHORTER = {("tuner", "offline"): ["--max-iterations", "3", "--draws", "1"],
           ("hydrodamp", "calibrate"): ["--max-evaluations", "3"],
           ("tuner", "live"): ["--iterations", "2", "--confirm", "1"],
           ("hydrodamp", "valve-test"): ["--repeats", "1", "--start-current", "0.25", "--ramp-rate", "0.03",
                                         "--settle-s", "1"]}
# exit codes the guide documents besides 0: the stability check exits 1 when it flags a point (the
# guide's schedule is tuned with three iterations here, its points beyond the grid may be flagged)
ALSO_OK = {("tuner", "stability"): {1: "flagged_points:"}}


def guide_commands() -> list[str]:
    blocks = re.findall(r"```sh\n(.*?)```", GUIDE.read_text(), re.S)
    return [line.strip() for b in blocks for line in b.splitlines() if line.strip() and not line.strip().startswith("#")]


def test_the_guide_has_every_step():
    cmds = " ".join(guide_commands())
    for step in ("simulated_bag", "suite_crane_can", "hydrodamp inspect", "hydrodamp valve-test",
                 "recorder.output:=bags/session_a", "--valve-test",
                 "hydrodamp calibrate", "tuner offline", "--uncertainty", "tuner stability", "authority 0.2", "tuner live",
                 "--compare", "my_schedule_previous.yaml"):
        assert step in cmds, step


def test_every_command_of_the_guide_runs(tmp_path):
    for name in ("config", "src"):
        (tmp_path / name).symlink_to(REPO / name)
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    background: list[tuple[str, subprocess.Popen, Path]] = []
    log = tmp_path / "guide.log"

    def tail(path: Path) -> str:
        return path.read_text(errors="replace")[-3000:] if path.exists() else ""
    try:
        for i, line in enumerate(guide_commands()):
            if line == "kill -INT %1":
                cmd, p, out = background[-1]
                rc, left = stop_tree(p, 60.0)
                background.pop()
                assert rc == 0, f"{cmd}: stopped with {rc}\n{tail(out)}"
                assert not left, f"{cmd}: left nodes {left} running after its Ctrl-C\n{tail(out)}"
                continue
            bg = line.endswith(" &")
            args = shlex.split(line[:-2] if bg else line)
            args += SHORTER.get(tuple(args[:2]), [])
            out = tmp_path / f"step{i:02d}.log"
            with log.open("a") as f:
                f.write(f"$ {' '.join(args)}\n")
            if bg:
                p = subprocess.Popen(args, cwd=tmp_path, env=env, stdout=out.open("wb"), stderr=subprocess.STDOUT,
                                     start_new_session=True)
                background.append((line, p, out))
                continue
            for cmd, p, o in background:         # what this command needs must still be running
                assert p.poll() is None, f"{cmd}: ended with {p.returncode} before `{line}`\n{tail(o)}"
            r = subprocess.run(args, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
            out.write_text(r.stdout + r.stderr)
            running = "".join(f"\n--- {c}\n{tail(o)}" for c, _, o in background)
            documented = ALSO_OK.get(tuple(args[:2]), {}).get(r.returncode)
            ok = r.returncode == 0 or (documented is not None and documented in r.stdout)
            assert ok, f"{line}: exit {r.returncode}\n{(r.stdout + r.stderr)[-3000:]}{running}"
    finally:
        # a failed step leaves a launcher running: it and every node it started go, by PID (a node
        # left behind publishes into the next tests of this domain)
        for _, p, _ in background:
            stop_tree(p, 10.0)
    # what the steps leave behind
    for f in ("out/valve_test/valve_test.yaml", "my_excavator_tested.yaml", "bags/session_a/metadata.yaml",
              "bags/session_b/metadata.yaml", "out/calibration/calibration.md",
              "out/calibration/my_excavator_tested_calibrated.yaml", "out/calibration/uncertainty.yaml",
              "out/tuning/draws/draw_1.yaml", "my_schedule.yaml", "out/live/schedule.yaml",
              "bags/before/metadata.yaml", "bags/after/metadata.yaml"):
        assert (tmp_path / f).exists(), f
    assert list((tmp_path / "out" / "before_after").glob("*.png"))
