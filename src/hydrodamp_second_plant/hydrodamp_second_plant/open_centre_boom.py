"""A boom on an open-centre valve, written apart from the suite's models: the machine the suite is proved on.

The suite's descriptions (hydrodamp_common.machine) and simulators (hydrodamp_plant) share one
structure: a closed- or open-centre spool whose supply and tank edges are the same for both ports,
lines as one volume behind one orifice, viscous friction, a rigid boom. This boom differs from that
in what real machines have and no description can express exactly:

1. **metering per port and edge, notched**: four metering edges (P->A, B->T raising; P->B, A->T
   lowering), each with its own overlap, a notch (a small area rising linearly) and then a
   progressive opening A = A_n + (A_max - A_n) u^2; the lowering edge of the load-carrying bore is
   the largest, so under load the boom goes down much faster than it goes up for the same current;
2. **open centre with load checks**: a fixed pump whose flow leaves through the centre passage until
   the spool closes it; a load check in each P->port passage lets oil in only once the pump's
   pressure exceeds the port's, and a main relief caps the pump;
3. **pilot stage with hysteresis and flow forces**: the spool's reference follows the current
   through a play of +-``pilot_play``, the spool is second order, and the flow force through the
   open meter-out edge pushes it back towards centre;
4. **hoses with resistance and distributed compliance**: each port is three volumes - the valve's
   workport (where the pressure transducer sits), the hose's middle, the cylinder chamber - joined
   by the hose's laminar-plus-turbulent resistance, each volume with its own pressure-dependent bulk
   modulus (entrained air at low pressure);
5. **stick-slip friction**: Karnopp's model, a breakaway force above the Coulomb level decaying with
   a Stribeck velocity, and sticking below a velocity threshold;
6. **a second structural mode**: the load hangs at the tip on a torsional spring to the boom (the
   boom's bending), so the tip rings at its own frequency beside the oil spring.

The state advances by fixed-step RK4 in numba (a stiff hose node needs tens of microseconds; the
control step is held, as the valve's driver holds its current). The interface is duck-typed to the
suite's simulators (``read_sensors``, ``step``, ``truth``, ``time``), returning this module's own
records with the same field names, so the suite's loop runs it unchanged.
"""
from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass, field, replace

import numba
import numpy as np

G = 9.81
P_ATM = 1e5

# every parameter in SI; the namedtuple is what the numba kernel reads
_FIELDS = (
    # mechanics
    "boom_inertia", "boom_mass_moment", "tip_mass", "tip_radius", "tip_stiffness", "tip_damping",
    "base_x", "base_y", "rod_x", "rod_y", "retracted_length", "stroke",
    # cylinder
    "bore_area", "rod_area", "dead_volume_bore", "dead_volume_rod", "viscous", "coulomb", "breakaway",
    "stribeck_v", "stick_v", "end_stiffness", "end_damping",
    # fluid
    "density", "viscosity", "cd", "laminar_dp", "beta_oil", "beta_hose", "air_pressure",
    # lines
    "port_volume", "hose_volume", "hose_length", "hose_diameter", "hose_loss_coefficient",
    # pump and valve
    "pump_flow", "pump_volume", "relief_pressure", "relief_gain", "tank_pressure",
    "centre_area", "centre_closed",
    "pa_start", "pa_end", "pa_area", "pa_notch", "pa_notch_width",
    "bt_start", "bt_end", "bt_area", "bt_notch", "bt_notch_width",
    "pb_start", "pb_end", "pb_area", "pb_notch", "pb_notch_width",
    "at_start", "at_end", "at_area", "at_notch", "at_notch_width",
    "leakage", "anti_cavitation_area", "anti_cavitation_crack",
    "spool_w", "spool_zeta", "flow_force",
)
KernelParams = namedtuple("KernelParams", _FIELDS)

# state vector
THETA, OMEGA, PHI, PHIDOT, SPOOL, SPOOL_V, P_PUMP, P_PORT_A, P_MID_A, P_BORE, P_PORT_B, P_MID_B, P_ROD, ENERGY = range(14)
N_STATE = 14


