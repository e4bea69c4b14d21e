"""The watch on the boom at rest: travel, creep and one-way bounds; the withdrawal, ramped, until the lever moves."""
import math

import numpy as np
import pytest
import yaml

from hydrodamp_common.errors import ConfigError
from hydrodamp_controller.controller import DampingController
from hydrodamp_controller.gain_schedule import constant_schedule, parse_schedule
from hydrodamp_controller.rest_watch import RestWatch, RestWatchConfig
from hydrodamp_controller.supervisor import SupervisorConfig

DT = 0.002


def ring(t, amp_deg=0.3, f=4.0, decay=2.0):
    """The joint angle of a stop ringing out about 0.6 rad (rad)."""
    return 0.6 + math.radians(amp_deg) * math.exp(-decay * t) * math.sin(2 * math.pi * f * t)


def watch_over(w, angle_of_t, seconds, lever=0.0, demand=0.0):
    shares = []
    for i in range(int(round(seconds / DT))):
        shares.append(w.step(lever, angle_of_t(i * DT), demand))
    return np.array(shares)


def test_a_stop_that_rings_out_where_it_stopped_keeps_its_correction():
    w = RestWatch(RestWatchConfig(), DT)
    shares = watch_over(w, ring, 10.0)
    assert w.reason is None and np.all(shares == 1.0)


def test_a_creep_after_the_stop_settled_withdraws_the_correction_ramped_and_for_good():
    cfg = RestWatchConfig(creep_deg=0.1, settle_s=1.5, withdraw_s=0.2)
    w = RestWatch(cfg, DT)
    sink = math.radians(0.2)                                # 0.2 deg/s from 2 s on

    def sinking(t):
        return ring(t) - sink * max(t - 2.0, 0.0)
    shares = watch_over(w, sinking, 6.0)
    assert "crept -0.10 deg" in w.reason
    tripped = int(np.argmax(shares < 1.0))
    t_trip = tripped * DT
    assert 2.4 < t_trip < 3.0                               # 0.1 deg at 0.2 deg/s, behind the 1 Hz low-pass
    ramp = shares[tripped:tripped + int(round(0.2 / DT))]
    assert np.all(np.diff(ramp) < 0) and ramp[0] > 0.98     # ramped to zero over withdraw_s
    assert np.all(shares[tripped + int(round(0.2 / DT)):] == 0.0)
    # the boom back where it was does not bring the correction back; the lever moving does
    assert w.step(0.0, 0.6) == 0.0 and w.reason is not None
    assert w.step(0.5, 0.6) == 1.0 and w.reason is None
    assert w.step(0.0, 0.6) == 1.0


def test_the_ringing_before_settle_is_not_taken_for_a_creep_but_a_large_travel_is():
    w = RestWatch(RestWatchConfig(), DT)
    watch_over(w, lambda t: ring(t, amp_deg=1.5), 1.4)      # 1.5 deg of ringing: below the travel bound
    assert w.reason is None
    w = RestWatch(RestWatchConfig(travel_deg=1.0), DT)
    watch_over(w, lambda t: 0.6 - math.radians(2.0) * t, 1.0)   # sinking at 2 deg/s from the release
    assert "moved -1.00 deg" in w.reason


def test_without_an_angle_the_correction_at_rest_ends_at_settle():
    w = RestWatch(RestWatchConfig(settle_s=1.0, withdraw_s=0.0), DT)
    shares = watch_over(w, lambda t: None, 2.0)
    assert np.all(shares[:int(0.99 / DT)] == 1.0) and np.all(shares[int(1.01 / DT):] == 0.0)
    assert "no joint angle" in w.reason
    w = RestWatch(RestWatchConfig(settle_s=1.0), DT)
    watch_over(w, lambda t: math.nan, 2.0)
    assert "no joint angle" in w.reason


def test_a_correction_that_keeps_metering_one_way_is_withdrawn_one_that_swings_is_not():
    w = RestWatch(RestWatchConfig(), DT)
    watch_over(w, ring, 6.0, demand=-0.1)                  # keeps lowering after the stop settled
    assert "kept lowering" in w.reason
    w = RestWatch(RestWatchConfig(), DT)
    for i in range(int(8.0 / DT)):
        w.step(0.0, 0.6, 0.2 * math.sin(2 * math.pi * 2.0 * i * DT))
    assert w.reason is None
    w = RestWatch(RestWatchConfig(one_way=False), DT)      # a hold that meters against a sink (the loader)
    watch_over(w, ring, 6.0, demand=-0.1)
    assert w.reason is None


@pytest.mark.parametrize("field, bad", [("travel_deg", 0.1), ("travel_deg", 50.0), ("creep_deg", 0.0),
                                        ("creep_deg", math.nan), ("settle_s", 0.1), ("withdraw_s", -1.0),
                                        ("creep_deg", True)])
