"""Seed 6.3's check: poles of the linearised machine with and without the controller - any machine,
any feedback, at the levers where the valve meters, at its saturation and at rest."""
import math
import re

import numpy as np
import pytest
import yaml

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_controller.compensator import H10Compensator
from hydrodamp_controller.gain_schedule import constant_schedule, load_schedule
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.stability import check_point, check_schedule, compensator_state_space, schedule_points

MACHINE = load_machine(resolve_config("crane"))
ANGLES = {"main_boom": math.radians(45), "outer_boom": math.radians(100)}


@pytest.mark.parametrize("lp", [None, 5.0])
def test_compensator_state_space_reproduces_the_recursion(lp):
    dt, gains = 0.002, (-0.05, 0.3, -0.002)
    comp = H10Compensator(dt, 1.0, deadband=0.0, lowpass_hz=lp)
    comp.set_gains(np.array(gains), immediately=True)
    Ac, Bc, Cc, Dc = compensator_state_space(dt, 1.0, gains, lp_cutoff_hz=lp)
    rng = np.random.default_rng(3)
    y = rng.standard_normal(300)
    comp.step(0.0)                       # primes the filters at 0, like the state-space's zero state
    x = np.zeros(len(Bc))
    for yk in y:
        u_ss = Cc @ x + Dc * yk
        x = Ac @ x + Bc * yk
        assert comp.step(yk) == pytest.approx(u_ss, rel=1e-9, abs=1e-12)


def test_a_damping_gain_damps_the_linearised_boom_and_its_mode_is_the_simulated_ring():
    """On the excavator's boom at rest after a stop (a rest table): a negative P* makes the boom's
    mode better damped than open loop; that mode is the one the simulator rings at after a stop (its
    frequency within 15 %)."""
    m = load_machine(resolve_config("excavator"))
    angles = {"boom": math.radians(35)}
    r0 = check_point(m, "boom", 250.0, angles, "rest_after_raise", (0.0, 0.0, 0.0), 1.0, delay_samples=1, lever=0.0)
    r1 = check_point(m, "boom", 250.0, angles, "rest_after_raise", (-0.05, 0.0, -0.002), 1.0, delay_samples=1, lever=0.0)
    f0, z0 = r0.open_loop.dominant()
    _, z1 = r1.closed_loop.dominant()
    assert z1 > z0 + 0.05 and not r1.flagged
    prof = OperatorProfile("stop", 4.0, {"boom": np.array([[0.0, 0.0], [0.2, 1.0], [0.9, 0.0]])}, 250.0,
                           {"boom": math.radians(30)})
    run = run_closed_loop(m, prof, None, 250.0, noise=False)
    a = run.accelerometers[run.time > 1.2, 0, 1]
    spec = np.abs(np.fft.rfft((a - a.mean()) * np.hanning(len(a))))
    f = np.fft.rfftfreq(len(a), 0.002)
    band = (f > 0.5) & (f < 30.0)
    assert f[band][np.argmax(spec[band])] == pytest.approx(f0, rel=0.15)


def test_a_destabilising_gain_is_caught():
    # positive pressure feedback at a metering lever: more flow as the pressure rises
    r = check_point(MACHINE, "outer_boom", 0.0, ANGLES, "raise", (0.2, 0.0, 0.0), 1.0, delay_samples=1)
    assert not r.stable and r.flagged
    assert r.closed_loop.max_abs > 1.05


def test_the_saturated_lever_is_no_longer_blind():
    """At the full lever the check linearises at the saturation on the closing side: a gain changes
    the closed loop there (before valve command shaping every gain was invisible at full lever)."""
    r0 = check_point(MACHINE, "outer_boom", 0.0, ANGLES, "raise", (0.0, 0.0, 0.0), 1.0, delay_samples=1, lever=1.0)
    r1 = check_point(MACHINE, "outer_boom", 0.0, ANGLES, "raise", (-0.1, 0.0, 0.0), 1.0, delay_samples=1, lever=1.0)
    assert not np.allclose(np.sort(np.abs(r1.closed_loop.z)), np.sort(np.abs(r0.closed_loop.z)), atol=1e-4)


@pytest.mark.parametrize("direction", ["rest_after_raise", "rest_after_lower"])
def test_a_rest_table_is_checked_at_rest(direction):
    m = load_machine(resolve_config("excavator"))
    angles = {"boom": math.radians(35)}
    ok = check_point(m, "boom", 250.0, angles, direction, (-0.02, 0.0, -0.002), 1.0, delay_samples=1, lever=0.0)
    bad = check_point(m, "boom", 250.0, angles, direction, (0.3, 0.0, 0.0), 1.0, delay_samples=1, lever=0.0)
    assert ok.lever == 0.0 and not ok.flagged
    assert bad.flagged


@pytest.mark.parametrize("feedback, gain", [("raise_pressure", 0.3), ("acceleration", 2.0)])
def test_the_wheel_loader_and_other_feedback_kinds_are_checked(feedback, gain):
    m = load_machine(resolve_config("wheel_loader"))
    angles = {"boom": math.radians(70)}
    zero = check_point(m, "boom", 2250.0, angles, "rest_after_raise", (0.0, 0.0, 0.0), 0.5, feedback, 1, lever=0.0)
    assert np.isfinite(zero.closed_loop.max_abs) and not zero.flagged
    wrong = check_point(m, "boom", 2250.0, angles, "rest_after_raise", (gain, 0.0, 0.0), 0.5, feedback, 1, lever=0.0)
    assert wrong.flagged, wrong.record()