@dataclass(frozen=True)
class Edge:
    """One metering edge over the spool position x (normalised, = the current it was driven to)."""
    start: float            # overlap: no opening below
    end: float              # full opening from here
    area_mm2: float         # full opening
    notch_mm2: float        # the notch's area at its end
    notch_width: float      # spool travel of the notch


@dataclass(frozen=True)
class BoomParams:
    """The boom, as built (SI unless the name says otherwise). Defaults: a 5-6 t machine's boom on an
    open-centre valve, 60 l/min gear pump - another machine than any shipped description."""
    boom_mass_kg: float = 620.0
    boom_com_m: float = 1.7
    boom_inertia_kg_m2: float = 2400.0        # about the pivot (a 3.4 m beam: m L^2 / 3)
    tip_mass_kg: float = 380.0                # arm and bucket, hanging on the boom's bending
    tip_radius_m: float = 3.4
    tip_frequency_hz: float = 5.5             # the tip on the boom's bending, boom held, empty
    tip_damping_ratio: float = 0.02
    base_m: tuple[float, float] = (0.35, -0.80)   # cylinder base, from the pivot (ground frame)
    rod_end_m: tuple[float, float] = (1.25, -0.25)  # cylinder rod eye on the boom at theta = 0
    retracted_length_m: float = 1.10
    stroke_m: float = 0.75
    bore_mm: float = 105.0
    rod_mm: float = 60.0
    dead_volume_l: float = 0.08
    viscous_n_s_m: float = 2.5e4
    coulomb_n: float = 1800.0
    breakaway_n: float = 3200.0
    stribeck_m_s: float = 0.004
    stick_m_s: float = 2e-4
    density: float = 870.0
    viscosity_pa_s: float = 0.035
    cd: float = 0.65
    laminar_dp_bar: float = 0.8
    beta_oil_pa: float = 1.4e9
    beta_hose_pa: float = 0.55e9
    air_bar: float = 4.0                      # entrained air: beta(p) = beta (p + p_atm) / (p + p_atm + p_air)
    port_volume_l: float = 0.06
    hose_length_m: float = 3.2
    hose_diameter_mm: float = 10.0
    hose_loss_coefficient: float = 2.5        # fittings and bends, in dynamic pressures
    pump_flow_lpm: float = 60.0
    pump_volume_l: float = 0.4
    relief_bar: float = 210.0
    relief_gain_lpm_per_bar: float = 4.0
    tank_bar: float = 1.5                     # return line back-pressure
    centre_area_mm2: float = 70.0
    centre_closed: float = 0.55               # spool position where the centre passage has closed
    raise_in: Edge = Edge(0.27, 0.92, 24.0, 1.2, 0.10)      # P -> A (bore)
    raise_out: Edge = Edge(0.22, 0.88, 40.0, 2.0, 0.08)     # B (rod) -> T
    lower_in: Edge = Edge(0.24, 0.90, 22.0, 1.5, 0.08)      # P -> B
    lower_out: Edge = Edge(0.31, 0.90, 34.0, 3.5, 0.10)     # A -> T: the load's way down
    leakage_lpm_per_bar: float = 2e-4         # across the closed spool, per port
    anti_cavitation_mm2: float = 15.0
    anti_cavitation_bar: float = 0.3
    spool_hz: float = 18.0
    spool_damping: float = 0.75
    pilot_play: float = 0.012                 # hysteresis of the pilot stage, in current
    flow_force: float = 0.04                  # spool travel lost per (meter-out opening x 100 bar)
    load_kg: float = 0.0
    initial_deg: float = 35.0
    min_deg: float = -10.0
    max_deg: float = 65.0


# the same boom with its open centre closing late (0.8) and a 6 mm^2 notch on the bore's meter-out
# edge from 0.27: near the overlaps the pump cannot reach the load while the load's way down is open,
# so under load it lowers far faster than it raises for the same current - the valve on which a
# correction that swings about zero sinks the boom
SINKER = BoomParams(centre_closed=0.8, lower_out=Edge(0.27, 0.90, 34.0, 6.0, 0.06))


