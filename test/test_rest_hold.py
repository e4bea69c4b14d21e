"""The boom stays where the operator left it, on a machine the controller does not describe.

The second plant's sinker (hydrodamp_second_plant: an open centre that closes late and a large notch
on the bore's meter-out edge, so that under load it lowers near the overlaps far faster than it
raises), its data-sheet description in the controller, and a schedule of moving tables only (the
plan format without rest tables): without the watch at rest the correction chatters across the
overlaps after every stop and the boom sinks. Asserted on where the boom goes, not on the command.
"""
import math

import numpy as np
import pytest

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_controller.gain_schedule import constant_schedule, load_schedule
from hydrodamp_controller.performance import DRIFT_BOUND_DEG, drift_after_stop
from hydrodamp_controller.rest_watch import LIMITS, RestWatchConfig
from hydrodamp_controller.supervisor import SupervisorConfig
from hydrodamp_second_plant.open_centre_boom import SINKER, loop_plant
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.costs import integral_abs

RELEASE = 1.3
LOOSEST = RestWatchConfig(**{k: hi for k, (lo, hi) in LIMITS.items() if k != "withdraw_s"}, one_way=False)


def stop(lever, load, angle_deg, watch, sched=None):
    machine = load_machine(resolve_config("open_centre_boom"))
    g = (-0.17, 0.0, 0.0039)
    sched = sched or constant_schedule(machine.section_names, {"boom": {"raise": g, "lower": g}})
    prof = OperatorProfile("stop", RELEASE + 5.0, {"boom": np.array([[0.0, 0.0], [0.3, lever], [RELEASE, 0.0]])},
                           load, {"boom": math.radians(angle_deg)})
    sup = SupervisorConfig(authority=0.3, slew_rate=20.0, recovery_hold_s=0.0, recovery_ramp_s=0.0)
    runs = [run_closed_loop(machine, prof, s, load, supervisor=sup, delay_samples=1, plant=loop_plant(SINKER),
                            rest_watch=watch) for s in (None, sched)]
    i = int(np.searchsorted(runs[0].time, RELEASE))
    ang = [np.degrees(r.angles[:, 0]) for r in runs]
    return {"vibration": [integral_abs(r.time, r.accelerometers[:, 0, 1], RELEASE, RELEASE + 2.5, highpass_hz=0.5)
                          for r in runs],
            "drift": [drift_after_stop(r.time, a, RELEASE) for r, a in zip(runs, ang)],
            "from_release": [float(a[-50:].mean() - a[i]) for a in ang],
            "late_commands": int(np.count_nonzero(runs[1].currents[runs[1].time > RELEASE + 3.0, 0]))}


@pytest.mark.parametrize("lever, load, angle", [(1.0, 450.0, 30.0), (1.0, 150.0, 40.0), (-1.0, 300.0, 35.0)])
def test_on_a_boom_that_lowers_faster_than_it_raises_the_damped_stop_stays_put(lever, load, angle):
    s = stop(lever, load, angle, None)
    assert s["vibration"][1] < 0.7 * s["vibration"][0]                  # still damped
    assert abs(s["drift"][1]) < 0.5 * DRIFT_BOUND_DEG                   # no sink after the stop rang out
    assert abs(s["from_release"][1] - s["from_release"][0]) < 0.5      # ends where the open loop's stop ends
    assert s["late_commands"] == 0                                      # and the valve is left closed


def test_without_the_watch_the_same_stop_sinks():
    """The same stop with the watch at its loosest bounds: the correction keeps metering across
    the overlaps and the boom sinks; the test above would fail on it."""
    s = stop(1.0, 450.0, 30.0, LOOSEST)
    assert s["drift"][1] < -0.3 and abs(s["drift"][0]) < 0.02          # the open loop holds
    assert s["from_release"][1] - s["from_release"][0] < -1.0
    assert s["late_commands"] > 500


@pytest.mark.parametrize("lever, load, angle", [(1.0, 300.0, 40.0), (-1.0, 150.0, 30.0), (-1.0, 450.0, 35.0)])
def test_the_schedule_tuned_on_the_data_sheet_damps_the_sinkers_stops_where_they_were_left(lever, load, angle):
    """The schedule the tuner wrote on the data-sheet description (config/gain_schedule_open_centre_boom.yaml,
    its rest tables with it), on the sinker it does not describe: its worst stops of bench/rest_hold.py
    (61 % and 52 % less ringing) and one between them still ring at least 40 % less, and the boom stays."""
    machine = load_machine(resolve_config("open_centre_boom"))
    s = stop(lever, load, angle, None, load_schedule(resolve_config("gain_schedule_open_centre_boom"), machine.section_names))
    assert s["vibration"][1] < 0.6 * s["vibration"][0]
    assert abs(s["drift"][1]) < 0.5 * DRIFT_BOUND_DEG
    assert abs(s["from_release"][1] - s["from_release"][0]) < 0.5
    assert s["late_commands"] == 0
