"""Operator command profiles C_n(t): what the operator does with the levers during a test cycle.

Profiles are step-and-hold breakpoint lists per section (seed Fig. 51a: the operator's steps), loaded
from ``config/cycles.yaml`` with the same clear errors as the machine description.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .errors import ConfigError
from .strict_keys import VALUE, Keys, check_keys


@dataclass(frozen=True)
class OperatorProfile:
    name: str
    duration: float                                  # s
    commands: dict[str, np.ndarray]                  # section -> (k, 2) breakpoints [t, C_n]
    load: float | None = None                        # kg; None = machine default
    initial_angles: dict[str, float] = field(default_factory=dict)  # rad, published angles
    stops: tuple[float, ...] = ()                    # s, the sudden stops of the cycle
    description: str = ""

    def command(self, t: float, sections: list[str]) -> np.ndarray:
        """C_n of every section (in ``sections`` order) at time t."""
        out = np.zeros(len(sections))
        for k, name in enumerate(sections):
            bp = self.commands.get(name)
            if bp is not None:
                i = np.searchsorted(bp[:, 0], t, side="right") - 1
                out[k] = bp[i, 1] if i >= 0 else 0.0
        return out

    def check_against(self, machine) -> None:
        """Raises ConfigError if a command or an initial angle names a section ``machine`` does not have."""
        names = set(machine.section_names)
        for key in list(self.commands) + list(self.initial_angles):
            if key not in names:
                raise ConfigError(f"{self.name}.commands", key, f"not a section of {machine.name}")


def load_profiles(path: str | Path) -> dict[str, OperatorProfile]:
    """Every profile of a profiles file (``config/cycles.yaml``), by name.

    Raises:
        ConfigError: the file cannot be read, or a profile is malformed (key and reason)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ConfigError("file", str(path), f"cannot be read as YAML ({e})") from None
    if not isinstance(data, dict):
        raise ConfigError("file", str(path), "top level must be a mapping of profile names")
    return {name: parse_profile(name, d, str(path)) for name, d in data.items()}


PROFILE_KEYS = Keys({k: VALUE for k in ("description", "duration_s", "load_kg", "initial_deg", "commands", "stops_s")},
                    {"description": "what the cycle is", "duration_s": "length of the cycle, s",
                     "load_kg": "tip load, kg", "initial_deg": "per joint: the angle at the start, deg",
                     "commands": "per section: [t_s, C_n] breakpoints of the lever, held between them",
                     "stops_s": "the times of the stops the reports cut at, s"})


def parse_profile(name: str, d: dict, source: str) -> OperatorProfile:
    """One profile from its mapping (``duration_s``, ``commands``, ``initial_deg``, ...).

    Raises:
        ConfigError: naming the key and the reason."""
    if not isinstance(d, dict):
        raise ConfigError(name, d, "must be a mapping", source)
    check_keys(d, PROFILE_KEYS, source, name)
    dur = d.get("duration_s")
    if not isinstance(dur, (int, float)) or dur <= 0:
        raise ConfigError(f"{name}.duration_s", dur, "must be a positive number", source)
    cmds = {}
    for sec, bps in (d.get("commands") or {}).items():
        arr = np.asarray(bps, float) if isinstance(bps, list) else None
        if arr is None or arr.ndim != 2 or arr.shape[1] != 2:
            raise ConfigError(f"{name}.commands.{sec}", bps, "must be a list of [t, C_n] pairs", source)
        if np.any(np.diff(arr[:, 0]) <= 0):
            raise ConfigError(f"{name}.commands.{sec}", bps, "breakpoint times must increase", source)
        if np.any(np.abs(arr[:, 1]) > 1):
            raise ConfigError(f"{name}.commands.{sec}", bps, "C_n must lie in [-1, 1]", source)
        cmds[sec] = arr
    init = {k: math.radians(float(v)) for k, v in (d.get("initial_deg") or {}).items()}
    load = d.get("load_kg")
    return OperatorProfile(name, float(dur), cmds, None if load is None else float(load), init,
                           tuple(float(t) for t in d.get("stops_s", [])), str(d.get("description", "")))