@dataclass(frozen=True)
class Sensors:
    """The machine's transducers: 0-500 bar on both workports and the pump, a tip accelerometer, a
    boom inclinometer."""
    pressure_noise_bar: float = 0.3
    pressure_resolution_bar: float = 0.12
    pressure_max_bar: float = 500.0
    accel_noise: float = 0.05
    accel_resolution: float = 0.01
    angle_noise_deg: float = 0.05
    angle_resolution_deg: float = 0.01


def kernel_params(b: BoomParams) -> KernelParams:
    """The SI parameter tuple the kernel reads."""
    def edge(e: Edge) -> tuple:
        return (e.start, e.end, e.area_mm2 * 1e-6, e.notch_mm2 * 1e-6, e.notch_width)

    bore, rod = math.pi / 4 * b.bore_mm ** 2 * 1e-6, math.pi / 4 * (b.bore_mm ** 2 - b.rod_mm ** 2) * 1e-6
    tip_mass = b.tip_mass_kg + b.load_kg
    # the bending's stiffness is the structure's, set by the empty tip's frequency
    k_tip = b.tip_mass_kg * b.tip_radius_m ** 2 * (2 * math.pi * b.tip_frequency_hz) ** 2
    c_tip = 2 * b.tip_damping_ratio * math.sqrt(k_tip * tip_mass * b.tip_radius_m ** 2)
    hose_area = math.pi / 4 * (b.hose_diameter_mm * 1e-3) ** 2
    return KernelParams(
        b.boom_inertia_kg_m2, b.boom_mass_kg * G * b.boom_com_m, tip_mass, b.tip_radius_m, k_tip, c_tip,
        b.base_m[0], b.base_m[1], b.rod_end_m[0], b.rod_end_m[1], b.retracted_length_m, b.stroke_m,
        bore, rod, b.dead_volume_l * 1e-3, b.dead_volume_l * 1e-3, b.viscous_n_s_m, b.coulomb_n, b.breakaway_n,
        b.stribeck_m_s, b.stick_m_s, 2e8, 2e6,
        b.density, b.viscosity_pa_s, b.cd, b.laminar_dp_bar * 1e5, b.beta_oil_pa, b.beta_hose_pa, b.air_bar * 1e5,
        b.port_volume_l * 1e-3, hose_area * b.hose_length_m, b.hose_length_m, b.hose_diameter_mm * 1e-3,
        b.hose_loss_coefficient,
        b.pump_flow_lpm / 6e4, b.pump_volume_l * 1e-3, b.relief_bar * 1e5, b.relief_gain_lpm_per_bar / 6e4 / 1e5,
        b.tank_bar * 1e5, b.centre_area_mm2 * 1e-6, b.centre_closed,
        *edge(b.raise_in), *edge(b.raise_out), *edge(b.lower_in), *edge(b.lower_out),
        b.leakage_lpm_per_bar / 6e4 / 1e5, b.anti_cavitation_mm2 * 1e-6, b.anti_cavitation_bar * 1e5,
        2 * math.pi * b.spool_hz, b.spool_damping, b.flow_force,
    )


@numba.njit(cache=True)
def edge_area(x, start, end, area, notch, width):
    """A notched, progressive metering edge: 0 to ``start``, the notch rising linearly to ``notch``
    over ``width``, then A_n + (A_max - A_n) u^2 up to ``end``."""
    if x <= start:
        return 0.0
    if x < start + width:
        return notch * (x - start) / width
    if x >= end:
        return area
    u = (x - start - width) / (end - start - width)
    return notch + (area - notch) * u * u


@numba.njit(cache=True)
def orifice(cd, area, dp, rho, dp_lam):
    """Turbulent orifice flow, laminar near zero pressure difference (no infinite conductance)."""
    return cd * area * math.sqrt(2.0 / rho) * dp / (dp * dp + dp_lam * dp_lam) ** 0.25


