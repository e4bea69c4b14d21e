"""Cylinder chamber pressures from workport pressures (seed 6.4.2, Eq. 6.24-6.33).

With counterbalance valves the relation between workport and chamber depends on the motion case
(seed naming; "extension" e = bore = raise side, "retraction" r = rod = lower side):

| case | when | p_Ce | p_Cr | stroke from |
|---|---|---|---|---|
| 1  RAISE | spool open towards raise | p_We - dp_check(Q_e) (6.25) | stored + integrated (6.27) | e side, 6.37a |
| 2  LOWER | spool open towards lower | stored + integrated (6.28) | p_Wr - dp_check(Q_r) (6.29) | r side, 6.37b |
| 3A STOP_AFTER_LOWER | spool closed, last motion lowering | p_We (6.30) | p_Wr (6.31) | e side, 6.37a |
| 3B STOP_AFTER_RAISE | spool closed, last motion raising | stored + integrated, Q_e = 0 (6.32) | p_Wr (6.33) | r side, 6.37b |

The "stroke from" column is the side choice of seed 7.5.2 (the side whose chamber pressure comes from a
measurement). The integrated pressures start from the value the chamber had when the case began
(stored at the switch, as the seed prescribes) and are reset by the next switch.
Without counterbalance valves, both chambers follow the line model 6.24 in every case.
"""
from __future__ import annotations

import math
from enum import Enum


class MotionCase(Enum):
    RAISE = "1"
    LOWER = "2"
    STOP_AFTER_LOWER = "3A"
    STOP_AFTER_RAISE = "3B"


def motion_case(spool: float, dead_band: float, previous: MotionCase) -> MotionCase:
    """The case from the estimated spool position: open beyond the dead band means motion."""
    if spool > dead_band:
        return MotionCase.RAISE
    if spool < -dead_band:
        return MotionCase.LOWER
    if previous in (MotionCase.RAISE, MotionCase.STOP_AFTER_RAISE):
        return MotionCase.STOP_AFTER_RAISE
    return MotionCase.STOP_AFTER_LOWER


def check_drop(q: float, area: float, cracking: float, cd: float, rho: float) -> float:
    """Pressure drop over the check path (R_CBV of 6.25/6.29) passing q > 0.

    A check valve passes flow once the drop exceeds its cracking pressure and is then an orifice on
    the whole drop (seed 6.1.1.3): the inverse of the orifice law on the open check, never below the
    cracking pressure. Adding the cracking pressure to the orifice drop instead biased the raise-side
    chamber pressure by -2 bar and the load estimate by -15 % on the main boom.
    """
    if q <= 0.0:
        return 0.0
    return max(cracking, 0.5 * rho * (q / (cd * area)) ** 2)


def line_drop(q: float, area: float, cd: float, rho: float) -> float:
    """Plain line (6.24) as an equivalent orifice: signed drop from workport to chamber."""
    return math.copysign(0.5 * rho * (q / (cd * area)) ** 2, q)
