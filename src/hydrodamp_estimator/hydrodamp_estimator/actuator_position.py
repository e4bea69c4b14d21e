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

from numba import njit

from hydrodamp_common.counterbalance_valve import opening_target
from hydrodamp_common.machine import Machine, Section, piston_areas
from hydrodamp_common.orifice import orifice_flow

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


@njit(cache=True)
def regulating_pressure(q_out, p_out, p_pilot, spring, pilot_ratio, in_ratio, out_ratio, full_open, max_area,
                        cd, rho, dp_tr):
    """Chamber pressure p_in behind a counterbalance valve that passes q_out to its outlet.

    The opening follows Eq. 6.19, o(p_in) = clip((A_in p_in + A_p p_pilot - p_s - A_out p_out) /
    dp_full, 0, 1), and the flow the orifice law through o A_max: q(p_in) grows with p_in in both
    regimes (regulating, and held fully open by a high pilot), so bisect on p_in above p_out.
    """
    if q_out <= 0.0:
        return p_out
    lo, hi = p_out, p_out + 600e5
    for _ in range(40):
        p_in = 0.5 * (lo + hi)
        o = opening_target(p_in, p_pilot, p_out, spring, pilot_ratio, in_ratio, out_ratio, full_open)
        if orifice_flow(max_area * o, p_in - p_out, cd, rho, dp_tr) < q_out:
            lo = p_in
        else:
            hi = p_in
    return 0.5 * (lo + hi)


@dataclass
class ActuatorState:
    x: float                 # stroke, m
    p_ce: float              # extension (bore) chamber, Pa
    p_cr: float              # retraction (rod) chamber, Pa
    case: MotionCase
    both_known: bool = False  # both chamber pressures follow from measurements this sample (for H7)
    positivity_violations: int = 0
    rezeroed: int = 0        # end-stop re-zeroings so far
    at_stop_for: float = 0.0