@numba.njit(cache=True)
def _hose(dp, p):
    """Flow through half a hose: laminar (Hagen-Poiseuille) plus the fittings' turbulent loss,
    dp = R q + K q|q| solved for q."""
    r = 128.0 * p.viscosity * (0.5 * p.hose_length) / (math.pi * p.hose_diameter ** 4)
    a = math.pi / 4.0 * p.hose_diameter ** 2
    k = p.density * 0.5 * p.hose_loss_coefficient / (2.0 * a * a)
    q = (-r + math.sqrt(r * r + 4.0 * k * abs(dp))) / (2.0 * k)
    return q if dp >= 0.0 else -q


@numba.njit(cache=True)
def _beta(beta0, p, p_air):
    pa = max(p, -0.9e5) + 1e5
    return beta0 * pa / (pa + p_air)


@numba.njit(cache=True)
def _geometry(theta, p):
    """Cylinder length L and its lever dL/dtheta at boom angle theta."""
    c, s = math.cos(theta), math.sin(theta)
    rx = c * p.rod_x - s * p.rod_y - p.base_x
    ry = s * p.rod_x + c * p.rod_y - p.base_y
    length = math.sqrt(rx * rx + ry * ry)
    drx = -s * p.rod_x - c * p.rod_y
    dry = c * p.rod_x - s * p.rod_y
    return length, (rx * drx + ry * dry) / length


@numba.njit(cache=True)
def _friction(v, f_other, p):
    """Karnopp stick-slip: the force friction adds (N) and whether the rod sticks."""
    if abs(v) < p.stick_v:
        if abs(f_other) <= p.breakaway:
            return -f_other, True
        return -math.copysign(p.breakaway, f_other), False
    level = p.coulomb + (p.breakaway - p.coulomb) * math.exp(-abs(v) / p.stribeck_v)
    return -math.copysign(level, v) - p.viscous * v, False


@numba.njit(cache=True)
def _flows(y, x, p):
    """Valve flows (m^3/s) at spool position x: into A, into B from the valve; pump relief; centre."""
    pp, pa, pb, pt = y[P_PUMP], y[P_PORT_A], y[P_PORT_B], p.tank_pressure
    rho, dpl, cd = p.density, p.laminar_dp, p.cd
    q_a = p.leakage * (pt - pa)
    q_b = p.leakage * (pt - pb)
    if x > 0.0:
        a_in = edge_area(x, p.pa_start, p.pa_end, p.pa_area, p.pa_notch, p.pa_notch_width)
        if pp > pa:                                   # the load check opens only towards the port
            q_a += orifice(cd, a_in, pp - pa, rho, dpl)
        q_b -= orifice(cd, edge_area(x, p.bt_start, p.bt_end, p.bt_area, p.bt_notch, p.bt_notch_width),
                        pb - pt, rho, dpl)
        a_in_used = a_in
    else:
        a_in = edge_area(-x, p.pb_start, p.pb_end, p.pb_area, p.pb_notch, p.pb_notch_width)
        if pp > pb:
            q_b += orifice(cd, a_in, pp - pb, rho, dpl)
        q_a -= orifice(cd, edge_area(-x, p.at_start, p.at_end, p.at_area, p.at_notch, p.at_notch_width),
                        pa - pt, rho, dpl)
        a_in_used = a_in
    q_in = 0.0
    if x > 0.0 and pp > pa:
        q_in = max(q_a, 0.0)
    elif x <= 0.0 and pp > pb:
        q_in = max(q_b, 0.0)
    closing = min(abs(x) / p.centre_closed, 1.0)
    a_c = p.centre_area * (1.0 - closing) ** 2 + 2e-8
    q_centre = orifice(cd, a_c, pp - pt, rho, dpl)
    q_relief = p.relief_gain * max(pp - p.relief_pressure, 0.0)
    # anti-cavitation checks from tank
    for k in range(2):
        pk = pa if k == 0 else pb
        if pk < pt - p.anti_cavitation_crack:
            q = orifice(cd, p.anti_cavitation_area, pt - p.anti_cavitation_crack - pk, rho, dpl)
            if k == 0:
                q_a += q
            else:
                q_b += q
    return q_a, q_b, q_in, q_centre, q_relief, a_in_used


