"""Wheel loader description (seed chapters 8-9, Fig. 12, 68, 73-79): schema and validated loading.

A file with ``kind: wheel_loader`` is loaded by :func:`hydrodamp_common.description.load_machine`
into a :class:`WheelLoader`. It answers what the controller, the tuner and the nodes ask of a machine
(``name``, ``section_names``, ``with_load``, ``load``, ``sensors``, ``integration``), so the suite runs
it unchanged in structure. Keys carry their unit as in the crane's file; the same ConfigError.

Frames: the tractor frame has its origin at the tractor's centre of gravity, x forward, z up, and
pitches by alpha (nose up positive). The boom frame has its origin at the boom pivot, x along the
boom towards the bucket pin; beta_rel is the boom's angle in the tractor frame measured from the
downward vertical (0 = hanging straight down, 90 deg = horizontal forward; the seed's carry
position, "about 70 deg", has the bucket low in front).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from hydrodamp_common.machine import (
    Cylinder,
    Fluid,
    Integration,
    Joint,
    Link,
    Load,
    MeteringEdge,
    PressureSensor,
    check_edge,
)

from .errors import ConfigError
from .iso8608 import ISO_CLASSES
from .schema import build_dataclass
from .units import num


@dataclass(frozen=True, kw_only=True)
class Tractor:
    mass: float = num("kg", 100, 1e6, "front and rear frames, engine, cab (without boom and bucket)")
    pitch_inertia: float = num("kg_m2", 1, 1e7, "about the centre of gravity")
    front_axle: list = num("m", -20, 20, "[x, z] from the centre of gravity, tractor frame")
    rear_axle: list = num("m", -20, 20)
    boom_pivot: list = num("m", -20, 20)


@dataclass(frozen=True, kw_only=True)
class Tyre:
    """The two tyres of an axle as one parallel spring-damper (seed Fig. 12, 79); no tension."""
    stiffness: float = num("n_m", 1e4, 1e9)
    damping: float = num("n_s_m", 0, 1e7)


@dataclass(frozen=True, kw_only=True)
class Tyres:
    front: Tyre = None
    rear: Tyre = None


@dataclass(frozen=True, kw_only=True)
class LiftCylinders(Cylinder):
    """The crane's cylinder record, ``count`` in parallel lumped into one (the seed's 'boom section' x 2).

    ``base`` is the pin on the tractor (tractor frame), ``rod_end`` the pin on the boom (boom frame),
    both from the boom pivot; the dead volumes are those of all cylinders with their hoses."""
    count: float = num("", 1, 4, "cylinders in parallel", 2)


@dataclass(frozen=True, kw_only=True)
class LoadSensingValve:
    """Post-compensated flow-sharing section on a load-sensing pump (seed 8.1, Eq. 7.1, 9.2.2): the
    flow into the workport is c_d A(i_n) sqrt(2 margin / rho), load-independent while the pump can
    hold p_load + margin below its maximum pressure; the return edge is a plain orifice."""
    spool_frequency: float = num("hz", 0.5, 200, "main spool natural frequency")
    spool_damping: float = num("", 0.05, 5)
    supply_to_workport: MeteringEdge = None
    workport_to_tank: MeteringEdge = None
    margin: float = num("bar", 1, 100, "load-sensing margin p_P - p_LS, and the compensated drop")
    max_pressure: float = num("bar", 10, 500, "pump pressure cut-off")
    standby_pressure: float = num("bar", 0, 100, "pump pressure with every section in neutral")
    anti_cavitation_area: float = num("mm2", 0, 1000)
    anti_cavitation_cracking: float = num("bar", 0, 10)


@dataclass(frozen=True, kw_only=True)
class Bucket:
    mass: float = num("kg", 1, 1e5, "empty bucket")
    position: list = num("m", -20, 20, "centre of gravity of bucket and load, boom frame")
    inertia: float = num("kg_m2", 0, 1e6, "about its centre of gravity")


@dataclass(frozen=True, kw_only=True)
class RideControl:
    """Passive ride control circuit of Fig. 68 (see :mod:`ride_control` for the equations)."""
    installed: bool = field(default=True, metadata={"doc": "circuit present"})
    enabled: bool = field(default=False, metadata={"doc": "enabling valve 11 on"})
    accumulator_volume: float = num("l", 0.1, 100, "V_Acc,Available")
    precharge: float = num("bar", 1, 300)
    polytropic_exponent: float = num("", 1.0, 1.67, "gamma")
    dp2: float = num("bar", 1, 300, "Delta p_PRC,2 (sponsor's value in the seed); Delta p_PRC,3 = +30 bar")
    dp4: float = num("bar", 1, 400, "Delta p_PRC,4, undetermined in the seed: optimised (9.2.1)")
    area_ratio: float = num("", 1.0, 3.0, "A_PRC,4 / A_PRC,3")
    time_constant: float = num("s", 1e-3, 5, "tau_PRC of the dynamic orifice, optimised (9.2.1)")
    area_raise_accumulator: float = num("mm2", 0.1, 2000, "9A metered path raise chamber <-> accumulator")
    area_rod_tank: float = num("mm2", 0.1, 2000, "9A rod chamber -> tank")
    area_check: float = num("mm2", 0.1, 2000, "9B charging check")
    area_dump: float = num("mm2", 0.1, 2000, "9D accumulator -> tank")
    relief_pressure: float = num("bar", 10, 500, "p_crack of valve 13")
    relief_gain: float = num("lpm_per_bar", 0.01, 1000, "K_pQ, Eq. 8.2")


@dataclass(frozen=True, kw_only=True)
class Road:
    iso_class: str = field(default="D", metadata={"doc": "ISO 8608 class A-H (generated)"})
    length: float = num("m", 10, 1e5, "generated length (the profile repeats after it)", 400.0)
    seed: float = num("", 0, 2 ** 31, "random phases", 1)
    file: str = field(default="", metadata={"doc": "CSV of x_m, z_m instead of a generated road"})


@dataclass(frozen=True, kw_only=True)
class Drive:
    speed: float = num("kmh", 0, 60, "vehicle speed, constant")
    road: Road = None


@dataclass(frozen=True, kw_only=True)
class VerticalAccelerometer:
    """Vertical acceleration at a point (seed z_cab, z_bkt; Table 7: +/-3 g MEMS)."""
    name: str = field(default="cab", metadata={"doc": "topic /hydrodamp/<name>/imu"})
    body: str = field(default="tractor", metadata={"doc": "tractor or boom"})
    # the reading's two accelerations go to these Imu fields: forward x, vertical z
    message_axes = ("x", "z")
    position: list = num("m", -20, 20, "[x, z] in the body's frame")
    range: float = num("m_s2", 1, 1000)
    noise: float = num("m_s2", 0, 10)
    resolution: float = num("m_s2", 0, 10)


@dataclass(frozen=True, kw_only=True)
class AngleSensor:
    noise: float = num("deg", 0, 5, "beta_rel from the boom cylinder's string potentiometer")


@dataclass(frozen=True, kw_only=True)
class LoaderSensors:
    pressure: PressureSensor = None
    accelerometers: list[VerticalAccelerometer] = field(default_factory=list)
    boom_angle: AngleSensor = None


@dataclass(frozen=True, kw_only=True)
class BoomSection:
    name: str = field(default="boom", metadata={"doc": "topic name of the section"})
    angle_name: str = field(default="beta_rel", metadata={"doc": "joint name on joint_states"})
    initial: float = num("deg", 0, 180, "initial beta_rel")
    link: Link = None
    cylinder: LiftCylinders = None
    valve: LoadSensingValve = None

    @property
    def joint(self) -> Joint:
        """The crane sections' joint record (name, offset, initial angle), for code that asks for it."""
        return Joint(angle_name=self.angle_name, angle_offset=0.0, initial=self.initial)