def test_bounds_outside_their_floor_and_ceiling_are_refused(field, bad):
    with pytest.raises(ValueError, match=f"rest_watch.{field}"):
        RestWatchConfig(**{field: bad})
    data = {"feedback": "pressure", "sections": {"boom": {"raise": {"P": -0.1}, "lower": {"P": -0.1}}},
            "rest_watch": {field: bad}}
    with pytest.raises(ConfigError, match=f"rest_watch.{field}"):
        parse_schedule(data, ["boom"])


def test_the_schedule_carries_the_watch_and_the_controller_uses_it():
    sched = constant_schedule(["boom"], {"boom": {"raise": (-0.5, 0, 0), "lower": (-0.5, 0, 0)}},
                              rest_watch=RestWatchConfig(creep_deg=0.3, one_way=False))
    again = parse_schedule(yaml.safe_load(sched.to_yaml()), ["boom"])
    assert again.rest_watch == RestWatchConfig(creep_deg=0.3, one_way=False)
    ctl = DampingController(["boom"], DT, again, SupervisorConfig(recovery_hold_s=0.0, recovery_ramp_s=0.0))
    assert ctl.watches[0].cfg.creep_deg == 0.3
    with pytest.raises(ConfigError, match="rest_watch.one_way"):
        parse_schedule({**yaml.safe_load(sched.to_yaml()), "rest_watch": {"one_way": "yes"}}, ["boom"])


def test_the_controller_drops_to_the_lever_when_the_boom_creeps_with_a_correction_at_rest():
    """A correction at rest on a boom that sinks under it: the current goes to exactly the lever's
    0.0 within withdraw_s of the trip, the status says why, and the next motion damps again."""
    sched = constant_schedule(["boom"], {"boom": {"raise": (-0.5, 0, 0), "lower": (-0.5, 0, 0)}})
    ctl = DampingController(["boom"], DT, sched, SupervisorConfig(recovery_hold_s=0.0, recovery_ramp_s=0.0))
    out, t_trip = [], None
    for i in range(int(6.0 / DT)):
        t = i * DT
        p = 100e5 + 15e5 * math.sin(2 * math.pi * 3.0 * t)        # keeps ringing: the correction keeps acting
        angle = 0.6 - math.radians(0.3) * max(t - 2.0, 0.0)       # and the boom sinks under it
        out.append(ctl.step([0.0], [p], [20e5], [0.0], angles=[angle], estimate_age=0.0)[0])
        if t_trip is None and ctl.status[0].withdrawn:
            t_trip = t
    out = np.array(out)
    assert t_trip is not None and "crept" in ctl.status[0].reason
    assert np.count_nonzero(out[:int(2.0 / DT)]) > 100                  # it was correcting before
    assert np.all(out[int((t_trip + 0.21) / DT):] == 0.0)               # withdrawn: the lever's exact 0.0
    moving = [ctl.step([0.5], [100e5 + 15e5 * math.sin(2 * math.pi * 3.0 * i * DT)], [20e5], [0.0],
                       angles=[0.6], estimate_age=0.0)[0] for i in range(250)]
    assert ctl.status[0].withdrawn is None and np.any(np.array(moving) != 0.5)


def test_the_hold_cuts_demands_that_carry_the_boom_away_from_its_release_angle():
    """The motion before the stop tells which way the angle goes for a raise; at rest, beyond
    hold_deg from the release angle, a demand outwards is cut and one back passes."""
    for sense in (1.0, -1.0):                                   # a boom whose angle falls when it raises, too
        w = RestWatch(RestWatchConfig(hold_deg=0.3), DT)
        for i in range(250):                                    # raising for 0.5 s: the angle moves 2 deg
            w.step(0.8, 0.6 + sense * math.radians(4.0) * i * DT)
        release = 0.6 + sense * math.radians(4.0) * 250 * DT
        assert w.step(0.0, release) == 1.0 and w.sense == sense
        assert w.hold(0.2) == 0.2 and w.hold(-0.2) == -0.2       # at the release: damping as it is
        w.step(0.0, release + sense * math.radians(0.5))        # 0.5 deg beyond it, on the raise side
        assert w.hold(0.2) == 0.0 and w.hold(-0.2) == -0.2       # raising further: cut; back: passes
        w.step(0.0, release - sense * math.radians(0.5))        # 0.5 deg on the lowering side
        assert w.hold(-0.2) == 0.0 and w.hold(0.2) == 0.2
    w = RestWatch(RestWatchConfig(), DT)                        # no motion seen: no sense, no hold
    w.step(0.0, 0.6)
    w.step(0.0, 0.7)
    assert w.hold(0.3) == 0.3
