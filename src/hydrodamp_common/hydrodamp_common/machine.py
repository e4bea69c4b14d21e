"""Machine description of a valve-controlled boom (the crane's kind): schema, derived geometry, checks.

One place for the numbers that the simulator, the estimator, the controller and the tuner all need
(geometry, areas, valve maps). Importing this module pulls in numpy only, never the simulator or
numba. YAML keys carry their unit as a suffix (``bore_mm``, ``relief_pressure_bar``, ``flow_lpm``);
the dataclasses hold SI values (m, Pa, m^3/s, rad). Files are loaded by
:func:`hydrodamp_common.description.load_machine`; :func:`build` makes and checks a :class:`Machine`
from a mapping, refusing a bad one with a :class:`ConfigError` that names the key path, the value and
the reason.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .errors import ConfigError
from .schema import build_dataclass
from .units import num

# ---------------------------------------------------------------------------------------------
# Schema
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True, kw_only=True)
class Fluid:
    """Mineral oil. Bulk modulus is linear in pressure, seed Eq. 6.39: beta = K_beta p + beta_{p=0}."""
    density: float = num("kg_m3", 700, 1100, "rho")
    bulk_modulus_p0: float = num("pa", 1e8, 3e9, "beta_{p=0}, at 0 bar gauge")
    bulk_modulus_slope: float = num("", 0, 20, "K_beta = d beta / d p")
    viscosity: float = num("pa_s", 1e-3, 1.0, "mu, dynamic viscosity")
    discharge_coefficient: float = num("", 0.3, 1.0, "c_d of the orifice law, Eq. 3.16")
    vapour_pressure: float = num("bar", -1.0, 0.0, "gauge pressure below which the oil cavitates")
    laminar_transition: float = num("bar", 0.01, 10, "pressure drop below which orifice flow is laminar")


SUPPLY_KINDS = ("constant_flow", "load_sensing")


@dataclass(frozen=True, kw_only=True)
class Supply:
    """The valve's supply. ``constant_flow``: a constant flow Q_P (flow-control valve, seed 5.1) with
    the inlet-section relief valve (6.12) and open-centre valve sections. ``load_sensing``: a
    variable pump that holds p_P = max(p_LS) + margin (at least the standby pressure, at most the
    cut-off ``relief_pressure``) through a regulator of ``response_time``, and post-compensated
    closed-centre sections whose metered flow c_d A(i_n) sqrt(2 margin / rho) does not depend on the
    load while the pump's ``flow`` suffices (seed 7.1, 8.1, 9.2.2); beyond it the sections share it."""
    kind: str = field(default="constant_flow", metadata={"doc": "constant_flow or load_sensing"})
    flow: float = num("lpm", 1, 500, "Q_P delivered (constant_flow), the pump's largest flow (load_sensing)")
    relief_pressure: float = num("bar", 10, 450, "p_RVs (constant_flow), the pump's cut-off pressure (load_sensing)")
    relief_gain: float = num("lpm_per_bar", 0.01, 1000, "K_PF, Eq. 6.14")
    volume: float = num("l", 0.01, 50, "oil volume between pump (flow control) and valve inlet")
    tank_pressure: float = num("bar", 0, 20, "p_T")
    margin: float = num("bar", 1, 100, "load_sensing: p_P - p_LS, the compensated drop", 20.0)
    standby_pressure: float = num("bar", 0, 100, "load_sensing: p_P with every section closed", 25.0)
    response_time: float = num("s", 1e-3, 1.0, "load_sensing: time constant of the pump's regulator", 0.02)


@dataclass(frozen=True, kw_only=True)
class Link:
    """A rigid body of the planar chain, pivoted at the previous link's tip (or on the stand)."""
    length: float = num("m", 0.1, 30, "pivot to the next pivot (or to the tip)")
    mass: float = num("kg", 1, 1e5)
    com: list = num("m", -30, 30, "centre of mass [along, across] in the link frame from its pivot")
    inertia: float = num("kg_m2", 0, 1e6, "moment of inertia about the centre of mass")


@dataclass(frozen=True, kw_only=True)
class Joint:
    angle_name: str = field(default="q", metadata={"doc": "name published on joint_states"})
    angle_offset: float = num("deg", -360, 360, "published angle = joint angle + offset", 0.0)
    initial: float = num("deg", -360, 360, "initial published angle")


