"""Butterworth + differences (7.5.3) against scipy and calculus; kinematics against the plant's truth."""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import sosfilt

from hydrodamp_common.description import load_machine
from hydrodamp_estimator.kinematics import AccelerometerModel, StrokeAngleMap
from hydrodamp_estimator.motion_filter import MotionFilter
from hydrodamp_plant.simulator import Simulator

CONFIG = Path(__file__).resolve().parents[3] / "config"
CRANE = load_machine(CONFIG / "crane.yaml")


def test_per_sample_filter_equals_scipy_sosfilt():
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.standard_normal(1000)) * 1e-3
    f = MotionFilter(12.0, 0.002)
    f.reset(0.0)
    ours = np.array([f.step(v)[0][0] for v in x])
    assert np.max(np.abs(ours - sosfilt(f.sos, x))) < 1e-12


def test_acceleration_of_a_sinusoid_has_the_reported_gain_and_lag():
    dt, f_sig = 0.002, 3.0
    t = np.arange(0, 4, dt)
    w = 2 * math.pi * f_sig
    x = 0.2 + 1e-3 * np.sin(w * t)
    filt = MotionFilter(12.0, dt)
    filt.reset(x[0])
    acc = np.array([filt.step(v)[2][0] for v in x])
    s = t > 1.0                                            # past the start-up transient
    amp = np.sqrt(2 * np.mean(acc[s] ** 2))
    assert amp == pytest.approx(1e-3 * w * w, rel=0.05)    # Butterworth passband, below the cut-off
    lag = filt.phase_lag_deg(f_sig)
    shifted = -1e-3 * w * w * np.sin(w * t - math.radians(lag))
    assert np.max(np.abs(acc[s] - shifted[s])) < 0.05 * 1e-3 * w * w
    assert 5.0 < lag < 60.0


def test_cutoff_beyond_nyquist_is_refused():
    with pytest.raises(ValueError, match="cutoff_hz"):
        MotionFilter(300.0, 0.002)


def test_stroke_angle_map_and_accelerometer_match_the_plant():
    sim = Simulator(CRANE.with_load(500.0), noise=False)
    kin = StrokeAngleMap(CRANE)
    for i in range(600):
        sim.step((0.0, 1.0 if i < 300 else 0.0), 0.002)
        if i % 100 != 50:
            continue
        tr = sim.truth()
        q = np.array([s.angle for s in tr.sections]) - kin.offsets
        for k, s in enumerate(tr.sections):
            assert kin.angle(k, s.stroke) == pytest.approx(q[k], abs=1e-5)
        qd = np.array([s.rate for s in tr.sections])
        qdd = np.array([s.acceleration for s in tr.sections])
        a = CRANE.sensors.accelerometers[0]
        f = AccelerometerModel(CRANE).read(q, qd, qdd, 1, *a.position)
        assert f == pytest.approx(tuple(tr.accelerometers[0]), abs=1e-6)