@numba.njit(cache=True)
def _rhs(y, ref, p, dy):
    theta, omega, phi, phidot = y[THETA], y[OMEGA], y[PHI], y[PHIDOT]
    x, xv = y[SPOOL], y[SPOOL_V]
    length, lever = _geometry(theta, p)
    s = length - p.retracted_length
    v = lever * omega
    # chambers and hoses
    v_bore = p.dead_volume_bore + p.bore_area * s
    v_rod = p.dead_volume_rod + p.rod_area * (p.stroke - s)
    q_a, q_b, q_in, q_centre, q_relief, _ = _flows(y, x, p)
    q_a1 = _hose(y[P_PORT_A] - y[P_MID_A], p)
    q_a2 = _hose(y[P_MID_A] - y[P_BORE], p)
    q_b1 = _hose(y[P_PORT_B] - y[P_MID_B], p)
    q_b2 = _hose(y[P_MID_B] - y[P_ROD], p)
    half = 0.5 * p.hose_volume
    bh, bo, air = p.beta_hose, p.beta_oil, p.air_pressure
    dy[P_PUMP] = _beta(bo, y[P_PUMP], air) / p.pump_volume * (p.pump_flow - q_in - q_centre - q_relief)
    dy[P_PORT_A] = _beta(bh, y[P_PORT_A], air) / (p.port_volume + 0.5 * half) * (q_a - q_a1)
    dy[P_MID_A] = _beta(bh, y[P_MID_A], air) / half * (q_a1 - q_a2)
    dy[P_BORE] = _beta(bo, y[P_BORE], air) / (v_bore + 0.5 * half) * (q_a2 - p.bore_area * v)
    dy[P_PORT_B] = _beta(bh, y[P_PORT_B], air) / (p.port_volume + 0.5 * half) * (q_b - q_b1)
    dy[P_MID_B] = _beta(bh, y[P_MID_B], air) / half * (q_b1 - q_b2)
    dy[P_ROD] = _beta(bo, y[P_ROD], air) / (v_rod + 0.5 * half) * (q_b2 + p.rod_area * v)
    for k in (P_PORT_A, P_MID_A, P_BORE, P_PORT_B, P_MID_B, P_ROD, P_PUMP):
        if y[k] < -0.9e5 and dy[k] < 0.0:            # vapour pressure: the volume cavitates instead
            dy[k] = 0.0
    # mechanics: the boom with the tip on its bending (a second mode)
    f_cyl = y[P_BORE] * p.bore_area - y[P_ROD] * p.rod_area
    if s < 0.0:
        f_cyl += -p.end_stiffness * s - p.end_damping * v
    elif s > p.stroke:
        f_cyl += -p.end_stiffness * (s - p.stroke) - p.end_damping * v
    t_spring = p.tip_stiffness * phi + p.tip_damping * phidot
    t_other = f_cyl * lever - p.boom_mass_moment * math.cos(theta) + t_spring
    f_fric, stuck = _friction(v, t_other / lever, p)
    j_tip = p.tip_mass * p.tip_radius ** 2
    alpha = 0.0
    if stuck:
        alpha = -omega / 2e-3                  # bleed what is left of the motion
    else:
        alpha = (t_other + f_fric * lever) / p.boom_inertia
    dy[THETA] = omega
    dy[OMEGA] = alpha
    dy[PHI] = phidot
    dy[PHIDOT] = (-p.tip_mass * G * p.tip_radius * math.cos(theta + phi) - t_spring) / j_tip - alpha
    # spool: second order towards the pilot's reference, flow force towards centre
    a_out = 0.0
    if x > 0.0:
        a_out = edge_area(x, p.bt_start, p.bt_end, p.bt_area, p.bt_notch, p.bt_notch_width) / p.bt_area
        dp_out = y[P_PORT_B] - p.tank_pressure
    else:
        a_out = edge_area(-x, p.at_start, p.at_end, p.at_area, p.at_notch, p.at_notch_width) / p.at_area
        dp_out = y[P_PORT_A] - p.tank_pressure
    target = ref - math.copysign(p.flow_force * a_out * max(dp_out, 0.0) / 1e7, x)
    w = p.spool_w
    dy[SPOOL] = xv
    dy[SPOOL_V] = w * w * (target - x) - 2.0 * p.spool_zeta * w * xv
    dy[ENERGY] = y[P_PUMP] * p.pump_flow


