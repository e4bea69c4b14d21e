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


# Where the boom went after a stop, beside how it rang: every score of a stop shows both, and a
# reduction of the ringing bought with a boom that sinks or ends elsewhere fails.
DRIFT_AFTER_S = 1.5        # the drift: from this long after the release (the stop has rung out) ...
DRIFT_WINDOW_S = 0.5       # ... each end the mean over this long
DRIFT_BOUND_DEG = 0.1      # a damped stop fails beyond this drift more than the open loop's ...
FINAL_BOUND_DEG = 0.5      # ... or this far from where the open loop ends


def drift_after_stop(t: np.ndarray, angle_deg: np.ndarray, t_release: float, t_end: float | None = None) -> float:
    """How far the boom moved after the stop had rung out (deg): the mean angle over the last
    DRIFT_WINDOW_S before ``t_end`` minus the mean over DRIFT_WINDOW_S from DRIFT_AFTER_S after the
    release; NaN if the record is too short for both windows."""
    t_end = float(t[-1]) if t_end is None else t_end
    a0 = t_release + DRIFT_AFTER_S
    if t_end - a0 < 2 * DRIFT_WINDOW_S - 0.01:
        return float("nan")
    early = (t >= a0) & (t < a0 + DRIFT_WINDOW_S)
    late = (t > t_end - DRIFT_WINDOW_S) & (t <= t_end)
    if early.sum() < 3 or late.sum() < 3:
        return float("nan")
    return float(np.mean(angle_deg[late]) - np.mean(angle_deg[early]))


def stop_fails(drift_deg: float, drift_open_loop_deg: float, final_diff_deg: float,
               from_release_deg: float = float("nan"), open_loop_from_release_deg: float = float("nan")) -> str:
    """Why a damped stop fails on where the boom went ('' if it does not): drift beyond the open
    loop's by more than DRIFT_BOUND_DEG, or a final angle more than FINAL_BOUND_DEG off the open
    loop's. Given the final angles against the angle at the release (each run's own), the stop is
    judged on those - what the stop did, not the travel a damped motion before it gained or lost
    (the moving tables' business, the tuner's travel_loss) - and a boom that ends closer to where
    the lever returned to zero than the open loop, on the same side, has not gone elsewhere."""
    why = []
    ol_drift = drift_open_loop_deg if drift_open_loop_deg == drift_open_loop_deg else 0.0
    if drift_deg == drift_deg and abs(drift_deg) > abs(ol_drift) + DRIFT_BOUND_DEG:
        why.append(f"drifts {drift_deg:+.2f} deg after the stop")
    d, o = from_release_deg, open_loop_from_release_deg
    if d == d and o == o:
        if abs(d - o) > FINAL_BOUND_DEG and not (abs(d) < abs(o) and d * o >= 0.0):
            why.append(f"ends {d - o:+.2f} deg off the open loop's stop (from the release)")
    elif final_diff_deg == final_diff_deg and abs(final_diff_deg) > FINAL_BOUND_DEG:
        why.append(f"ends {final_diff_deg:+.2f} deg off the open loop")
    return "; ".join(why)
