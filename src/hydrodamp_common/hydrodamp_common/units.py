"""Units at the file boundary: YAML keys carry their unit as a suffix (``bore_mm``,
``relief_pressure_bar``), the dataclasses hold SI values; :func:`num` declares such a field with
its unit, range and meaning (the seed's symbol), which the loader checks and the docs print."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import field
from typing import Any

# unit suffix -> factor to SI
UNITS: dict[str, float] = {
    "": 1.0, "m": 1.0, "mm": 1e-3, "mm2": 1e-6, "l": 1e-3, "kg": 1.0, "kg_m2": 1.0, "kg_m3": 1.0,
    "bar": 1e5, "pa": 1.0, "pa_s": 1.0, "lpm": 1.0 / 60000.0, "lpm_per_bar": 1.0 / 60000.0 / 1e5,
    "deg": math.pi / 180.0, "hz": 1.0, "rad_s": 1.0, "s": 1.0, "n_s_m": 1.0, "n_m": 1.0,
    "m_s2": 1.0, "kmh": 1.0 / 3.6,
}


def num(unit: str = "", lo: float | None = None, hi: float | None = None, doc: str = "",
        default: Any = dataclasses.MISSING, lo_open: bool = False) -> Any:
    """A numeric field: YAML key is ``<name>_<unit>``, range [lo, hi] in the YAML unit."""
    meta = {"unit": unit, "lo": lo, "hi": hi, "doc": doc, "lo_open": lo_open}
    if default is dataclasses.MISSING:
        return field(metadata=meta)
    if isinstance(default, list):
        return field(default_factory=lambda d=default: list(d), metadata=meta)
    return field(default=default, metadata=meta)


def yaml_key(f: dataclasses.Field) -> str:
    """The YAML key of a schema field: its name with the unit suffix."""
    unit = f.metadata.get("unit", "")
    return f"{f.name}_{unit}" if unit else f.name
