"""The valve test's thresholds against the truth of a valve of another structure than any description.

`hydrodamp valve-test`'s procedure and analysis (hydrodamp_tuner.valve_test), in-process on the
second plant (hydrodamp_second_plant: four edges with their own overlaps and notches, load checks
behind an open centre, a pilot with play, stick-slip friction) with its sensors' noise, at the
default settings (0.02 of current per second, three ramps per direction): the nominal boom empty, at
150 and 400 kg, and the ``sinker`` variant (its bore's meter-out edge opening earlier, with a large
notch) at 250 kg. The truth per ramp is the band of currents over which the edge's flow rose from a
trickle to flowing (hydrodamp_second_plant.edge_flows); a threshold written (the repeats' mean)
scores its distance from the band's mean over the repeats: first flow against the direction's first
edge to pass oil, motion against the edge that carries the load (the bore's meter-in raising, its
meter-out lowering). The baseline: the overlaps the first-guess description
(config/open_centre_boom_first_guess.yaml, written for the nominal boom) gives for the edges motion
starts at, against the nominal cases' truth.

    python bench/valve_test.py [--seconds N]

``--seconds N``: one load, one repeat, if N is under 120. Prints per case and direction
``<case>_<direction>_first_flow_error``, ``..._motion_error``, ``..._motion_spread``;
``first_guess_overlap_error_max``; last ``threshold_error_max``, the largest error of a threshold
written (goal <= 0.02, normalised current).
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import replace

import numpy as np

from hydrodamp_common.config_files import read_yaml_extends, resolve_config
from hydrodamp_second_plant.edge_flows import EdgeLog, off_band
from hydrodamp_second_plant.open_centre_boom import SINKER, BoomParams, OpenCentreBoom
from hydrodamp_tuner.valve_test import RampSettings, analyse_ramp, run_in_process, summarise

QUANTA = (0.12e5, math.radians(0.01))        # the plant's pressure resolution and inclinometer step
LOAD_EDGE = {1: "P->A", -1: "A->T"}
DIRECTIONS = {1: "raise", -1: "lower"}
DESCRIBED_EDGE = {1: "supply_to_workport", -1: "workport_to_tank"}
CASES = [("empty", BoomParams(), 0.0), ("150kg", BoomParams(), 150.0), ("400kg", BoomParams(), 400.0),
         ("sinker_250kg", SINKER, 250.0)]


def mean_band(bands: list[tuple[float, float]]) -> tuple[float, float]:
    return float(np.mean([b[0] for b in bands])), float(np.mean([b[1] for b in bands]))


def bands(proc, log: EdgeLog) -> dict[str, tuple[tuple[float, float], tuple[float, float]]]:
    """Per direction the truth over the ramps of ``proc``: the mean bands of the first edge to pass
    oil and of the edge that carries the load."""
    out = {}
    for d, name in DIRECTIONS.items():
        truths = [log.onset_bands(r.t[0], r.t[-1] + 0.002, d) for r in proc.records if r.direction == d]
        out[name] = (mean_band([min(tr.values()) for tr in truths]), mean_band([tr[LOAD_EDGE[d]] for tr in truths]))
    return out


def ramp_truth(params: BoomParams, load: float, settings: RampSettings, seed: int = 10):
    """The valve test's ramps in-process on the plant: (the process, :func:`bands` of its truth)."""
    boom = OpenCentreBoom(replace(params, load_kg=load), seed=seed)
    log = EdgeLog(boom)
    proc = run_in_process(boom, settings, probe=log)
    if proc.aborted:
        raise SystemExit(f"valve test aborted: {proc.aborted}")
    return proc, bands(proc, log)


def errors(summary: dict, truth: dict) -> dict:
    """Per direction each written threshold's distance from its truth band (inf: none written),
    the motion onset's spread over the repeats and the truth's motion onset."""
    out = {}
    for name, (first, motion) in truth.items():
        s = summary[name]
        err = {k: (off_band(s[k].mean, band) if s[k].mean is not None else math.inf)
               for k, band in (("first_flow", first), ("motion", motion))}
        out[name] = {**err, "motion_spread": s["motion"].spread, "truth_motion": float(np.mean(motion))}
    return out


def run_case(params: BoomParams, load: float, settings: RampSettings, seed: int) -> dict:
    proc, truth = ramp_truth(params, load, settings, seed)
    return errors(summarise([analyse_ramp(r, *QUANTA) for r in proc.records]), truth)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=0.0, help="under 120: one load, one repeat")
    a = ap.parse_args(argv)
    short = 0.0 < a.seconds < 120.0
    settings = RampSettings(repeats=1) if short else RampSettings()
    cases = CASES[2:3] if short else CASES
    guess = read_yaml_extends(resolve_config("open_centre_boom_first_guess"))["sections"][0]["valve"]
    worst, guess_worst = 0.0, 0.0
    t0 = time.monotonic()
    for k, (case, params, load) in enumerate(cases):
        print(f"[{k + 1}/{len(cases)}] {case} ({time.monotonic() - t0:.0f} s)", file=sys.stderr)
        res = run_case(params, load, settings, seed=10 + k)
        for d, name in DIRECTIONS.items():
            r = res[name]
            print(f"{case}_{name}_first_flow_error: {r['first_flow']:.4f}")
            print(f"{case}_{name}_motion_error: {r['motion']:.4f}")
            print(f"{case}_{name}_motion_spread: {r['motion_spread']:.4f}")
            worst = max(worst, r["first_flow"], r["motion"])
            if params is not SINKER:        # the first guess is written for the nominal boom
                guess_worst = max(guess_worst, abs(float(guess[DESCRIBED_EDGE[d]]["start"]) - r["truth_motion"]))
    print(f"first_guess_overlap_error_max: {guess_worst:.4f}")
    print(f"threshold_error_max: {worst:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
