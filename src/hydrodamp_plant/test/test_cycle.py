"""The seed 7.1 cycle: integration converges, and the sudden-stop oscillation is visible at 1-5 Hz."""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_plant.cycle_metrics import run_profile, stop_oscillations

CONFIG = Path(__file__).resolve().parents[3] / "config"
CRANE = load_machine(CONFIG / "crane.yaml")
CYCLE = load_profiles(CONFIG / "cycles.yaml")["seed_7_1"]


def with_step(m, dt):
    return dataclasses.replace(m, integration=dataclasses.replace(m.integration, step=dt))


def test_halving_the_step_changes_the_cycle_by_under_half_a_percent():
    dt = CRANE.integration.step
    a = run_profile(with_step(CRANE, dt), CYCLE, noise=False)
    b = run_profile(with_step(CRANE, dt / 2), CYCLE, noise=False)
    psi_a, psi_b = a.angles[:, 1], b.angles[:, 1]
    rel = np.sqrt(np.mean((psi_a - psi_b) ** 2)) / np.sqrt(np.mean(psi_b ** 2))
    assert rel < 0.005
    assert np.ptp(psi_b) > math.radians(25)     # the cycle really moved the boom


@pytest.mark.parametrize("load", [0.0, 1000.0])
def test_sudden_stop_oscillation_is_visible_between_1_and_5_hz(load):
    run = run_profile(CRANE, CYCLE, noise=False, load=load)
    stops = stop_oscillations(run, CYCLE.stops, section=1)
    after_raise = stops[-1]
    assert after_raise.peak_to_peak_deg > 0.1
    assert 1.0 <= after_raise.frequency_hz <= 5.0