@dataclass(frozen=True, kw_only=True)
class WheelLoader:
    kind: str = field(default="wheel_loader", metadata={"doc": "selects this schema"})
    name: str = field(metadata={"doc": "machine identifier"})
    gravity: float = num("m_s2", 0, 20)
    fluid: Fluid = None
    tractor: Tractor = None
    tyres: Tyres = None
    boom: BoomSection = None
    bucket: Bucket = None
    load: Load = None
    ride_control: RideControl = None
    drive: Drive = None
    sensors: LoaderSensors = None
    integration: Integration = None

    @property
    def section_names(self) -> list[str]:
        return [self.boom.name]

    @property
    def sections(self) -> list[BoomSection]:
        return [self.boom]

    def section(self, name: str) -> BoomSection:
        if name != self.boom.name:
            raise KeyError(name)
        return self.boom

    def with_load(self, mass: float) -> "WheelLoader":
        if not 0.0 <= mass <= max(self.load.max_mass, 0.0):
            raise ConfigError("load.mass_kg", mass, f"outside 0..{self.load.max_mass} kg")
        return dataclasses.replace(self, load=dataclasses.replace(self.load, mass=float(mass)))

    def with_ride_control(self, enabled: bool, **changes) -> "WheelLoader":
        """The same machine with the enabling valve on/off (and PRC parameters changed)."""
        return dataclasses.replace(self, ride_control=dataclasses.replace(self.ride_control, enabled=enabled, **changes))

    def with_valve(self, frequency_scale: float = 1.0, damping_scale: float = 1.0) -> "WheelLoader":
        """The same machine with the directional valve's natural frequency and damping scaled (10.3.2)."""
        v = self.boom.valve
        v = dataclasses.replace(v, spool_frequency=v.spool_frequency * frequency_scale,
                                spool_damping=v.spool_damping * damping_scale)
        return dataclasses.replace(self, boom=dataclasses.replace(self.boom, valve=v))


