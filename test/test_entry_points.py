"""Every command of the suite answers ``--help`` without starting anything, and refuses an unknown
argument with exit 2 (the CLI conventions of ../shared/STYLE.md)."""
from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import REPO

# python -m modules that are commands but no console script
MODULES = ["hydrodamp_bringup.simulated_can_log", "hydrodamp_tuner.grid_search", "hydrodamp_bringup.estimator_accuracy",
           "hydrodamp_plant.cycle_demo", "hydrodamp_bringup.report", "hydrodamp_bringup.demo",
           "hydrodamp_tuner.calibrate_cli", "hydrodamp_bringup.inspect_node", "hydrodamp_bringup.simulated_bag", "hydrodamp_bringup.param_tool"]


def console_scripts() -> dict[str, str]:
    out = {}
    for setup in REPO.glob("src/*/setup.py"):
        for name, module in re.findall(r"'(\w+) = ([\w.]+):main'", setup.read_text()):
            out[name] = module
    return out


COMMANDS = sorted(set(console_scripts().values()) | set(MODULES))


def test_every_console_script_is_in_the_list():
    # the package's own console scripts are found (a regex that matched nothing would test nothing)
    assert {"plant_node", "controller_node", "tuner", "hydrodamp", "recorder"} <= set(console_scripts())


@pytest.mark.parametrize("module", COMMANDS)
def test_help_starts_nothing(module):
    # the timeout only guards against a command that starts instead of answering (no speed test)
    r = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True, text=True, timeout=60, cwd=REPO)
    assert r.returncode == 0, r.stderr
    assert "usage:" in r.stdout
    # a node that started would log (rclpy's "[INFO] [...]" lines) or complain about DDS
    assert "[INFO]" not in r.stdout + r.stderr and "[WARN]" not in r.stdout + r.stderr


@pytest.mark.parametrize("module", COMMANDS)
def test_an_unknown_argument_exits_2(module):
    r = subprocess.run([sys.executable, "-m", module, "--no-such-flag"], capture_output=True, text=True, timeout=30,
                       cwd=REPO)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert "unrecognized arguments: --no-such-flag" in r.stderr or "invalid choice" in r.stderr or \
        "the following arguments are required" in r.stderr
