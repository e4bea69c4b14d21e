"""Metering-area maps of the proportional valve (seed 7.5.1, Fig. 60; Eq. 6.11 A = f(i_n)).

Zero below the dead band (spool overlap, 42 % of current in the seed), a 4th-order polynomial
between dead band and saturation (87 %), the maximum area above. The estimator evaluates the same
maps from the same machine description, so plant and estimator share this module.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True)
def edge_area(y_abs: float, max_area: float, start: float, end: float,
              c1: float, c2: float, c3: float, c4: float) -> float:
    """Opening edge area (m^2) at normalised spool position |y| in [0, 1]."""
    if y_abs <= start:
        return 0.0
    if y_abs >= end:
        return max_area
    u = (y_abs - start) / (end - start)
    return max_area * u * (c1 + u * (c2 + u * (c3 + u * c4)))


@njit(cache=True)
def open_centre_area(y_abs: float, max_area: float, start: float, end: float,
                     c1: float, c2: float, c3: float, c4: float) -> float:
    """Open-centre P->T edge: fully open at neutral, closing between ``start`` and ``end``."""
    return max_area - edge_area(y_abs, max_area, start, end, c1, c2, c3, c4)
