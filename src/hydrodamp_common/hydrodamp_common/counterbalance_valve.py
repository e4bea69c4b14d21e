"""Counterbalance (overcentre) valve, seed Fig. 41, Eq. 6.18-6.19.

A check valve lets flow into the cylinder; a pilot-opened relief lets it out. The relief opens when

    dp_OVC = A_in p_in + A_p p_pilot - p_s - A_out p_out > 0                      (6.19)

with areas normalised to the largest. Eq. 6.18 gives a flow K dp_OVC regardless of the pressure
across the valve, which would drive flow against the pressure drop. We instead read dp_OVC as the
net opening force on the poppet: its opening grows linearly from 0 at dp_OVC = 0 to full at
``full_open_overpressure`` (a first-order lag in the simulator, the poppet's dynamics) and the flow
through that opening follows the orifice law. Linearised about an operating point this is Eq. 6.18.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True)
def opening_target(p_in: float, p_pilot: float, p_out: float, spring: float, pilot_ratio: float,
                   in_ratio: float, out_ratio: float, full_open: float) -> float:
    """Steady-state normalised opening (0..1) of the relief poppet from Eq. 6.19."""
    dp = in_ratio * p_in + pilot_ratio * p_pilot - spring - out_ratio * p_out
    if dp <= 0.0:
        return 0.0
    if dp >= full_open:
        return 1.0
    return dp / full_open


def opening_pilot_pressure(p_in: float, p_out: float, spring: float, pilot_ratio: float,
                           in_ratio: float, out_ratio: float) -> float:
    """Pilot pressure at which the valve cracks open: solves dp_OVC = 0 for p_pilot."""
    return (spring + out_ratio * p_out - in_ratio * p_in) / pilot_ratio
