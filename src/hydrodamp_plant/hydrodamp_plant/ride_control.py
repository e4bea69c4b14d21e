"""Passive ride control (PRC) of the wheel loader, seed 8.1 (Fig. 68) and 9.2 (Eq. 8.1-8.11).

Components, with the seed's numbers in Fig. 68:

- relief valve 13 on the accumulator, Eq. 8.1: Q = K_pQ (p_in - p_out) above p_crack;
- enabling valve 11, Eq. 8.3: its port towards the dynamic orifice sees p_T (off) or p_Acc (on);
- dynamic orifice 12, Eq. 8.6: p_PRC4 = p_Enabl / (tau_PRC s + 1);
- stabilizing valve 9, Eq. 8.4: the weighted pressure differential
  dp_spool = p_PRC3 - (A_PRC4 / A_PRC3) p_PRC4, with p_PRC3 = p_Acc, sets the spool position and
  the normalised areas of its four positions (Fig. 77, our piecewise-linear reading of it):

  | dp_spool | position | open |
  |---|---|---|
  | <= dp_1 = 0 | 9A, ride control | raise chamber <-> accumulator (metered), rod chamber -> tank |
  | dp_1 .. dp_2 | 9A -> 9B | the 9A paths close as the charging check opens |
  | dp_2 .. dp_3 = dp_2 + 30 bar | 9B -> 9C | raise chamber -> accumulator through the check only, closing |
  | dp_3 .. dp_4 | 9C | nothing: accumulator isolated |
  | dp_4 .. dp_4 + band | 9D | accumulator -> tank, opening |

  With the enabling valve off, p_PRC4 -> p_T and dp_spool = p_Acc: the accumulator charges from the
  raise chamber until p_Acc = dp_2 .. dp_3, and is relieved above dp_4. On, dp_spool tends to
  (1 - A4/A3) p_Acc < 0: position 9A; a fast rise of p_Acc (p_PRC4 lags) moves the spool towards
  9B/9C, which limits the flow - the "stabilizing" action. tau_PRC and dp_4 are the two parameters
  the seed could not get (9.2.1); they are chosen by optimising the passive ride (bench).
- gas accumulator 10, Table 8 (Eq. 8.7-8.11), three regimes by the oil pressure: below the precharge
  only the dead volume V/1000 of oil is compressed (8.10); between, the gas follows
  p V_gas^gamma = const (8.11, with the absolute gas pressure p + p_atm: the seed's "p - p_atm"
  would make the polytropic law depend on the gauge zero); fully charged (V_gas down to V/1000,
  8.8-8.9) the oil alone is compressed again.
"""
from __future__ import annotations

from numba import njit

P_ATM = 1.01325e5   # Pa
SPOOL_BAND = 10e5    # Pa over which the 9D opening and the 9A/9B transition edges ramp (Fig. 77)


@njit(cache=True)
def _ramp(x: float, x0: float, x1: float) -> float:
    """0 below x0, 1 above x1, linear between."""
    if x <= x0:
        return 0.0
    if x >= x1:
        return 1.0
    return (x - x0) / (x1 - x0)


@njit(cache=True)
def spool_areas(dp_spool: float, dp2: float, dp4: float) -> tuple:
    """Normalised areas (0..1) of the stabilizing valve at dp_spool (Pa), Fig. 77:
    (raise <-> accumulator metered 9A, rod -> tank 9A, raise -> accumulator check 9B, accumulator -> tank 9D)."""
    dp3 = dp2 + 30e5
    a9a = 1.0 - _ramp(dp_spool, 0.0, dp2)
    a9b = _ramp(dp_spool, 0.0, dp2) * (1.0 - _ramp(dp_spool, dp2, dp3))
    a9d = _ramp(dp_spool, dp4, dp4 + SPOOL_BAND)
    return a9a, a9a, a9b, a9d


@njit(cache=True)
def weighted_differential(p_acc: float, p_prc4: float, area_ratio_4_3: float) -> float:
    """Eq. 8.4 with p_PRC3 = p_Acc."""
    return p_acc - area_ratio_4_3 * p_prc4


@njit(cache=True)
def accumulator_compliance(p_oil: float, precharge: float, volume: float, gamma: float, beta: float) -> float:
    """d p_Acc / d V_oil (Pa/m^3) in the regime of Table 8 at oil pressure p_oil (gauge, Pa)."""
    dead = volume / 1000.0
    if p_oil < precharge:                                     # 8.10: fully discharged
        return beta / dead
    p_abs = p_oil + P_ATM
    v_gas = volume * ((precharge + P_ATM) / p_abs) ** (1.0 / gamma)
    if v_gas <= dead:                                         # 8.8-8.9: fully charged
        return beta / dead
    return gamma * p_abs / v_gas                              # 8.11: standard operation


def max_pressure(precharge: float, gamma: float) -> float:
    """Eq. 8.8: the oil pressure at which the gas is down to V/1000 (gauge, Pa)."""
    return (precharge + P_ATM) * 1000.0 ** gamma - P_ATM


def gas_volume(p_oil: float, precharge: float, volume: float, gamma: float) -> float:
    """Gas volume (m^3) at oil pressure p_oil in standard operation (for tests and the stiffness)."""
    if p_oil <= precharge:
        return volume
    return volume * ((precharge + P_ATM) / (p_oil + P_ATM)) ** (1.0 / gamma)


def gas_stiffness(p_oil: float, precharge: float, volume: float, gamma: float, area: float) -> float:
    """Linearised spring rate (N/m) the accumulator gives a piston of ``area`` at p_oil."""
    return gamma * (p_oil + P_ATM) * area * area / gas_volume(p_oil, precharge, volume, gamma)