class ActuatorEstimator:
    """Blocks 2 and 3 of Fig. 45 for one section (block H8 of Fig. 18): chamber pressures and stroke.

    On the simulated 7.1 cycle with workport sensors only and sensor noise the stroke error is
    0.9-1.3 % RMS of the stroke for 0 / 500 / 1000 kg (test_h9_stroke.py).

    The seed's switching logic (see :mod:`chamber_pressure`), with what the counterbalance valves of
    the machine description add:
    - at the start of a motion oil enters a chamber only once the opposite counterbalance valve has
      opened (Eq. 6.19 with the pilot pressure measured at the workport); until then it only
      compresses the hose. Once open, the valve's own pinching is left to the pressures;
    - a chamber the workports cannot see (the bore side at rest after raising, case 3B, or before the
      first motion) holds the load statically: its pressure comes from H7's load estimate through
      Eq. 4.4 (``p_ce_static``), where the seed integrates Eq. 6.32 - that integral turns a 1 mm stroke
      error into ~80 bar (beta A / V ~ 8e9 Pa/m) and never recovers;
    - while lowering, the bore side's counterbalance valve regulates: its pressure follows from
      Eq. 6.19 and the orifice law at the flow the rod side takes in.
    """

    def __init__(self, machine: Machine, section: Section, x0: float,
                 relief_fraction: float = 0.9, end_stop_time: float = 0.1):
        c = section.cylinder
        self.a_e, self.a_r = piston_areas(c)
        self.stroke = c.stroke
        self.v_e_min = c.dead_volume_bore
        self.v_r_max = c.dead_volume_rod + self.a_r * c.stroke
        f = machine.fluid
        self.beta0, self.k_beta = f.bulk_modulus_p0, f.bulk_modulus_slope
        self.cd, self.rho, self.dp_tr = f.discharge_coefficient, f.density, f.laminar_transition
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
        self._opened = False

    def _beta(self, p: float) -> float:
        # Eq. 6.39 on the reading, never the plant's cavitation softening: sensor noise around 0 bar
        # would otherwise make beta ~ 0 and one sample move the piston by centimetres
        return self.beta0 + self.k_beta * max(p, 0.0)

    def _opening(self, p_in: float, p_pilot: float, p_out: float) -> float:
        cb = self.cbv
        return opening_target(p_in, p_pilot, p_out, cb.spring_setting, cb.pilot_ratio, cb.inlet_area_ratio,
                              cb.outlet_area_ratio, cb.full_open_overpressure)

    def _regulating_pressure(self, q_out: float, p_out: float, p_pilot: float) -> float:
        cb = self.cbv
        return regulating_pressure(q_out, p_out, p_pilot, cb.spring_setting, cb.pilot_ratio, cb.inlet_area_ratio,
                                   cb.outlet_area_ratio, cb.full_open_overpressure, cb.max_area,
                                   self.cd, self.rho, self.dp_tr)

    def step(self, q_e: float, q_r: float, p_we: float, p_wr: float, spool: float, dt: float,
             p_ce_static: float) -> ActuatorState:
        """One sample: q_e, q_r are the workport flows into the raise / lower lines (valve_flow);
        ``p_ce_static`` is the bore pressure that holds the section with H7's load (Eq. 4.4)."""
        st = self.state
        case = motion_case(spool, self.dead_band, st.case)
        if case != st.case:
            self._prev_side_pressure = None   # a new case: the previous sample's pressure is another side's
            self._opened = False              # the opposite valve has not yet opened in this motion
        if st.p_ce != st.p_ce:                # start-up: the machine holds its load statically
            st.p_ce = p_ce_static
        if st.p_cr != st.p_cr:
            st.p_cr = p_wr
        both = False
        moving = True
        if self.cbv is not None:
            chk_a, chk_c = self.cbv.check_area, self.cbv.check_cracking
            if case is MotionCase.RAISE:
                p_e = p_we - check_drop(q_e, chk_a, chk_c, self.cd, self.rho)
                self._opened = self._opened or self._opening(st.p_cr, p_we, p_wr) > 0.0
                if not self._opened:
                    q_e = q_r = 0.0
                    p_r = None
                else:                          # the rod side's valve passes what the piston pushes out
                    p_r = self._regulating_pressure(-q_r, p_wr, p_we)
                    both = True
                use_e = True
            elif case is MotionCase.LOWER:
                p_r = p_wr - check_drop(q_r, chk_a, chk_c, self.cd, self.rho)
                self._opened = self._opened or self._opening(st.p_ce, p_wr, p_we) > 0.0
                if not self._opened:
                    q_e = q_r = 0.0
                    p_e = p_ce_static
                else:
                    p_e = self._regulating_pressure(q_r * self.a_e / self.a_r, p_we, p_wr)
                    both = True
                use_e = False
            elif case is MotionCase.STOP_AFTER_LOWER:
                # the workports see a chamber only while its valve is held open (Eq. 6.19, piloted by
                # the other workport); once the lower hose bleeds down the bore valve shuts, the hoses
                # decay by the spool's leakage and the chambers keep what they held
                open_e = self._opening(st.p_ce, p_wr, p_we) > 0.0
                open_r = self._opening(st.p_cr, p_we, p_wr) > 0.0 or p_wr > st.p_cr
                p_e = p_we if open_e else None
                p_r = p_wr if open_r else None
                q_e = q_r = 0.0
                use_e, both = open_e, open_e and open_r
                moving = open_e or open_r
            else:
                p_e, p_r = p_ce_static, p_wr
                q_e = q_r = 0.0
                use_e = False
                # the rod side is seen only while the trapped raise hose pilots its valve open
                moving = self._opening(p_wr, p_we, p_wr) > 0.0
        else:
            p_e = p_we - line_drop(q_e, self.lines[0].area, self.cd, self.rho)
            p_r = p_wr - line_drop(q_r, self.lines[1].area, self.cd, self.rho)
            use_e, both = q_e >= 0.0, True

        x_prev = st.x
        if use_e:
            p_side = p_e
            prev = st.p_ce if self._prev_side_pressure is None else self._prev_side_pressure
            x, ok = stroke_extension_side(x_prev, q_e, p_side, prev, dt, self.a_e, self.v_e_min,
                                          self._beta(p_side))
        else:
            p_side = st.p_cr if p_r is None else p_r
            prev = st.p_cr if self._prev_side_pressure is None else self._prev_side_pressure
            x, ok = stroke_retraction_side(x_prev, q_r, p_side, prev, dt, self.a_r, self.v_r_max,
                                           self._beta(p_side))
        if not ok:
            st.positivity_violations += 1
        if not ok or not moving:
            x = x_prev
        self._prev_side_pressure = p_side
        # A chamber none of the above determines is shut in by its counterbalance valve while the
        # piston is held (no flow admitted): it keeps the pressure stored at the switch. The seed's
        # integration (6.27, 6.28) is not used: with beta / V ~ 10^12 Pa/m^3 it diverges on any flow error.
        if p_e is not None:
            st.p_ce = p_e
        if p_r is not None:
            st.p_cr = p_r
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
        # statics do not hold against an end stop
        st.both_known = both and 0.01 * self.stroke < st.x < 0.99 * self.stroke
        st.case = case
        return st
