"""The mapping file: which DBC signal feeds which topic field, which frames drive which valve.

Loaded and checked against the DBC at start: a malformed YAML or DBC, or a mapping that names a
message or signal the DBC does not have, is refused with the key and the reason (ConfigError).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import cantools

from hydrodamp_common.config_files import read_yaml
from hydrodamp_common.errors import ConfigError

TYPES = ("FluidPressure", "Joy", "Imu", "JointState", "Bool")
FIELD_RE = {
    "Bool": re.compile(r"^data$"),
    "FluidPressure": re.compile(r"^fluid_pressure$"),
    "Joy": re.compile(r"^axes\[(\d+)\]$"),
    "Imu": re.compile(r"^linear_acceleration\.[xyz]$|^angular_velocity\.[xyz]$"),
    "JointState": re.compile(r"^position\[(\d+)\]$"),
}


@dataclass
class SensorField:
    topic: str
    type: str
    field: str
    message: str
    signal: str
    frame_id: int
    scale: float = 1.0
    offset: float = 0.0
    timeout_s: float = 0.1
    name: str = ""             # JointState joint name
    index: int = -1            # axes[i] / position[i]


@dataclass
class ValveChannel:
    section: str
    message: str
    frame_id: int
    raise_signal: str
    lower_signal: str
    counter: str | None
    period_s: float


@dataclass
class Mapping:
    dbc_path: Path
    db: cantools.database.can.Database
    sensors: list[SensorField]
    valves: list[ValveChannel]
    source: str = ""
    by_frame: dict[int, list[int]] = field(default_factory=dict)   # frame id -> sensor indices

    def __post_init__(self) -> None:
        for i, s in enumerate(self.sensors):
            self.by_frame.setdefault(s.frame_id, []).append(i)

    @property
    def topics(self) -> dict[str, str]:
        """topic -> message type, in first-mention order."""
        out: dict[str, str] = {}
        for s in self.sensors:
            out.setdefault(s.topic, s.type)
        return out


def load_dbc(path: Path) -> cantools.database.can.Database:
    try:
        return cantools.database.load_file(str(path), strict=True)
    except FileNotFoundError:
        raise ConfigError("dbc", str(path), "file not found", str(path)) from None
    except OSError as e:
        raise ConfigError("dbc", str(path), f"cannot be read ({e.strerror})", str(path)) from None
    except UnicodeDecodeError:
        raise ConfigError("dbc", str(path), "is not text: not a DBC file", str(path)) from None
    except cantools.database.errors.Error as e:   # UnsupportedDatabaseFormatError and the strict checks' errors
        # cantools quotes the offending input, which may span lines or be binary: its first line, shortened
        text = (str(e).splitlines() or [""])[0]
        text = "".join(ch if ch.isprintable() else "?" for ch in text)[:160]
        raise ConfigError("dbc", str(path), f"is not a valid DBC ({type(e).__name__}: {text})", str(path)) from None


def _num(d: dict, key: str, where: str, default: float | None = None, positive: bool = False) -> float:
    v = d.get(key, default)
    if v is None:
        raise ConfigError(f"{where}.{key}", None, "is required")
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{where}.{key}", v, "must be a number")
    if not math.isfinite(v):
        raise ConfigError(f"{where}.{key}", v, "must be finite (a NaN scale turns every reading into NaN)")
    if positive and not v > 0:
        raise ConfigError(f"{where}.{key}", v, "must be positive")
    return float(v)


def _message(db, name, where: str, dbc: str):
    try:
        return db.get_message_by_name(str(name))
    except KeyError:
        raise ConfigError(f"{where}.message", name, f"no such message in the DBC {dbc}") from None


def _signal(msg, name, where: str, dbc: str, key: str = "signal"):
    # the DBC named: a damaged or another DBC shows as a mapping that does not fit it
    if name not in [s.name for s in msg.signals]:
        raise ConfigError(f"{where}.{key}", name, f"no such signal in DBC message {msg.name} of {dbc}")
    return name


def load_mapping(path: str | Path) -> Mapping:
    path = Path(path).resolve()
    data = read_yaml(path)
    try:
        unknown = set(data) - {"dbc", "sensors", "valves"}
        if unknown:
            k = sorted(unknown)[0]
            raise ConfigError(k, data[k], "unknown key (dbc, sensors, valves)")
        if not isinstance(data.get("dbc"), str):
            raise ConfigError("dbc", data.get("dbc"), "must name the DBC file (relative to the mapping)")
        dbc_path = (path.parent / data["dbc"]).resolve()
        db = load_dbc(dbc_path)
        dbc = dbc_path.name
        sensors: list[SensorField] = []
        for i, s in enumerate(data.get("sensors") or []):
            where = f"sensors[{i}]"
            if not isinstance(s, dict):
                raise ConfigError(where, s, "must be a mapping")
            typ = s.get("type")
            if typ not in TYPES:
                raise ConfigError(f"{where}.type", typ, f"must be one of {', '.join(TYPES)}")
            fld = str(s.get("field", ""))
            m = FIELD_RE[typ].match(fld)
            if not m:
                raise ConfigError(f"{where}.field", fld, f"is not a field of {typ} this bridge fills")
            if not str(s.get("topic", "")).startswith("/"):
                raise ConfigError(f"{where}.topic", s.get("topic"), "must be an absolute topic name")
            msg = _message(db, s.get("message"), where, dbc)
            _signal(msg, s.get("signal"), where, dbc)
            if typ == "JointState" and not s.get("name"):
                raise ConfigError(f"{where}.name", s.get("name"), "a JointState field needs the joint's name")
            sensors.append(SensorField(
                topic=s["topic"], type=typ, field=fld, message=msg.name, signal=s["signal"], frame_id=msg.frame_id,
                scale=_num(s, "scale", where, 1.0), offset=_num(s, "offset", where, 0.0),
                timeout_s=_num(s, "timeout_s", where, 0.1, positive=True), name=str(s.get("name", "")),
                index=int(m.group(1)) if m.groups() else -1))
        types: dict[str, str] = {}
        for s in sensors:
            if types.setdefault(s.topic, s.type) != s.type:
                raise ConfigError(f"sensors.{s.topic}", s.type, f"topic already mapped as {types[s.topic]}")
        valves: list[ValveChannel] = []
        for i, v in enumerate(data.get("valves") or []):
            where = f"valves[{i}]"
            if not isinstance(v, dict) or not v.get("section"):
                raise ConfigError(where, v, "must be a mapping with a section")
            msg = _message(db, v.get("message"), where, dbc)
            counter = v.get("counter")
            valves.append(ValveChannel(
                section=str(v["section"]), message=msg.name, frame_id=msg.frame_id,
                raise_signal=_signal(msg, v.get("raise_signal"), where, dbc, "raise_signal"),
                lower_signal=_signal(msg, v.get("lower_signal"), where, dbc, "lower_signal"),
                counter=_signal(msg, counter, where, dbc, "counter") if counter else None,
                period_s=_num(v, "period_s", where, 0.01, positive=True)))
        if not sensors and not valves:
            raise ConfigError("sensors", None, "the mapping maps nothing")
        return Mapping(dbc_path, db, sensors, valves, str(path))
    except ConfigError as e:
        if e.source:
            raise
        raise ConfigError(e.key, e.value, e.reason, str(path)) from None
