"""docs/commissioning.md, run as written on the second plant: every ``sh`` block's commands in order.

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


def test_the_guide_has_every_step_in_order_on_the_second_plant():
    """The path in its order - data sheet, valve test, open-loop bags with one held back, calibrate
    with the check, robust offline tuning, stability check, deploy with the authority ramped, live
    fine-tuning, before/after, roll back - and every machine it starts the second plant (the CAN step
    replays the crane's bus: the second plant has none)."""
    cmds = guide_commands()
    joined = " ".join(cmds)
    order = ("cp config/open_centre_boom_first_guess.yaml", "hydrodamp valve-test", "recorder.output:=bags/session_a",
             "recorder.output:=bags/session_c", "hydrodamp calibrate", "tuner offline", "tuner stability",
             "authority 0.2", "tuner live", "--compare", "my_schedule_previous.yaml")
    at = [joined.find(step) for step in order]
    assert all(i >= 0 for i in at), [s for s, i in zip(order, at) if i < 0]
    assert at == sorted(at), "the guide's steps are out of order"
    for step in ("simulated_bag", "suite_crane_can", "hydrodamp inspect", "--valve-test", "--check bags/session_c",
                 "--uncertainty", "--method gp"):
        assert step in joined, step
    calibrate = next(c for c in cmds if c.startswith("hydrodamp calibrate"))
    assert "session_c" not in calibrate.split("--check")[0], "the check bag is in the fit"
    for c in cmds:
        if c.startswith("hydrodamp launch"):
            suite = c.split("--suite ")[1].split()[0]
            assert suite in ("suite_open_centre_boom", "suite_crane_can"), c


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
    for f in ("out/valve_test/valve_test.yaml", "my_boom_tested.yaml", "bags/session_a/metadata.yaml",
              "bags/session_c/metadata.yaml", "out/calibration/calibration.md",
              "out/calibration/my_boom_tested_calibrated.yaml", "out/calibration/uncertainty.yaml",
              "out/tuning/draws/draw_1.yaml", "my_schedule.yaml", "out/live/schedule.yaml",
              "bags/before/metadata.yaml", "bags/after/metadata.yaml"):
        assert (tmp_path / f).exists(), f
    assert "Held-out check on session_c" in (tmp_path / "out/calibration/calibration.md").read_text()
    assert list((tmp_path / "out" / "before_after").glob("*.png"))
