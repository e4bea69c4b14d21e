"""Typed, strict loading of a YAML mapping into the frozen dataclasses of a schema.

A field declared with :func:`~hydrodamp_common.units.num` reads the key ``<name>_<unit>``, converts
to SI and checks its range; a nested dataclass or a list of them is built recursively; an unknown
key, a missing one, a wrong type or a value out of range is refused with a :class:`ConfigError`
naming the key path as written in the file (``sections[1].cylinder.rod_mm``).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, get_args, get_origin, get_type_hints

from .errors import ConfigError
from .strict_keys import did_you_mean
from .units import UNITS, yaml_key


def build_dataclass(cls: type, data: Any, key: str = "") -> Any:
    """An instance of the schema class ``cls`` from the mapping ``data`` (YAML units -> SI).

    Raises:
        ConfigError: the first key that is unknown, missing, of the wrong type or out of range."""
    if not isinstance(data, dict):
        raise ConfigError(key or "(top)", data, f"must be a mapping ({cls.__name__})")
    hints = get_type_hints(cls)
    fields = {yaml_key(f): f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        k = f"{key}.{unknown[0]}" if key else unknown[0]
        raise ConfigError(k, data[unknown[0]], did_you_mean(unknown[0], fields))
    kwargs = {}
    for yk, f in fields.items():
        k = f"{key}.{yk}" if key else yk
        if yk not in data:
            if f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING:
                if f.default is None and dataclasses.is_dataclass(hints[f.name]):
                    raise ConfigError(k, None, "missing")
                continue
            raise ConfigError(k, None, "missing")
        kwargs[f.name] = _convert(hints[f.name], data[yk], k, f)
    return cls(**kwargs)


def _convert(tp: Any, value: Any, key: str, f: dataclasses.Field | None) -> Any:
    origin = get_origin(tp)
    if origin is not None and type(None) in get_args(tp):  # Optional[...]
        if value is None:
            return None
        tp = next(a for a in get_args(tp) if a is not type(None))
        origin = get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return build_dataclass(tp, value, key)
    if origin is list and get_args(tp) and dataclasses.is_dataclass(get_args(tp)[0]):
        if not isinstance(value, list):
            raise ConfigError(key, value, "must be a list")
        return [build_dataclass(get_args(tp)[0], v, f"{key}[{i}]") for i, v in enumerate(value)]
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(key, value, "must be true or false")
        return value
    if tp is str:
        if not isinstance(value, str) or not value:
            raise ConfigError(key, value, "must be a non-empty string")
        return value
    meta = f.metadata if f is not None else {}
    scale = UNITS[meta.get("unit", "")]
    if tp is list or origin is list:
        if not isinstance(value, list) or not value:
            raise ConfigError(key, value, "must be a non-empty list of numbers")
        return [_number(v, f"{key}[{i}]", meta) * scale for i, v in enumerate(value)]
    return _number(value, key, meta) * scale


def _number(value: Any, key: str, meta: dict) -> float:
    if isinstance(value, str):
        # PyYAML (YAML 1.1) reads 1.5e9 without a sign or dot as a string; accept what float() reads
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(key, value, "must be a number")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(key, value, "must be finite")
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is not None and (v < lo or (meta.get("lo_open") and v == lo)):
        raise ConfigError(key, value, f"below the allowed range [{lo}, {hi}]")
    if hi is not None and v > hi:
        raise ConfigError(key, value, f"above the allowed range [{lo}, {hi}]")
    return v