def cylinder_length_lever(c: LiftCylinders, beta: float) -> tuple[float, float]:
    """Pin-to-pin length L(beta_rel) and dL/dbeta (m/rad): both pins relative to the boom pivot, the
    rod end rotated by beta - 90 deg (the boom frame's x axis in the tractor frame)."""
    th = beta - math.pi / 2
    bx, bz = c.rod_end
    rx, rz = bx * math.cos(th) - bz * math.sin(th), bx * math.sin(th) + bz * math.cos(th)
    dx, dz = rx - c.base[0], rz - c.base[1]
    length = math.hypot(dx, dz)
    drx, drz = -bx * math.sin(th) - bz * math.cos(th), bx * math.cos(th) - bz * math.sin(th)
    return length, (dx * drx + dz * drz) / length


def lift_rate(beta: float, point) -> float:
    """dz/dbeta_rel (m/rad) of a boom-frame point, the tractor level: how fast raising lifts it."""
    ph = beta - math.pi / 2
    return math.cos(ph) * point[0] - math.sin(ph) * point[1]


def boom_gravity_moment(m: "WheelLoader", beta: float, load: float | None = None) -> float:
    """g sum_i m_i dz_i/dbeta of boom, bucket and ``load`` (the description's if None), tractor level:
    the moment (N m) about the boom pivot the lift cylinders hold at rest."""
    load = m.load.mass if load is None else load
    return m.gravity * (m.boom.link.mass * lift_rate(beta, m.boom.link.com)
                        + (m.bucket.mass + load) * lift_rate(beta, m.bucket.position))


def beta_range(c: LiftCylinders) -> tuple[float, float]:
    """beta_rel at full retraction and full extension (rad), searched on the branch where raising extends."""
    grid = np.radians(np.linspace(1, 179, 3561))
    lengths = np.array([cylinder_length_lever(c, b)[0] for b in grid])
    lo = grid[np.argmin(np.abs(lengths - c.retracted_length))]
    hi = grid[np.argmin(np.abs(lengths - (c.retracted_length + c.stroke)))]
    return float(lo), float(hi)


def piston_areas(c: LiftCylinders) -> tuple[float, float]:
    a_r = c.count * math.pi * c.bore ** 2 / 4
    return a_r, a_r - c.count * math.pi * c.rod ** 2 / 4


def validate(m: WheelLoader) -> None:
    """Checks across fields that the schema cannot express.

    Raises:
        ConfigError: naming the key path and the reason."""
    for nm in ("front_axle", "rear_axle", "boom_pivot"):
        if len(getattr(m.tractor, nm)) != 2:
            raise ConfigError(f"tractor.{nm}_m", getattr(m.tractor, nm), "needs [x, z]")
    if m.tractor.front_axle[0] <= m.tractor.rear_axle[0]:
        raise ConfigError("tractor.front_axle_m", m.tractor.front_axle, "must be ahead of the rear axle")
    c = m.boom.cylinder
    if c.rod >= c.bore:
        raise ConfigError("boom.cylinder.rod_mm", c.rod * 1e3, f"must be smaller than the bore ({c.bore * 1e3} mm)")
    for nm in ("supply_to_workport", "workport_to_tank"):
        check_edge(getattr(m.boom.valve, nm), f"boom.valve.{nm}")
    lo, hi = beta_range(c)
    if not lo < hi:
        raise ConfigError("boom.cylinder", "geometry", "extending the cylinder must raise the boom (beta_rel grows)")
    if not lo <= m.boom.initial <= hi:
        raise ConfigError("boom.initial_deg", math.degrees(m.boom.initial),
                          f"outside the cylinder's range [{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg")
    if m.load.mass > m.load.max_mass:
        raise ConfigError("load.mass_kg", m.load.mass, f"above load.max_mass_kg ({m.load.max_mass})")
    if not m.drive.road.file and m.drive.road.iso_class not in ISO_CLASSES:
        raise ConfigError("drive.road.iso_class", m.drive.road.iso_class, f"not an ISO 8608 class ({', '.join(ISO_CLASSES)})")
    for i, a in enumerate(m.sensors.accelerometers):
        if a.body not in ("tractor", "boom"):
            raise ConfigError(f"sensors.accelerometers[{i}].body", a.body, "must be tractor or boom")
    rc = m.ride_control
    if rc.dp4 <= rc.dp2 + 30e5:
        raise ConfigError("ride_control.dp4_bar", rc.dp4 / 1e5, f"must exceed dp2 + 30 bar ({rc.dp2 / 1e5 + 30:g})")


def build(data: dict) -> WheelLoader:
    """A checked :class:`WheelLoader` from a description mapping (YAML units).

    Raises:
        ConfigError: the first key that is unknown, missing, out of range or inconsistent."""
    m = build_dataclass(WheelLoader, data, "")
    validate(m)
    return m
