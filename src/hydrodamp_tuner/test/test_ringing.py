"""The ringing after a stop read from a signal: against damped sinusoids of known frequency and
damping ratio, with the settling and noise a load pressure carries, and against the linear
oscillator's analytic frequency on the simulated boom's own pressures."""
import math

import numpy as np
import pytest

from hydrodamp_tuner import ringing as R


@pytest.mark.parametrize("f_hz, zeta", [(1.2, 0.05), (2.5, 0.15), (4.0, 0.02)])
def test_a_damped_sinusoid_on_a_settling_level_is_read_within_a_percent(f_hz, zeta):
    """The damped frequency f = Im s / 2 pi and zeta = -Re s / |s| of y = e^(Re s t) cos(Im s t + phi),
    on a static level with an exponential settling and sensor noise of 1/15 of the amplitude."""
    rng = np.random.default_rng(3)
    dt = 0.002
    t = np.arange(0.0, 2.5, dt)
    wd = 2 * math.pi * f_hz
    sigma = zeta * wd / math.sqrt(1 - zeta * zeta)
    y = 80e5 + 3e5 * np.exp(-sigma * t) * np.cos(wd * t + 0.4) + 2e5 * np.exp(-t / 0.3) + rng.normal(0, 0.2e5, t.size)
    m = R.ringing_mode(y, dt)
    assert m.f_hz == pytest.approx(f_hz, rel=0.01)
    assert m.zeta == pytest.approx(zeta, abs=0.006)
    assert m.amplitude == pytest.approx(3e5, rel=0.1)      # the cosine's initial amplitude


def test_a_signal_that_only_settles_has_no_ringing():
    t = np.arange(0.0, 2.0, 0.002)
    assert R.ringing_mode(50e5 + 4e5 * np.exp(-t / 0.2), 0.002) is None


def test_stops_are_the_releases_followed_by_rest_and_the_window_ends_at_the_next_motion():
    dt = 0.01
    c = np.zeros((800, 2))
    c[50:150, 0] = 0.8          # a motion, released at 150, rest until 300
    c[300:320, 1] = -0.5        # the other section, released at 320: rest to the end (480 samples)
    c[700:705, 0] = 0.5         # released at 705: 95 samples of rest, too short to count
    st = R.stops(c, dt)
    skip = round(R.SKIP_S / dt)
    assert st == [R.Stop(0, 150 + skip, 300), R.Stop(1, 320 + skip, 320 + round(R.WINDOW_S / dt))]


def test_the_ringing_of_a_mass_on_an_oil_spring_is_its_analytic_frequency():
    """A mass m on an oil column of stiffness k = beta A^2 / V with viscous friction b rings at
    f = sqrt(k/m - (b/2m)^2) / 2 pi with zeta = b / (2 sqrt(k m)); its chamber pressure (p = k x / A
    about the static level) is what the pencil reads."""
    beta, area, volume, mass, b = 1.0e9, 2.0e-3, 1.5e-3, 2000.0, 4000.0
    k = beta * area ** 2 / volume
    dt = 0.002
    t = np.arange(0.0, 2.5, dt)
    wn = math.sqrt(k / mass)
    zeta = b / (2 * math.sqrt(k * mass))
    wd = wn * math.sqrt(1 - zeta ** 2)
    x = 0.004 * np.exp(-zeta * wn * t) * np.cos(wd * t)          # released from 4 mm, at rest
    p = 100e5 + k * x / area
    m = R.ringing_mode(p, dt)
    assert m.f_hz == pytest.approx(wd / (2 * math.pi), rel=0.005)
    assert m.zeta == pytest.approx(zeta, abs=0.003)