@dataclass(frozen=True, kw_only=True)
class Cylinder:
    """Differential cylinder; the bore side raises. Length L(q) from the two pin points."""
    base: list = num("m", -30, 30, "pin on the parent link (or stand), parent frame, from this joint's pivot")
    rod_end: list = num("m", -30, 30, "pin on this link, link frame, from this joint's pivot")
    bore: float = num("mm", 10, 600)
    rod: float = num("mm", 5, 500)
    stroke: float = num("m", 0.05, 10)
    retracted_length: float = num("m", 0.1, 20, "pin-to-pin length at full retraction (x = 0)")
    dead_volume_bore: float = num("l", 0.0, 100, "chamber volume at the bore-side end stop")
    dead_volume_rod: float = num("l", 0.0, 100, "chamber volume at the rod-side end stop")
    viscous_friction: float = num("n_s_m", 0, 1e7, "c_PC, Eq. 3.2 / 6.15")
    leakage: float = num("lpm_per_bar", 0, 10, "piston leakage, laminar (Eq. 6.9 lumped)")
    end_stop_stiffness: float = num("n_m", 1e5, 1e11, "contact stiffness of F_C, Eq. 6.15")
    end_stop_damping: float = num("n_s_m", 0, 1e9)


@dataclass(frozen=True, kw_only=True)
class MeteringEdge:
    """Normalised metering area against normalised spool position |y| (seed 7.5.1, Fig. 60).

    Zero below ``start`` (overlap dead band), ``max_area * shape(u)`` with
    u = (|y| - start) / (end - start) and shape(u) = c1 u + c2 u^2 + c3 u^3 + c4 u^4 in between,
    ``max_area`` above ``end`` (saturation). For the open-centre edge the area *closes*:
    ``max_area * (1 - shape(u))``.
    """
    max_area: float = num("mm2", 0.0, 5000)
    start: float = num("", 0.0, 1.0, "dead band limit, normalised current")
    end: float = num("", 0.0, 1.0, "saturation limit, normalised current")
    shape: list = num("", -10, 10, "[c1, c2, c3, c4], shape(1) = 1", [1.0, 0.0, 0.0, 0.0])


@dataclass(frozen=True, kw_only=True)
class Valve:
    """Open-centre 6-port 3-position proportional valve with pilot stage (seed 6.1-6.3, 6.20)."""
    pilot_frequency: float = num("rad_s", 10, 5000, "omega_pn of H_p(s), Eq. 6.3")
    pilot_damping: float = num("", 0.05, 5, "zeta_p")
    spool_frequency: float = num("hz", 0.5, 200, "main spool natural frequency (reduced form, 7.5.1)")
    spool_damping: float = num("", 0.05, 5)
    supply_to_workport: MeteringEdge = None  # P->R and P->L
    workport_to_tank: MeteringEdge = None    # R->T and L->T
    open_centre: MeteringEdge | None = None  # P->T, closing; none on a closed-centre (load-sensing) valve
    workport_leakage: float = num("lpm_per_bar", 0, 1, "spool clearance leakage workport -> tank")
    anti_cavitation_area: float = num("mm2", 0, 1000, "check from tank to workport")
    anti_cavitation_cracking: float = num("bar", 0, 10)
    port_relief_pressure: float = num("bar", 10, 500)
    port_relief_gain: float = num("lpm_per_bar", 0.01, 1000)


@dataclass(frozen=True, kw_only=True)
class Line:
    """Hose between the valve workport and the cylinder (or its counterbalance valve)."""
    volume: float = num("l", 0.001, 100, "oil volume on the workport side, measured by p_W")
    area: float = num("mm2", 0.1, 5000, "equivalent orifice of the line (used without a counterbalance valve)")


