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
from hydrodamp_common.strict_keys import VALUE, Keys, ListOf, check_keys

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
class DriverFeedback:
    """The frame in which a valve driver reports the coil currents it measured (and a fault code)."""
    message: str
    frame_id: int
    raise_signal: str
    lower_signal: str
    fault_signal: str | None
    timeout_s: float        # no feedback frame for longer: the driver is missing
    tolerance_ma: float     # measured current this far from the one sent ...
    mismatch_s: float       # ... for longer than this: the driver does not follow


@dataclass
class ValveChannel:
    section: str
    message: str
    frame_id: int
    raise_signal: str
    lower_signal: str
    counter: str | None
    period_s: float
    feedback: DriverFeedback | None = None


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


FEEDBACK_KEYS = Keys({k: VALUE for k in ("message", "raise_signal", "lower_signal", "fault_signal", "timeout_s",
                                          "tolerance_ma", "mismatch_s")},
                     {"message": "the driver's feedback frame", "raise_signal": "measured raise coil current, mA",
                      "lower_signal": "measured lower coil current, mA", "fault_signal": "the driver's fault code (optional)",
                      "timeout_s": "no frame for longer: the driver is missing (default 0.05)",
                      "tolerance_ma": "measured this far from the current sent ... (default 300)",
                      "mismatch_s": "... for longer than this: not following (default 0.1)"})
MAPPING_KEYS = Keys({
    "dbc": VALUE,
    "sensors": ListOf(Keys({k: VALUE for k in ("topic", "type", "field", "message", "signal", "scale", "offset",
                                               "timeout_s", "name")},
                           {"topic": "the topic the signal goes to", "type": ", ".join(TYPES),
                            "field": "the message field (fluid_pressure, axes[i], linear_acceleration.x, ...)",
                            "message": "DBC message", "signal": "DBC signal", "scale": "SI = signal * scale + offset",
                            "offset": "see scale", "timeout_s": "no frame for longer: stale (default 0.1)",
                            "name": "JointState: the joint's name"})),
    "valves": ListOf(Keys({"section": VALUE, "message": VALUE, "raise_signal": VALUE, "lower_signal": VALUE,
                           "counter": VALUE, "period_s": VALUE, "feedback": FEEDBACK_KEYS},
                          {"section": "the machine's section", "message": "the valve driver's command frame",
                           "raise_signal": "raise coil current, mA", "lower_signal": "lower coil current, mA",
                           "counter": "alive counter signal (optional)", "period_s": "frame period (default 0.01)",
                           "feedback": "the driver's feedback frame (every valve or none)"})),
}, {"dbc": "the DBC file, relative to the mapping", "sensors": "signal -> topic field",
    "valves": "section -> valve driver frames"})


def _feedback(db, f, where: str, dbc: str) -> DriverFeedback | None:
    if f is None:
        return None
    if not isinstance(f, dict):
        raise ConfigError(where, f, "must be a mapping")
    msg = _message(db, f.get("message"), where, dbc)
    fault = f.get("fault_signal")
    return DriverFeedback(
        message=msg.name, frame_id=msg.frame_id,
        raise_signal=_signal(msg, f.get("raise_signal"), where, dbc, "raise_signal"),
        lower_signal=_signal(msg, f.get("lower_signal"), where, dbc, "lower_signal"),
        fault_signal=_signal(msg, fault, where, dbc, "fault_signal") if fault else None,
        timeout_s=_num(f, "timeout_s", where, 0.05, positive=True),
        tolerance_ma=_num(f, "tolerance_ma", where, 300.0, positive=True),
        mismatch_s=_num(f, "mismatch_s", where, 0.1, positive=True))


def load_mapping(path: str | Path) -> Mapping:
    path = Path(path).resolve()
    data = read_yaml(path)
    try:
        check_keys(data, MAPPING_KEYS)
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
                period_s=_num(v, "period_s", where, 0.01, positive=True),
                feedback=_feedback(db, v.get("feedback"), f"{where}.feedback", dbc)))
        with_feedback = [v.feedback is not None for v in valves]
        if any(with_feedback) and not all(with_feedback):
            i = with_feedback.index(False)
            # /hydrodamp/valve/feedback carries every section: a section nobody checks would read as missing
            raise ConfigError(f"valves[{i}].feedback", None, "missing: feedback is mapped for every valve or for none")
        if not sensors and not valves:
            raise ConfigError("sensors", None, "the mapping maps nothing")
        return Mapping(dbc_path, db, sensors, valves, str(path))
    except ConfigError as e:
        if e.source:
            raise
        raise ConfigError(e.key, e.value, e.reason, str(path)) from None