@numba.njit(cache=True)
def advance(y, ref, p, h, n):
    """n RK4 steps of h with the pilot's reference held."""
    k1 = np.empty_like(y)
    k2 = np.empty_like(y)
    k3 = np.empty_like(y)
    k4 = np.empty_like(y)
    tmp = np.empty_like(y)
    for _ in range(n):
        _rhs(y, ref, p, k1)
        for j in range(y.size):
            tmp[j] = y[j] + 0.5 * h * k1[j]
        _rhs(tmp, ref, p, k2)
        for j in range(y.size):
            tmp[j] = y[j] + 0.5 * h * k2[j]
        _rhs(tmp, ref, p, k3)
        for j in range(y.size):
            tmp[j] = y[j] + h * k3[j]
        _rhs(tmp, ref, p, k4)
        for j in range(y.size):
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return y


@numba.njit(cache=True)
def outputs(y, ref, p):
    """(stroke, stroke rate, tip acceleration tangential, tip specific force [along, across], pump flow in)."""
    dy = np.empty_like(y)
    _rhs(y, ref, p, dy)
    length, lever = _geometry(y[THETA], p)
    q = _flows(y, y[SPOOL], p)
    return length - p.retracted_length, lever * y[OMEGA], dy[OMEGA] + dy[PHIDOT], q[2]


@dataclass
class SectionTruth:
    angle: float
    rate: float
    stroke: float
    stroke_rate: float
    p_wr: float
    p_wl: float
    p_cr: float
    p_cl: float
    spool: float
    tip_deflection: float


@dataclass
class Truth:
    time: float
    sections: list[SectionTruth]
    p_supply: float
    p_tank: float
    supply_power: float
    supply_energy: float
    accelerometers: np.ndarray


@dataclass
class Reading:
    p_wr: np.ndarray
    p_wl: np.ndarray
    p_supply: float
    p_tank: float
    accelerometers: np.ndarray     # one row [f_along, f_across, omega] at the tip
    angles: np.ndarray             # the inclinometer, rad


