"""Oil properties: pressure-dependent bulk modulus (seed Eq. 6.39) and the density consistent with it."""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def bulk_modulus(p: float, beta0: float, k_beta: float, p_vap: float) -> float:
    """beta(p) = K_beta p + beta_{p=0} (Eq. 6.39) for p >= 0 (gauge).

    Below 0 bar gauge dissolved air comes out and the mixture softens; we let beta fall linearly to
    0.1 % of beta0 at the vapour pressure, which keeps the pressure above p_vap without a separate
    cavitation state.
    """
    if p >= 0.0:
        return beta0 + k_beta * p
    f = (p - p_vap) / (-p_vap)
    if f < 1e-3:
        f = 1e-3
    return beta0 * f


def density(p: float, rho0: float, beta0: float, k_beta: float) -> float:
    """Density consistent with Eq. 6.39 (d rho / rho = dp / beta): rho0 (beta(p)/beta0)^(1/K_beta).

    Used by the mass-conservation test; valid for p >= 0.
    """
    if k_beta == 0.0:
        return rho0 * math.exp(p / beta0)
    return rho0 * ((beta0 + k_beta * p) / beta0) ** (1.0 / k_beta)
