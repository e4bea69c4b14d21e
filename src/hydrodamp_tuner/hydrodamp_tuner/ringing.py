"""The ringing after a stop, read from a recorded signal: the frequency and damping ratio of the
mode that rings when the valve has closed.

What damping depends on is the boom's frequency and decay after the lever is released; a fit of the
samples alone can match their phase with the wrong pair (a stiffer oil and a heavier link ring at the
same phase for a while and part after). So the calibration compares these two numbers, read from the
recording and from the description's replay of it, as well as the samples.

After a stop the load pressure (p_A - p_B of the section that moved) is the new static level, a slow
settling (the counterbalance valve closing, the pressure leaking off) and one or more decaying
oscillations. The matrix pencil method (Hua & Sarkar 1990) fits such a sum of damped exponentials

    y_k = sum_i a_i z_i^k,      z_i = exp(s_i dt),     f_i = |Im s_i| / 2 pi,     zeta_i = -Re s_i / |s_i|

from the signal's Hankel matrix by its singular value decomposition and an eigenproblem: linear
algebra, no starting guess, and the poles move smoothly with the signal (a finite-difference
Jacobian of them is meaningful). The mode taken is the oscillatory one in ``BAND_HZ`` that carries
the most of the window's energy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ACTIVE = 0.05          # |current| above which the lever counts as moving a section
AT_REST = 1e-3         # |current| below which the valve counts as released
SKIP_S = 0.05          # the spool's own closing, before the boom rings on its own
WINDOW_S = 3.0         # at most this much of the ringing (the next motion ends it earlier)
MIN_WINDOW_S = 1.0
STEP_S = 0.02          # the pencil's sample step: a box average of the sensor's samples
ORDER = 6              # exponentials fitted: the static level, settling and up to two oscillations
BAND_HZ = (0.2, 12.0)
MIN_SHARE = 0.02       # an oscillation smaller than this share of the window's range is the fit's, not the boom's


@dataclass(frozen=True)
class Stop:
    """One release of the lever: ``section`` moved before sample ``start``; the ringing window is
    samples [start, end)."""
    section: int
    start: int
    end: int


@dataclass(frozen=True)
class Mode:
    f_hz: float
    zeta: float
    amplitude: float      # the oscillation's initial amplitude (the signal's unit)


def stops(commands: np.ndarray, dt: float) -> list[Stop]:
    """Every release in ``commands`` (k, N) after which all valves stay at rest for at least
    ``MIN_WINDOW_S``: the section that moved last and the window up to ``WINDOW_S`` or the next
    motion."""
    cmd = np.abs(np.asarray(commands, float))
    rest = np.all(cmd < AT_REST, axis=1)
    out = []
    k = len(cmd)
    i = 1
    while i < k:
        if rest[i] and not rest[i - 1]:
            j = i
            while j < k and rest[j]:
                j += 1
            moved = np.nonzero(cmd[i - 1] >= ACTIVE)[0]
            start = i + int(round(SKIP_S / dt))
            end = min(j, i + int(round(WINDOW_S / dt)))
            if moved.size and (end - start) * dt >= MIN_WINDOW_S:
                out.append(Stop(int(moved[np.argmax(cmd[i - 1, moved])]), start, end))
            i = j
        else:
            i += 1
    return out


def pencil_poles(y: np.ndarray, order: int = ORDER) -> tuple[np.ndarray, np.ndarray]:
    """(z, a): the poles and amplitudes of the ``order`` exponentials that fit y best (matrix pencil,
    the pencil parameter a third of the samples, the rank cut at ``order``)."""
    y = np.asarray(y, float)
    n = len(y)
    L = max(order + 1, n // 3)
    Y = np.lib.stride_tricks.sliding_window_view(y, L + 1)          # (n - L, L + 1) Hankel
    _, _, vh = np.linalg.svd(Y, full_matrices=False)
    V = vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])
    vander = z[None, :] ** np.arange(n)[:, None]
    a = np.linalg.lstsq(vander, y.astype(complex), rcond=None)[0]
    return z, a


def ringing_mode(y: np.ndarray, dt: float) -> Mode | None:
    """The dominant oscillation of y sampled at dt (box-averaged to ``STEP_S`` first), or None if no
    pole in ``BAND_HZ`` oscillates."""
    q = max(1, int(round(STEP_S / dt)))
    m = len(y) // q
    if m < 3 * ORDER:
        return None
    yd = np.asarray(y[:m * q], float).reshape(m, q).mean(axis=1)
    h = q * dt
    z, a = pencil_poles(yd - yd[-1])
    s = np.log(z.astype(complex)) / h
    f = np.abs(s.imag) / (2.0 * math.pi)
    amplitude = 2.0 * np.abs(a)            # a cosine is a conjugate pair of half its amplitude each
    ok = ((s.imag > 0) & (f >= BAND_HZ[0]) & (f <= BAND_HZ[1]) & (s.real < 0)
          & (amplitude >= MIN_SHARE * max(float(np.ptp(yd)), 1e-300)))
    if not ok.any():
        return None
    # the energy each mode puts in the window: |a|^2 sum |z|^2k
    mag = np.minimum(np.abs(z), 1.0 - 1e-12)
    energy = np.abs(a) ** 2 * (1.0 - mag ** (2 * m)) / (1.0 - mag ** 2)
    i = int(np.argmax(np.where(ok, energy, -1.0)))
    return Mode(float(f[i]), float(-s[i].real / abs(s[i])), float(amplitude[i]))


def stop_modes(commands: np.ndarray, p_wr: np.ndarray, p_wl: np.ndarray, dt: float,
               at: list[Stop] | None = None) -> list[Mode | None]:
    """The ringing mode of the load pressure after each stop (``at``: default :func:`stops`)."""
    out = []
    for st in (at if at is not None else stops(commands, dt)):
        y = p_wr[st.start:st.end, st.section] - p_wl[st.start:st.end, st.section]
        out.append(ringing_mode(y, dt))
    return out
