"""ISO 8608 road classes: the displacement PSD of each class, which the loader's description names
and the plant's road generator (:mod:`hydrodamp_plant.road_profile`) synthesises.

    G_d(n) = G_d(n0) (n / n0)^(-w),     n0 = 0.1 cycles/m, w = 2,

with G_d(n0) the geometric mean of the class (A: 16e-6 m^3, each class 4 x the previous).
"""
from __future__ import annotations

import numpy as np

from .errors import ConfigError

N0 = 0.1  # cycles/m, ISO 8608 reference spatial frequency
ISO_CLASSES = {c: 16e-6 * 4.0 ** i for i, c in enumerate("ABCDEFGH")}  # G_d(n0), m^3


def iso_psd(n: np.ndarray | float, road_class: str, waviness: float = 2.0) -> np.ndarray:
    """G_d(n) in m^3 (m^2 per cycle/m) of an ISO 8608 class (its geometric mean).

    Raises:
        ConfigError: ``road_class`` is not A-H."""
    if road_class not in ISO_CLASSES:
        raise ConfigError("road.iso_class", road_class, f"not an ISO 8608 class ({', '.join(ISO_CLASSES)})")
    return ISO_CLASSES[road_class] * (np.asarray(n, float) / N0) ** (-waviness)