@dataclass(frozen=True, kw_only=True)
class CounterbalanceValve:
    """Check valve in parallel with a pilot-opened relief, seed Fig. 41, Eq. 6.18-6.19.

    Opening force balance (normalised areas): dp = A_in p_in + A_p p_pilot - p_s - A_out p_out.
    The valve opens linearly with dp until fully open at ``full_open_overpressure``; its area
    follows that target with a first-order lag ``time_constant``.
    """
    spring_setting: float = num("bar", 10, 600, "p_OVCs")
    pilot_ratio: float = num("", 0.5, 50, "A_OVCp")
    inlet_area_ratio: float = num("", 0.1, 5, "A_OVCin")
    outlet_area_ratio: float = num("", 0, 5, "A_OVCout")
    full_open_overpressure: float = num("bar", 1, 200)
    max_area: float = num("mm2", 0.1, 5000)
    time_constant: float = num("s", 1e-4, 1.0)
    check_area: float = num("mm2", 0.1, 5000, "check valve and line, lumped (R_CBV of Eq. 6.25)")
    check_cracking: float = num("bar", 0, 20)


@dataclass(frozen=True, kw_only=True)
class Section:
    """One actuated section: a link, its joint, its cylinder, its valve section, lines, counterbalance."""
    name: str = field(metadata={"doc": "topic name of the section"})
    link: Link = None
    joint: Joint = None
    cylinder: Cylinder = None
    valve: Valve = None
    line_raise: Line = None
    line_lower: Line = None
    counterbalance: CounterbalanceValve | None = None


@dataclass(frozen=True, kw_only=True)
class PressureSensor:
    """Pressure transducer, seed Table 5 (IQAN SP500, 0-500 bar, 5 ms)."""
    range_min: float = num("bar", -10, 0)
    range_max: float = num("bar", 1, 2000)
    noise: float = num("bar", 0, 50, "standard deviation of white noise")
    offset: float = num("bar", -50, 50)
    resolution: float = num("bar", 0, 50, "quantisation step, 0 = none")
    time_constant: float = num("s", 1e-5, 1.0, "first-order response lag")


@dataclass(frozen=True, kw_only=True)
class Accelerometer:
    """Accelerometer on a link (seed Table 5: +/-20 m/s^2); measures specific force in the link frame."""
    name: str = field(default="tip", metadata={"doc": "body name: topic /hydrodamp/<name>/imu"})
    link: str = field(default="", metadata={"doc": "section whose link carries it"})
    position: list = num("m", -30, 30, "[along, across] in the link frame from its pivot")
    range: float = num("m_s2", 1, 1000)
    noise: float = num("m_s2", 0, 10)
    resolution: float = num("m_s2", 0, 10)
    # the reading's two specific forces go to these Imu fields: along the boom x, across y
    message_axes = ("x", "y")


@dataclass(frozen=True, kw_only=True)
class AngleSensors:
    """Joint angle sensors, one per section (inclinometers or pin encoders): each section's published
    joint angle (its ``angle_name``) on /hydrodamp/joint_states."""
    noise: float = num("deg", 0, 5, "standard deviation of white noise")
    resolution: float = num("deg", 0, 5, "quantisation step, 0 = none")


@dataclass(frozen=True, kw_only=True)
class Sensors:
    pressure: PressureSensor = None
    accelerometers: list[Accelerometer] = field(default_factory=list)
    angles: AngleSensors | None = None


@dataclass(frozen=True, kw_only=True)
class Load:
    mass: float = num("kg", 0, 1e5, "load at the tip of the last link")
    max_mass: float = num("kg", 0, 1e5, "largest load the machine is rated for")


@dataclass(frozen=True, kw_only=True)
class Integration:
    """Fixed-step RK4; the step is justified by the convergence test (test_convergence.py)."""
    step: float = num("s", 1e-6, 1e-2)


@dataclass(frozen=True, kw_only=True)
class Machine:
    name: str = field(metadata={"doc": "machine identifier"})
    gravity: float = num("m_s2", 0, 20)
    stand_pivot: list = num("m", -30, 30, "first joint's pivot [x, y] on the stand")
    fluid: Fluid = None
    supply: Supply = None
    load: Load = None
    sections: list[Section] = field(default_factory=list)
    sensors: Sensors = None
    integration: Integration = None

    # -- convenience, SI ------------------------------------------------------------------------
    @property
    def section_names(self) -> list[str]:
        return [s.name for s in self.sections]

    def section(self, name: str) -> Section:
        for s in self.sections:
            if s.name == name:
                return s
        raise KeyError(name)

    def with_load(self, mass: float) -> "Machine":
        if not 0.0 <= mass <= max(self.load.max_mass, 0.0):
            raise ConfigError("load.mass_kg", mass, f"outside 0..{self.load.max_mass} kg")
        return dataclasses.replace(self, load=dataclasses.replace(self.load, mass=float(mass)))