def test_the_loaders_ride_is_checked_where_it_runs_with_the_lever_at_zero():
    """The loader drives with the lever at zero and no rest tables: its points are checked at rest
    (not at a full lever it never plays, where the valve meters and another mode dominates), by the
    linear model, and the schedule check covers lever 0 for the moving tables."""
    from hydrodamp_tuner.offline import stability_record
    from hydrodamp_tuner.plan import load_plan
    m = load_machine(resolve_config("wheel_loader"))
    plan = load_plan(resolve_config("tuning_wheel_loader_transport"))
    ep = next(e for e in plan.episodes if e.load == 2250.0)
    assert ep.lever == 0.0 and not ep.at_rest and ep.current == 1.0
    stab = stability_record(plan, m, ep, np.array([-0.35, 0.0]))
    assert stab["lever"] == 0.0 and "check" not in stab and not stab["flagged"]   # linear, not the stop check
    # P* far beyond the transport optimum drives the pitch mode unstable there (|z| > 1)
    far = stability_record(plan, m, ep, np.array([-1.5, 0.0]))
    assert far["flagged"] and not far["stable"]
    sched = load_schedule(config_dir() / "gain_schedule_wheel_loader_transport.yaml", m.section_names)
    assert 0.0 in {p[3] for p in schedule_points(m, sched, "boom") if p[0] == "raise"}


def test_the_points_checked_cover_interpolated_and_clamped_operating_points():
    sched = load_schedule(config_dir() / "gain_schedule_crane.yaml", MACHINE.section_names, allow_flagged=True)
    pts = schedule_points(MACHINE, sched, "outer_boom")
    loads = sorted({p[1] for p in pts})
    angles = sorted({p[2] for p in pts})
    assert 250.0 in loads and 750.0 in loads                 # between the grid's 0 / 500 / 1000 kg
    assert 115.0 in angles and min(angles) < 100.0 and max(angles) > 130.0   # between and beyond 100 / 130 deg
    levers = sorted({p[3] for p in pts if p[0] == "raise"})
    assert levers[0] > 0.42 and levers[-1] == 1.0            # inside the metering edges, and full
    assert {p[3] for p in pts if p[0].startswith("rest_")} <= {0.0}


def test_check_schedule_finds_the_table_that_destabilises_and_only_that_one():
    """Positive feedback in the raise table (every lever, load and angle it covers) is flagged;
    the lower table's zero gains are the open loop and pass."""
    m = load_machine(resolve_config("excavator"))
    sched = constant_schedule(m.section_names, {"boom": {"raise": (0.25, 0.0, 0.0), "lower": (0.0, 0.0, 0.0)}})
    flagged = [p for p in check_schedule(m, sched, "boom") if p.result.flagged]
    assert flagged and all(p.table == "raise" for p in flagged)


def test_a_flagged_point_in_a_schedule_is_refused(tmp_path):
    path = config_dir() / "gain_schedule_crane.yaml"
    d = yaml.safe_load(path.read_text())
    d["tuning"]["points"][0]["flagged"] = True
    bad = tmp_path / "flagged.yaml"
    bad.write_text(yaml.safe_dump(d))
    with pytest.raises(ConfigError, match=r"tuning.points\[0\].*stability check.*allow_flagged_gains"):
        load_schedule(bad, MACHINE.section_names)
    load_schedule(bad, MACHINE.section_names, allow_flagged=True)


def test_the_stability_command_loads_a_schedule_as_the_controller_does(tmp_path):
    """A table of the wrong shape is refused with the shape it has and the one it needs (it used to
    pass: the command read the tuning record, not the tables); a good schedule is checked."""
    import subprocess
    import sys
    d = yaml.safe_load((config_dir() / "gain_schedule_excavator.yaml").read_text())
    d["sections"]["boom"]["raise"]["P"] = [[0.0, 0.0]]
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(d))
    r = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "stability", str(bad), "--machine", "excavator",
                        "--out", str(tmp_path / "st")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "sections.boom.raise.P" in r.stderr and "shape" in r.stderr, r.stderr
    assert re.search(r"shape \[1, 2\] where the axes want \[3, 2\]", r.stderr), r.stderr


def test_a_rest_table_is_checked_behind_the_moving_tables_that_run_before_the_stop():
    """The controller runs the moving tables during the motion and the rest table after it: on the
    crane at 100 deg / 500 kg these rest gains pass after an undamped motion, and behind the shipped
    moving tables keep the valve cycling at rest (a sustained command near -0.8, the counterbalance
    valves holding the boom). The raise table there as the tuner once wrote it (P* -0.0168, D*
    0.00076 at the full lever; the shipped schedule now has zero gains at that point, whose stop
    no rest gains brought below the open loop)."""
    from hydrodamp_controller.gain_schedule import GainTable
    m = load_machine(resolve_config("crane"))
    sched = load_schedule(resolve_config("gain_schedule_crane"), m.section_names)
    motion = {"raise": GainTable((), [], np.array([-0.01684100170445704, 0.0, 0.0007628879475096833])),
              "lower": sched.tables["outer_boom"]["lower"]}
    angles = {"main_boom": math.radians(45), "outer_boom": math.radians(100)}
    gains = (-0.2, 0.0, 0.004)
    alone = check_point(m, "outer_boom", 500.0, angles, "rest_after_raise", gains, 1.0, delay_samples=1, lever=0.0)
    behind = check_point(m, "outer_boom", 500.0, angles, "rest_after_raise", gains, 1.0, delay_samples=1, lever=0.0,
                         motion=motion)
    assert not alone.flagged
    assert behind.flagged
