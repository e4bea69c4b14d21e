"""Flow through orifices, check valves and relief valves (seed Eq. 3.16, 6.10, 6.12).

The turbulent orifice law Q = c_d A sqrt(2 dp / rho) has an infinite slope at dp = 0, which no
fixed-step integrator survives when it connects two small volumes. We use the usual laminar
regularisation

    Q = c_d A sqrt(2/rho) dp / (dp^2 + dp_tr^2)^(1/4)

which equals Eq. 3.16 to within 1 % for |dp| > 7 dp_tr and is linear (laminar) below dp_tr.
All functions are compiled with numba because the simulator calls them ~10^7 times per episode.
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def orifice_flow(area: float, dp: float, cd: float, rho: float, dp_tr: float) -> float:
    """Signed flow (m^3/s) through a fixed area from the high to the low side; dp = p_in - p_out."""
    if area <= 0.0:
        return 0.0
    return cd * area * math.sqrt(2.0 / rho) * dp / math.sqrt(math.sqrt(dp * dp + dp_tr * dp_tr))


@njit(cache=True)
def check_valve_flow(max_area: float, dp: float, cracking: float, band: float,
                     cd: float, rho: float, dp_tr: float) -> float:
    """Check valve (seed 6.1.1.3): flow only for dp > cracking, opening fully over ``band`` Pa."""
    opening = (dp - cracking) / band
    if opening <= 0.0:
        return 0.0
    if opening > 1.0:
        opening = 1.0
    return orifice_flow(max_area * opening, dp, cd, rho, dp_tr)


@njit(cache=True)
def relief_flow(gain: float, p_in: float, setting: float) -> float:
    """Relief valve, seed Eq. 6.12-6.14: Q = K_PF (p_in - p_RVs) above the setting, else 0."""
    dp = p_in - setting
    return gain * dp if dp > 0.0 else 0.0