# ---------------------------------------------------------------------------------------------
# Derived geometry shared by plant, estimator and controller (pure numpy)
# ---------------------------------------------------------------------------------------------

def piston_areas(c: Cylinder) -> tuple[float, float]:
    """(A_R, A_L): bore-side (raise) and annulus (lower) areas in m^2."""
    a_bore = math.pi * c.bore ** 2 / 4.0
    return a_bore, a_bore - math.pi * c.rod ** 2 / 4.0


def cylinder_length(c: Cylinder, q: float) -> float:
    """Pin-to-pin length L(q) = |R(q) b - a|, q the joint angle (rad) of the link against its parent."""
    cq, sq = math.cos(q), math.sin(q)
    dx = cq * c.rod_end[0] - sq * c.rod_end[1] - c.base[0]
    dy = sq * c.rod_end[0] + cq * c.rod_end[1] - c.base[1]
    return math.hypot(dx, dy)


def cylinder_lever(c: Cylinder, q: float) -> float:
    """dL/dq (m/rad): the moment arm of the cylinder force about the joint."""
    cq, sq = math.cos(q), math.sin(q)
    bx, by = cq * c.rod_end[0] - sq * c.rod_end[1], sq * c.rod_end[0] + cq * c.rod_end[1]
    dx, dy = bx - c.base[0], by - c.base[1]
    return (-by * dx + bx * dy) / math.hypot(dx, dy)


def joint_range(c: Cylinder) -> tuple[float, float, float]:
    """(q of the shortest pin distance, q of the longest, shortest distance): the extending branch.

    L(q)^2 = |a|^2 + |b|^2 - 2 |a| |b| cos(q + angle(b) - angle(a)) is shortest when R(q) b points
    along a, and longest half a turn later; raising extends the cylinder on that branch.
    """
    q_lo = math.atan2(c.base[1], c.base[0]) - math.atan2(c.rod_end[1], c.rod_end[0])
    return q_lo, q_lo + math.pi, cylinder_length(c, q_lo)


def angle_for_length(c: Cylinder, length: float) -> float:
    """Joint angle q on the extending branch at which the pin distance equals ``length``."""
    q_lo, q_hi, _ = joint_range(c)
    lo, hi = q_lo, q_hi
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if cylinder_length(c, mid) < length:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class SectionGeometry:
    """Stroke <-> angle relation of one section, from its cylinder pins and end stops."""
    retracted_length: float   # L_min, m (pin to pin at x = 0)
    stroke: float             # m
    q_min: float              # joint angle at x = 0, rad
    q_max: float              # joint angle at x = stroke, rad
    angle_offset: float       # published = q + offset

    def stroke_at(self, c: Cylinder, q: float) -> float:
        return cylinder_length(c, q) - self.retracted_length


def section_geometry(s: Section) -> SectionGeometry:
    """End-stop angles of a section from its cylinder's pins, retracted length and stroke."""
    c = s.cylinder
    q_lo, q_hi, l_short = joint_range(c)
    l_long = cylinder_length(c, q_hi)
    key = f"sections[{s.name}].cylinder"
    if c.retracted_length < l_short:
        raise ConfigError(f"{key}.retracted_length_m", c.retracted_length,
                          f"shorter than the pins' closest approach ({l_short:.3f} m)")
    if c.retracted_length + c.stroke > l_long:
        raise ConfigError(f"{key}.stroke_m", c.stroke,
                          f"retracted length + stroke exceeds the pins' widest spread ({l_long:.3f} m)")
    q_min = angle_for_length(c, c.retracted_length)
    q_max = angle_for_length(c, c.retracted_length + c.stroke)
    # angles are defined modulo a turn: take the branch that holds the configured initial angle
    q0 = s.joint.initial - s.joint.angle_offset
    shift = 2 * math.pi * round((q0 - 0.5 * (q_min + q_max)) / (2 * math.pi))
    return SectionGeometry(c.retracted_length, c.stroke, q_min + shift, q_max + shift, s.joint.angle_offset)


