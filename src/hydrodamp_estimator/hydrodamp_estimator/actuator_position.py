"""Actuator position by finite differences of the pressure build-up equation (seed 6.4.3).

    x_k = + beta_e dt / D_e (Q_e + A_e x_{k-1} / dt) - (p_Ce,k - p_Ce,k-1) V_e,min / D_e      (6.37a)
    x_k = - beta_r dt / D_r (Q_r - A_r x_{k-1} / dt) + (p_Cr,k - p_Cr,k-1) V_r,max / D_r      (6.37b)
    D_e = A_e (p_Ce,k - p_Ce,k-1 + beta_e),  D_r = A_r (p_Cr,k - p_Cr,k-1 + beta_r)         (6.38)
    beta(p) = K_beta p + beta_{p=0}                                                           (6.39)

Q_e, Q_r are the flows into the chambers. Eq. 6.37 is valid while D > 0 (6.40), i.e. while the
pressure step of one sample stays below the bulk modulus; a sample that violates it keeps the
previous position and is counted. The chamber pressures come from :mod:`chamber_pressure` by motion
case; the side used is the one whose pressure is measured (seed 7.5.2). At a known end stop the
position is re-zeroed: the seed's crane rests fully retracted, and a cylinder driven against an end
stop sends the supply over its relief, which the workport sensor sees.
"""
from __future__ import annotations

from dataclasses import dataclass

from hydrodamp_plant.fluid import bulk_modulus
from hydrodamp_plant.machine import Machine, Section, piston_areas

from .chamber_pressure import MotionCase, check_drop, line_drop, motion_case


def stroke_extension_side(x_prev: float, q_e: float, p_k: float, p_prev: float, dt: float,
                          a_e: float, v_e_min: float, beta: float) -> tuple[float, bool]:
    """Eq. 6.37a with 6.38; returns (x_k, valid) where valid is condition 6.40."""
    d = a_e * (p_k - p_prev + beta)
    if d <= 0.0:
        return x_prev, False
    return beta * dt / d * (q_e + a_e * x_prev / dt) - (p_k - p_prev) * v_e_min / d, True


def stroke_retraction_side(x_prev: float, q_r: float, p_k: float, p_prev: float, dt: float,
                           a_r: float, v_r_max: float, beta: float) -> tuple[float, bool]:
    """Eq. 6.37b with 6.38; returns (x_k, valid) where valid is condition 6.40."""
    d = a_r * (p_k - p_prev + beta)
    if d <= 0.0:
        return x_prev, False
    return -beta * dt / d * (q_r - a_r * x_prev / dt) + (p_k - p_prev) * v_r_max / d, True


@dataclass
class ActuatorState:
    x: float                 # stroke, m
    p_ce: float              # extension (bore) chamber, Pa
    p_cr: float              # retraction (rod) chamber, Pa
    case: MotionCase
    positivity_violations: int = 0
    rezeroed: int = 0        # end-stop re-zeroings so far
    at_stop_for: float = 0.0


