"""How well a boom motion is damped: the cost J_psi of seed Eq. 6.41 and the figures around it.

    J_psi(k) = int_{t1}^{t2} |psi(k, t) - psi_D(t)| dt                                      (6.41)

psi_D is the polynomial fit of iteration 1's (the open loop's) angle over [t1, t2], of the smallest
order that meets the open-loop curve at both ends within ``end_tol`` (the seed's condition
psi_PF(t1) = psi(t1, 1), psi_PF(t2) = psi(t2, 1)): the desired motion without oscillation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial


@dataclass
class Reference:
    t1: float
    t2: float
    poly: Polynomial
    order: int = 0
    meets_ends: bool = True    # False: no order up to the limit met the open loop at t1 and t2 within end_tol

    @property
    def note(self) -> str:
        """What to tell the user about this fit ('' when it meets the seed's end condition)."""
        if self.meets_ends:
            return ""
        return (f"psi_D: no polynomial up to order {self.order} meets the open loop at t1 and t2 within "
                f"end_tol; the order-{self.order} fit is used")

    def __call__(self, t: np.ndarray) -> np.ndarray:
        return self.poly(t)


def reference_fit(t: np.ndarray, psi: np.ndarray, t1: float, t2: float, end_tol: float = 0.1,
                  max_order: int = 15) -> Reference:
    """psi_D from the open-loop run (angles in the caller's unit, end_tol in the same unit): the fit
    of the smallest order up to ``max_order`` that meets the run at t1 and t2 within ``end_tol``; if
    none does, the ``max_order`` fit with ``meets_ends`` False (its ``note`` says so).

    Raises:
        ValueError: the window holds fewer than 10 samples."""
    s = (t >= t1) & (t <= t2)
    if s.sum() < 10:
        raise ValueError(f"[t1, t2] = [{t1}, {t2}] holds fewer than 10 samples")
    e1, e2 = psi[s][0], psi[s][-1]
    for order in range(1, max_order + 1):
        p = Polynomial.fit(t[s], psi[s], order)
        if abs(p(t[s][0]) - e1) <= end_tol and abs(p(t[s][-1]) - e2) <= end_tol:
            return Reference(t1, t2, p, order, True)
    return Reference(t1, t2, p, max_order, False)


def j_psi(t: np.ndarray, psi: np.ndarray, ref: Reference) -> float:
    """Eq. 6.41 by the trapezoidal rule over [t1, t2]."""
    s = (t >= ref.t1) & (t <= ref.t2)
    return float(np.trapezoid(np.abs(psi[s] - ref(t[s])), t[s]))


def raise_time(t: np.ndarray, psi: np.ndarray, t_start: float, fraction: float = 0.9) -> float:
    """Time from the lever step to ``fraction`` of the travel to the final angle."""
    s = t >= t_start
    p0, p_end = psi[s][0], psi[-1]
    target = p0 + fraction * (p_end - p0)
    above = np.nonzero((psi[s] - target) * np.sign(p_end - p0) >= 0.0)[0]
    return float(t[s][above[0]] - t_start) if len(above) else float("nan")
