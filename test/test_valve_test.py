"""The valve threshold test, in-process, on the second plant: a valve of another structure than any
description (four edges with their own overlaps and notches, load checks behind an open centre, a
pilot with play, stick-slip), with its sensors' noise. Each threshold is scored against the plant's
own truth: the current at which oil starts to pass through its edges, ramp by ramp."""
import math
from dataclasses import replace

import numpy as np
import pytest

from hydrodamp_common.errors import TuningError
from hydrodamp_second_plant.edge_flows import EdgeLog, off_band
from hydrodamp_second_plant.open_centre_boom import SINKER, BoomParams, Edge, OpenCentreBoom
from hydrodamp_tuner.valve_test import RampProcedure, RampSettings, analyse_ramp, find_onset, run_in_process, summarise
from hydrodamp_tuner.valve_test_cli import described_overlaps

QUANTA = (0.12e5, math.radians(0.01))
# the load's edge (the bore's meter-in raising, meter-out lowering) moves the boom
LOAD_EDGE = {1: "P->A", -1: "A->T"}
SETTINGS = RampSettings(repeats=2, settle_s=2.0)


def run_with_truth(params: BoomParams, load: float, settings: RampSettings = SETTINGS, seed: int = 4):
    """The test on the plant with noise, and per ramp, for each edge of its direction, the band of
    currents over which the edge's flow rose from a trickle to flowing."""
    boom = OpenCentreBoom(replace(params, load_kg=load), seed=seed)
    log, angles = EdgeLog(boom), []

    def probe(t, i):
        log(t, i)
        angles.append(math.degrees(boom.truth().sections[0].angle))
    proc = run_in_process(boom, settings, probe=probe)
    truths = [log.onset_bands(rec.t[0], rec.t[-1] + 0.002, rec.direction) for rec in proc.records]
    return proc, truths, np.array(angles)


@pytest.mark.parametrize("params,load", [(BoomParams(), 0.0), (BoomParams(), 400.0), (SINKER, 250.0)],
                         ids=["nominal_empty", "nominal_400kg", "sinker_250kg"])
def test_every_threshold_within_0_02_of_the_plants_edges(params, load):
    proc, truths, angles = run_with_truth(params, load)
    assert proc.aborted is None and len(proc.records) == 4
    results = [analyse_ramp(r, *QUANTA) for r in proc.records]
    for r, truth in zip(results, truths):
        d = r.direction
        assert r.first_flow is not None and r.motion is not None, r.why
        # each ramp: the first edge of the direction to pass oil, from a workport pressure alone, and
        # the boom's motion where the edge that carries the load began to pass oil (the empty boom
        # raising sticks while oil trickles in: measured up to 0.033 late on one ramp)
        assert off_band(r.first_flow.current, min(truth.values())) <= 0.02, (r, truth)
        assert off_band(r.motion.current, truth[LOAD_EDGE[d]]) <= 0.035, (r, truth)
        assert np.sign(r.motion.current) == d
    # the thresholds written (the repeats' means): within 0.02 of the truth's
    summary = summarise(results)
    for d, name in ((1, "raise"), (-1, "lower")):
        bands = [tr for rec, tr in zip(proc.records, truths) if rec.direction == d]
        flow = tuple(np.mean([min(b.values()) for b in bands], axis=0))
        load = tuple(np.mean([b[LOAD_EDGE[d]] for b in bands], axis=0))
        assert off_band(summary[name]["first_flow"].mean, flow) <= 0.02, (name, summary[name], bands)
        assert off_band(summary[name]["motion"].mean, load) <= 0.02, (name, summary[name], bands)
    # the description's first guess is 0.22 / 0.24 against the plant's 0.27 / 0.31 (+ its pilot's play):
    # what the test measures is the plant's
    assert summary["lower"]["motion"].mean > params.lower_out.start
    assert summary["raise"]["motion"].mean > params.raise_in.start
    # it stayed within its travel limit of where it started (the stops' overshoot at zero current aside)
    assert np.max(np.abs(angles - angles[0])) < SETTINGS.travel_limit_deg + 1.0


def test_the_sinkers_lowering_edge_is_seen_where_it_is():
    """The sinker's bore meter-out edge opens at 0.27 (the nominal's at 0.31): the test follows the
    valve, not a constant."""
    proc, truths, _ = run_with_truth(SINKER, 250.0, replace(SETTINGS, repeats=1, directions=(-1,)))
    r = analyse_ramp(proc.records[0], *QUANTA)
    assert abs(abs(r.motion.current) - (SINKER.lower_out.start + SINKER.pilot_play)) < 0.02
    assert abs(r.motion.current) < BoomParams().lower_out.start