class ActuatorEstimator:
    """Blocks 2 and 3 of Fig. 45 for one section: chamber pressures and stroke from Q and p_W.

    Work in progress (issue 3): the seed's switching logic as written. On the simulated 7.1 cycle it
    does not yet reach the issue's 2 % stroke accuracy: the integrated chamber of cases 2 and 3B starts
    from an unknown pressure (valves shut at start-up, so the workports read tank pressure) and Eq. 6.32
    is stiff (beta A / V ~ 8e9 Pa/m). The next step is the H7 <-> H8 coupling of seed Fig. 18.
    """

    def __init__(self, machine: Machine, section: Section, x0: float,
                 relief_fraction: float = 0.9, end_stop_time: float = 0.1):
        c = section.cylinder
        self.a_e, self.a_r = piston_areas(c)
        self.stroke = c.stroke
        self.v_e_min = c.dead_volume_bore
        self.v_r_max = c.dead_volume_rod + self.a_r * c.stroke
        f = machine.fluid
        self.beta0, self.k_beta, self.p_vap = f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure
        self.cd, self.rho = f.discharge_coefficient, f.density
        self.cbv = section.counterbalance
        self.lines = (section.line_raise, section.line_lower)
        self.dead_band = section.valve.supply_to_workport.start
        self.relief = relief_fraction * min(machine.supply.relief_pressure, section.valve.port_relief_pressure)
        self.end_stop_time = end_stop_time
        self.x0 = x0
        self.reset()

    def reset(self, x0: float | None = None) -> None:
        self.state = ActuatorState(self.x0 if x0 is None else x0, float("nan"), float("nan"),
                                   MotionCase.STOP_AFTER_RAISE)
        self._prev_side_pressure = None

    def _beta(self, p: float) -> float:
        return bulk_modulus(p, self.beta0, self.k_beta, self.p_vap)

    def step(self, q_e: float, q_r: float, p_we: float, p_wr: float, spool: float, dt: float) -> ActuatorState:
        """One sample: q_e, q_r are the workport flows into the raise / lower lines (valve_flow)."""
        st = self.state
        case = motion_case(spool, self.dead_band, st.case)
        if case != st.case:
            self._prev_side_pressure = None   # a new case: the previous sample's pressure is another side's
        if self.cbv is not None:
            chk_a, chk_c = self.cbv.check_area, self.cbv.check_cracking
            if case is MotionCase.RAISE:
                p_e, p_r = p_we - check_drop(q_e, chk_a, chk_c, self.cd, self.rho), None
            elif case is MotionCase.LOWER:
                p_e, p_r = None, p_wr - check_drop(q_r, chk_a, chk_c, self.cd, self.rho)
            elif case is MotionCase.STOP_AFTER_LOWER:
                p_e, p_r = p_we, p_wr
                q_e = q_r = 0.0
            else:
                p_e, p_r = None, p_wr
                q_e = q_r = 0.0
        else:
            p_e = p_we - line_drop(q_e, self.lines[0].area, self.cd, self.rho)
            p_r = p_wr - line_drop(q_r, self.lines[1].area, self.cd, self.rho)
        # first sample or unknown chamber: take the workport value as the stored initial pressure
        if st.p_ce != st.p_ce:
            st.p_ce = p_we if p_e is None else p_e
        if st.p_cr != st.p_cr:
            st.p_cr = p_wr if p_r is None else p_r

        use_e = case in (MotionCase.RAISE, MotionCase.STOP_AFTER_LOWER) or self.cbv is None and q_e >= 0.0
        x_prev = st.x
        if use_e:
            p_side = p_e
            prev = st.p_ce if self._prev_side_pressure is None else self._prev_side_pressure
            x, ok = stroke_extension_side(x_prev, q_e, p_side, prev, dt, self.a_e, self.v_e_min + 0.0,
                                          self._beta(p_side))
            if self.v_e_min + self.a_e * x <= 0:
                ok = False
        else:
            p_side = p_r
            prev = st.p_cr if self._prev_side_pressure is None else self._prev_side_pressure
            x, ok = stroke_retraction_side(x_prev, q_r, p_side, prev, dt, self.a_r, self.v_r_max,
                                           self._beta(p_side))
        if not ok:
            st.positivity_violations += 1
            x = x_prev
        self._prev_side_pressure = p_side
        xdot = (x - x_prev) / dt
        # the other chamber: pressure build-up from its stored value (6.27, 6.28, 6.32)
        if use_e:
            st.p_ce = p_side
            if p_r is not None:
                st.p_cr = p_r
            else:
                v_r = max(self.v_r_max - self.a_r * x, 1e-6)
                st.p_cr += self._beta(st.p_cr) / v_r * (q_r + self.a_r * xdot) * dt
        else:
            st.p_cr = p_side
            if p_e is not None:
                st.p_ce = p_e
            else:
                v_e = max(self.v_e_min + self.a_e * x, 1e-6)
                st.p_ce += self._beta(st.p_ce) / v_e * (q_e - self.a_e * xdot) * dt
        # re-zeroing at an end stop: driven against it the supply goes over the relief
        driving = (case is MotionCase.LOWER and p_wr > self.relief) or (case is MotionCase.RAISE and p_we > self.relief)
        st.at_stop_for = st.at_stop_for + dt if driving else 0.0
        if st.at_stop_for >= self.end_stop_time:
            if case is MotionCase.LOWER and x < 0.5 * self.stroke:
                x, st.rezeroed = 0.0, st.rezeroed + 1
            elif case is MotionCase.RAISE and x > 0.8 * self.stroke:
                x, st.rezeroed = self.stroke, st.rezeroed + 1
            st.at_stop_for = -1e9  # once per push against the stop
        st.x = min(max(x, 0.0), self.stroke)
        st.case = case
        return st
