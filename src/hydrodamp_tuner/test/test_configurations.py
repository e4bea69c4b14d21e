"""The four configurations of seed 7.4 on a working cycle: phases, energy accounting, what the
counterbalance setting changes and what it does not."""
from __future__ import annotations

import math

import numpy as np
import pytest

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.operator_profile import OperatorProfile, load_profiles
from hydrodamp_tuner.configurations import (
    CONFIGURATIONS,
    cycle_phases,
    plot_cycle,
    run_configuration,
)

CYCLE = load_profiles(config_dir() / "cycles.yaml")["seed_7_4_fig56_cycle"]
# a shorter cycle of the same shape with the empty hook, where the setting matters most
SHORT = OperatorProfile("short", 4.4, {"outer_boom": np.array([[0.0, 0.0], [0.3, 1.0], [1.5, 0.0], [2.5, -1.0],
                                                                 [3.2, 0.0]])},
                        0.0, {"main_boom": math.radians(45), "outer_boom": math.radians(100)})


def test_the_shipped_cycle_is_raise_hold_lower_hold_with_the_rated_load():
    kinds = [p.kind for p in cycle_phases(CYCLE, "outer_boom")]
    assert kinds == ["hold", "raise", "hold", "lower", "hold"]
    assert CYCLE.load == 1000
    phases = cycle_phases(CYCLE, "outer_boom")
    assert phases[0].start == 0 and phases[-1].end == CYCLE.duration
    assert all(a.end == b.start for a, b in zip(phases, phases[1:]))


@pytest.fixture(scope="module")
def open_loop_runs():
    return {n: run_configuration(CONFIGURATIONS[n - 1], SHORT, "outer_boom", 0.0) for n in (1, 3)}


def test_energy_is_the_integral_of_supply_power_and_the_phases_add_up(open_loop_runs):
    for f in open_loop_runs.values():
        r = f.run
        integral = np.trapezoid(np.concatenate([[r.supply_power[0]], r.supply_power]), np.concatenate([[0.0], r.time]))
        assert f.energy == pytest.approx(integral, rel=0.01)
        assert sum(f.phase_energy) == pytest.approx(f.energy, rel=1e-9)
        assert f.peak_power <= f.run.supply_power.max() + 1e-9
        # the constant-flow pump's 45 l/min never stop: every phase draws at least the standby
        t = r.time
        standby = np.median(r.supply_power[t < 0.25])
        for p, e in zip(cycle_phases(SHORT, "outer_boom"), f.phase_energy):
            assert e >= 0.95 * standby * (p.end - p.start)


def test_the_energy_efficient_setting_saves_while_lowering_and_nowhere_else(open_loop_runs):
    one, three = open_loop_runs[1], open_loop_runs[3]
    phases = cycle_phases(SHORT, "outer_boom")
    for p, e1, e3 in zip(phases, one.phase_energy, three.phase_energy):
        if p.kind == "lower":
            # a higher pilot ratio opens the load-side valve at a lower pilot pressure (Eq. 6.19)
            assert e3 < 0.8 * e1
        elif p.kind == "hold" and p.start == 0:
            assert e3 == pytest.approx(e1, rel=0.01)
        elif p.kind == "raise":
            # raising, the rod-side valve is piloted open by the raise pressure: the setting changes little
            assert e3 == pytest.approx(e1, rel=0.1)


def test_configuration_4_damps_the_lowering_of_the_energy_efficient_crane():
    three = run_configuration(CONFIGURATIONS[2], CYCLE, "outer_boom", 1000.0)
    four = run_configuration(CONFIGURATIONS[3], CYCLE, "outer_boom", 1000.0)
    assert four.lowering_vibration < three.lowering_vibration
    # the raise still goes as far (the lowering loses some travel: docs/case_studies.md, "configurations")
    raise_i = [i for i, p in enumerate(cycle_phases(CYCLE, "outer_boom")) if p.kind == "raise"][0]
    assert four.phase_travel[raise_i] == pytest.approx(three.phase_travel[raise_i], rel=0.1)


def test_the_cycle_plot_is_written(open_loop_runs, tmp_path):
    png = tmp_path / "cycle.png"
    plot_cycle(png, list(open_loop_runs.values()), 1, cycle_phases(SHORT, "outer_boom"), "short")
    assert png.stat().st_size > 10_000
