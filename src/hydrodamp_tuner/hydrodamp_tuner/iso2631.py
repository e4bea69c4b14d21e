"""ISO 2631-1 frequency weighting W_k (vertical, seated) and the weighted RMS acceleration a_w.

Operator exposure limits (ISO 2631-1, the EU's 2002/44/EC) are written in a_w, the RMS of the
acceleration after the weighting filter, so the wheel loader's cab is scored in it as well as in
the seed's J_cab. The filter is the standard's product of four analog sections (Annex A), with f in
Hz and s = j 2 pi f:

    band limiting   H_h = s^2 / (s^2 + w1 s / Q1 + w1^2),    H_l = w2^2 / (s^2 + w2 s / Q1 + w2^2)
                    f1 = 0.4, f2 = 100, Q1 = 1/sqrt(2)
    a-v transition  H_t = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2),  f3 = f4 = 12.5, Q4 = 0.63
    upward step     H_s = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2),
                    f5 = 2.37, Q5 = 0.91, f6 = 3.35, Q6 = 0.91

made causal and discrete by the bilinear transform (scipy), as second-order sections. The
bilinear map warps frequency near Nyquist: at 500 Hz sampling the 100 Hz band limit moves a little,
which changes W_k by under 3 % up to 40 Hz (tested against the standard's table); the loader's
accelerations live below 20 Hz.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import signal

WK = {"f1": 0.4, "f2": 100.0, "q1": 1 / math.sqrt(2), "f3": 12.5, "f4": 12.5, "q4": 0.63,
      "f5": 2.37, "q5": 0.91, "f6": 3.35, "q6": 0.91}

# ISO 2631-1 Table 3, W_k: one-third-octave band centre (Hz) -> weighting factor
WK_TABLE = {0.5: 0.418, 0.63: 0.459, 0.8: 0.477, 1.0: 0.482, 1.25: 0.484, 1.6: 0.494, 2.0: 0.531,
            2.5: 0.631, 3.15: 0.804, 4.0: 0.967, 5.0: 1.039, 6.3: 1.054, 8.0: 1.036, 10.0: 0.988,
            12.5: 0.902, 16.0: 0.768, 20.0: 0.636, 25.0: 0.513, 31.5: 0.405, 40.0: 0.314}


def wk_analog() -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of the analog W_k, highest power first."""
    w = {k: 2 * math.pi * v for k, v in WK.items() if k.startswith("f")}
    p = WK
    sections = [
        ([1.0, 0.0, 0.0], [1.0, w["f1"] / p["q1"], w["f1"] ** 2]),
        ([w["f2"] ** 2], [1.0, w["f2"] / p["q1"], w["f2"] ** 2]),
        ([1.0 / w["f3"], 1.0], [1.0 / w["f4"] ** 2, 1.0 / (p["q4"] * w["f4"]), 1.0]),
        ([1.0, w["f5"] / p["q5"], w["f5"] ** 2], [1.0, w["f6"] / p["q6"], w["f6"] ** 2]),
    ]
    b, a = np.array([1.0]), np.array([1.0])
    for nb, na in sections:
        b, a = np.polymul(b, nb), np.polymul(a, na)
    return b, a


def wk_filter(fs: float) -> np.ndarray:
    """Second-order sections of the discrete W_k at sampling rate fs (Hz)."""
    b, a = wk_analog()
    bz, az = signal.bilinear(b, a, fs)
    return signal.tf2sos(bz, az)


def weighted_rms(t: np.ndarray, a: np.ndarray, t1: float = 0.0, t2: float | None = None) -> float:
    """a_w (m/s^2): RMS over [t1, t2] of the W_k-filtered acceleration (filtered from the start, causal)."""
    fs = 1.0 / float(np.median(np.diff(t)))
    aw = signal.sosfilt(wk_filter(fs), np.asarray(a, float))
    sel = (t >= t1) & (t <= (t[-1] if t2 is None else t2))
    return float(np.sqrt(np.mean(aw[sel] ** 2)))