@dataclass
class OpenCentreBoom:
    """The boom, stepped like the suite's simulators: ``step(current, duration)`` holds the current
    (normalised, [-1, 1]) for ``duration``; ``read_sensors`` gives what the transducers report."""
    params: BoomParams = field(default_factory=BoomParams)
    sensors: Sensors = field(default_factory=Sensors)
    seed: int | None = 0
    noise: bool = True
    substep_s: float = 2.5e-5
    section_names: tuple[str, ...] = ("boom",)

    def __post_init__(self) -> None:
        self.kernel = kernel_params(self.params)
        self.rng = np.random.default_rng(self.seed)
        self.reset()

    def with_load(self, load_kg: float) -> "OpenCentreBoom":
        return OpenCentreBoom(replace(self.params, load_kg=load_kg), self.sensors, self.seed, self.noise, self.substep_s)

    def reset(self, angle_deg: float | None = None) -> None:
        """At rest at ``angle_deg`` (the params' initial angle if None), the valve centred, the load
        carried by the bore's pressure; then a second at rest to settle the hoses and the pump."""
        p, b = self.kernel, self.params
        theta = math.radians(b.initial_deg if angle_deg is None else angle_deg)
        y = np.zeros(N_STATE)
        y[THETA] = theta
        y[PHI] = -p.tip_mass * G * p.tip_radius * math.cos(theta) / p.tip_stiffness
        _, lever = _geometry(theta, p)
        p_rod = 8e5
        torque = p.boom_mass_moment * math.cos(theta) - p.tip_stiffness * y[PHI]
        p_bore = (torque / lever + p_rod * p.rod_area) / p.bore_area
        y[P_PORT_A] = y[P_MID_A] = y[P_BORE] = p_bore
        y[P_PORT_B] = y[P_MID_B] = y[P_ROD] = p_rod
        y[P_PUMP] = p.tank_pressure + 5e5
        self.y, self.ref, self.time, self._current = y, 0.0, 0.0, 0.0
        self._advance(1.0)
        self.time = 0.0
        self.y[ENERGY] = 0.0

    def _advance(self, duration: float) -> None:
        n = max(1, int(round(duration / self.substep_s)))
        advance(self.y, self.ref, self.kernel, duration / n, n)

    def step(self, command, duration: float) -> None:
        i = float(np.clip(np.asarray(command, float).reshape(-1)[0], -1.0, 1.0))
        play = self.params.pilot_play
        # the pilot's play: its output moves only once the current has crossed the band around it
        if i > self.ref + play:
            self.ref = i - play
        elif i < self.ref - play:
            self.ref = i + play
        if i == 0.0 and abs(self.ref) <= play:
            self.ref = 0.0                    # a de-energised coil: the spool's springs centre it
        self._current = i
        self._advance(duration)
        self.time += duration

    def truth(self) -> Truth:
        y, p = self.y, self.kernel
        stroke, rate, tip_acc, q_in = outputs(y, self.ref, p)
        sec = SectionTruth(y[THETA], y[OMEGA], stroke, rate, y[P_PORT_A], y[P_PORT_B], y[P_BORE], y[P_ROD],
                           y[SPOOL], y[PHI])
        return Truth(self.time, [sec], y[P_PUMP], p.tank_pressure, y[P_PUMP] * p.pump_flow, y[ENERGY],
                     self._tip(tip_acc))

    def _tip(self, tip_acc: float) -> np.ndarray:
        y, p = self.y, self.kernel
        a = y[THETA] + y[PHI]
        w = y[OMEGA] + y[PHIDOT]
        # specific force at the tip in the tip's frame: along the link (centripetal) and across it
        along = -p.tip_radius * w * w + G * math.sin(a)
        across = p.tip_radius * tip_acc + G * math.cos(a)
        return np.array([[along, across, w]])

    def read_sensors(self) -> Reading:
        y, p, s = self.y, self.kernel, self.sensors
        _, _, tip_acc, _ = outputs(y, self.ref, p)
        acc = self._tip(tip_acc)
        pr = np.array([y[P_PORT_A], y[P_PORT_B], y[P_PUMP]])
        ang = np.array([y[THETA]])
        if self.noise:
            r = self.rng
            pr = pr + s.pressure_noise_bar * 1e5 * r.standard_normal(3)
            acc[0, :2] += s.accel_noise * r.standard_normal(2)
            ang = ang + math.radians(s.angle_noise_deg) * r.standard_normal(1)
        res = s.pressure_resolution_bar * 1e5
        pr = np.clip(np.round(pr / res) * res, 0.0, s.pressure_max_bar * 1e5)
        acc[0, :2] = np.round(acc[0, :2] / s.accel_resolution) * s.accel_resolution
        ang = np.round(ang / math.radians(s.angle_resolution_deg)) * math.radians(s.angle_resolution_deg)
        return Reading(pr[:1], pr[1:2], float(pr[2]), p.tank_pressure, acc, ang)


def loop_plant(params: BoomParams | None = None, sensors: Sensors | None = None):
    """The boom as the suite's in-process loop takes a plant (hydrodamp_tuner.closed_loop's ``plant``):
    ``(load, seed, noise, initial_angles) -> OpenCentreBoom`` at rest at the profile's angle."""
    def make(load: float, seed: int | None, noise: bool, initial_angles: dict | None) -> OpenCentreBoom:
        b = replace(params or BoomParams(), load_kg=load)
        if initial_angles and "boom" in initial_angles:
            b = replace(b, initial_deg=math.degrees(initial_angles["boom"]))
        return OpenCentreBoom(b, sensors or Sensors(), seed, noise)
    return make