def test_an_edge_without_onset_in_range_is_not_reported():
    """A valve whose overlaps lie beyond the test's range: no threshold is made up, the reason is
    given, and no description can be written from it."""
    closed = replace(BoomParams(), raise_in=Edge(0.6, 0.95, 24.0, 1.2, 0.1), lower_out=Edge(0.6, 0.95, 34.0, 3.5, 0.1))
    settings = RampSettings(repeats=1, settle_s=1.0, start_current=0.4, ramp_rate=0.03, max_current=0.5)
    proc, _, _ = run_with_truth(closed, 200.0, settings)
    results = [analyse_ramp(r, *QUANTA) for r in proc.records]
    assert [r.end for r in proc.records] == ["maximum current"] * 2
    assert all(r.motion is None and "no motion" in r.why for r in results)
    summary = summarise(results)
    assert summary["raise"]["motion"].found == 0 and summary["raise"]["motion"].mean is None
    data = {"sections": [{"name": "boom", "valve": {"supply_to_workport": {"end": 0.92}, "workport_to_tank": {"end": 0.9}}}]}
    with pytest.raises(TuningError, match="no raise motion onset"):
        described_overlaps(data, "boom", summary)


def test_onset_of_a_known_kink_in_noise():
    """A slowly drifting signal that starts to rise with the square of the time at t0 = 6 s: the
    onset is found within 0.1 s (0.002 of current at the default ramp), in the rise's direction only."""
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 10.0, 0.002)
    y = 50e5 - 0.3e5 * t + 4e5 * np.maximum(0.0, t - 6.0) ** 2 + 0.3e5 * rng.standard_normal(len(t))
    t0 = find_onset(t, y, 1, 0.3e5)
    assert t0 is not None and abs(t0 - 6.0) < 0.1
    assert find_onset(t, y, -1, 0.3e5) is None
    flat = 50e5 - 0.3e5 * t + 0.3e5 * rng.standard_normal(len(t))
    assert find_onset(t, flat, 1, 0.3e5) is None and find_onset(t, flat, -1, 0.3e5) is None


def feed(proc, n, t0=0.0, lever=0.0, enabled=True, angle=0.5, dt=0.002):
    out = []
    for k in range(n):
        out.append(proc.step(t0 + k * dt, 50e5, 5e5, angle, lever, enabled))
    return out


def test_the_lever_stops_the_test_at_once():
    proc = RampProcedure(RampSettings(settle_s=0.5))
    i = feed(proc, 1000)                    # settle, then 1.5 s of ramp
    assert i[-1] > 0.05 or i[-1] < -0.05
    after = feed(proc, 50, t0=2.0, lever=0.2)
    assert after == [0.0] * 50 and proc.aborted and "lever" in proc.aborted
    assert feed(proc, 10, t0=3.0) == [0.0] * 10          # and stays stopped


def test_no_current_while_the_dead_man_is_released_and_the_ramp_is_run_again():
    rng = np.random.default_rng(1)
    s = RampSettings(settle_s=0.5, repeats=1, directions=(-1,), ramp_rate=0.03, start_current=0.3, motion_confirm_deg=0.5)
    proc = RampProcedure(s)
    t, angle = 0.0, 0.5
    released_mid_ramp = False
    while not proc.done and t < 60.0:
        enabled = not (3.0 < t < 3.5 or rng.random() < 0.002)
        was_ramping = proc.state in ("ramp", "fast")
        i = proc.step(t, 50e5, 5e5, angle, 0.0, enabled)
        if not enabled:
            assert i == 0.0
            released_mid_ramp |= was_ramping
        if abs(i) > 0.35:
            angle -= 0.002 * 0.05             # the boom lowers once the valve meters
        t += 0.002
    assert released_mid_ramp and proc.dropped >= 1
    assert proc.done and proc.aborted is None and len(proc.records) == 1     # the dropped ramp ran again, whole
    assert proc.records[0].end == "travel limit"


def test_a_nan_reading_stops_the_test():
    proc = RampProcedure(RampSettings(settle_s=0.5))
    feed(proc, 600)
    assert proc.step(2.0, float("nan"), 5e5, 0.5, 0.0, True) == 0.0
    assert "NaN" in proc.aborted