def wrap_into(q: float, lo: float, hi: float) -> float:
    """Shift q by whole turns into [lo, hi] when that is possible."""
    for k in (0, -1, 1):
        cand = q + 2 * math.pi * k
        if lo - 1e-9 <= cand <= hi + 1e-9:
            return cand
    return q


# ---------------------------------------------------------------------------------------------
# Checks
# ---------------------------------------------------------------------------------------------

def check_edge(e: MeteringEdge, key: str) -> None:
    if not e.start < e.end:
        raise ConfigError(f"{key}.start", e.start, f"must be below end ({e.end})")
    if len(e.shape) != 4:
        raise ConfigError(f"{key}.shape", e.shape, "needs 4 coefficients [c1, c2, c3, c4]")
    if abs(sum(e.shape) - 1.0) > 1e-6:
        raise ConfigError(f"{key}.shape", e.shape, "coefficients must sum to 1 (shape(1) = 1)")
    u = np.linspace(0.0, 1.0, 201)
    a = np.polyval([e.shape[3], e.shape[2], e.shape[1], e.shape[0], 0.0], u)
    if np.any(np.diff(a) < -1e-9):
        raise ConfigError(f"{key}.shape", e.shape, "area must not decrease as the spool opens")


def validate(m: Machine) -> None:
    """Checks across fields that the schema cannot express (geometry, names, ranges).

    Raises:
        ConfigError: naming the key path and the reason."""
    if not m.sections:
        raise ConfigError("sections", [], "at least one section is needed")
    if m.supply.kind not in SUPPLY_KINDS:
        raise ConfigError("supply.kind", m.supply.kind, f"must be one of {', '.join(SUPPLY_KINDS)}")
    names = m.section_names
    if len(set(names)) != len(names):
        raise ConfigError("sections", names, "section names must be unique")
    if len(m.stand_pivot) != 2:
        raise ConfigError("stand_pivot_m", m.stand_pivot, "needs [x, y]")
    if m.load.mass > m.load.max_mass:
        raise ConfigError("load.mass_kg", m.load.mass, f"above load.max_mass_kg ({m.load.max_mass})")
    for i, s in enumerate(m.sections):
        k = f"sections[{i}]"
        if len(s.link.com) != 2:
            raise ConfigError(f"{k}.link.com_m", s.link.com, "needs [along, across]")
        c = s.cylinder
        for nm in ("base", "rod_end"):
            if len(getattr(c, nm)) != 2:
                raise ConfigError(f"{k}.cylinder.{nm}_m", getattr(c, nm), "needs [x, y]")
        if c.rod >= c.bore:
            raise ConfigError(f"{k}.cylinder.rod_mm", c.rod * 1e3, f"must be smaller than the bore ({c.bore * 1e3} mm)")
        if m.supply.kind == "constant_flow" and s.valve.open_centre is None:
            raise ConfigError(f"{k}.valve.open_centre", None, "a constant_flow supply needs open-centre valve sections")
        for e in ("supply_to_workport", "workport_to_tank", "open_centre"):
            if getattr(s.valve, e) is not None:
                check_edge(getattr(s.valve, e), f"{k}.valve.{e}")
        g = section_geometry(s)
        lo, hi = math.degrees(g.q_min + g.angle_offset), math.degrees(g.q_max + g.angle_offset)
        if not lo - 1e-6 <= math.degrees(s.joint.initial) <= hi + 1e-6:
            raise ConfigError(f"{k}.joint.initial_deg", math.degrees(s.joint.initial),
                              f"outside the end stops [{lo:.1f}, {hi:.1f}] deg")
    for i, a in enumerate(m.sensors.accelerometers):
        if a.link not in names:
            raise ConfigError(f"sensors.accelerometers[{i}].link", a.link, f"not a section ({', '.join(names)})")
        if len(a.position) != 2:
            raise ConfigError(f"sensors.accelerometers[{i}].position_m", a.position, "needs [along, across]")
    pr = m.sensors.pressure
    if pr.range_min >= pr.range_max:
        raise ConfigError("sensors.pressure.range_min_bar", pr.range_min / 1e5, "must be below range_max_bar")


def build(data: dict) -> Machine:
    """A checked :class:`Machine` from a description mapping (YAML units).

    Raises:
        ConfigError: the first key that is unknown, missing, out of range or inconsistent."""
    m = build_dataclass(Machine, data, "")
    validate(m)
    return m
