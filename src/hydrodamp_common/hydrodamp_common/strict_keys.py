"""The keys a file kind may hold, declared once and checked at every depth.

A schema is a :class:`Keys`: the keys a mapping may have, each with the schema of its value -
``VALUE`` (a scalar, a list of numbers: whatever the loader itself checks), another ``Keys``,
:class:`Each` (a mapping of names the user chooses - sections, episodes - each value checked
against one schema) or :class:`ListOf`. :func:`check_keys` walks a loaded YAML mapping against it
before the loader reads a value, so an unknown key anywhere - a typo the loader would otherwise
pass over, like ``cots:`` for ``costs:`` under an episode - is refused with its full path and the
nearest known key::

    episodes.stop_after_raise.cots: unknown key (did you mean 'cost'?)

The loaders keep their own checks of the values (types, ranges, consistency); docs/formats.md
lists every file kind's keys from these schemas (``python docs/generate.py``).
Hand-written rather than a validation library (jsonschema, pydantic): the values' checks need the
machine description and the loaders' own messages, and what is left - the shape of the keys - is
this page of code.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Any, Union

from .errors import ConfigError


class _Value:
    """A leaf: the loader checks the value itself."""

    def __repr__(self) -> str:
        return "VALUE"


VALUE = _Value()


@dataclass(frozen=True)
class Keys:
    keys: dict[str, "Schema"]
    doc: dict[str, str] = field(default_factory=dict)   # key -> what it is (docs/formats.md)
    open: bool = False                                   # also keys the loader resolves itself


@dataclass(frozen=True)
class Each:
    """A mapping of free names (sections, episodes, gains), each value checked against ``schema``."""
    schema: "Schema"
    what: str = "name"


@dataclass(frozen=True)
class ListOf:
    schema: "Schema"


@dataclass(frozen=True)
class OneOf:
    """A value that is either a scalar (a name) or a mapping of ``schema`` (a profile given inline)."""
    schema: "Schema"


Schema = Union[_Value, Keys, Each, ListOf, OneOf]


def did_you_mean(key: str, allowed) -> str:
    """The reason an unknown key is refused: the nearest allowed key, or the allowed keys."""
    allowed = sorted(str(a) for a in allowed)
    near = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
    if near:
        return f"unknown key (did you mean '{near[0]}'?)"
    return f"unknown key; allowed here: {', '.join(allowed)}"


def check_keys(data: Any, schema: Schema, source: str | None = None, path: str = "") -> None:
    """Raises ConfigError at the first key of ``data`` that ``schema`` does not allow."""
    if isinstance(schema, _Value) or data is None:
        return
    if isinstance(schema, OneOf):
        if isinstance(data, dict):
            check_keys(data, schema.schema, source, path)
        return
    if isinstance(schema, ListOf):
        if isinstance(data, list):
            for i, v in enumerate(data):
                check_keys(v, schema.schema, source, f"{path}[{i}]")
        return
    if not isinstance(data, dict):
        return                     # the loader says what the value must be
    if isinstance(schema, Each):
        for k, v in data.items():
            check_keys(v, schema.schema, source, f"{path}.{k}" if path else str(k))
        return
    for k, v in data.items():
        where = f"{path}.{k}" if path else str(k)
        if k not in schema.keys:
            if schema.open:
                continue
            raise ConfigError(where, v, did_you_mean(k, schema.keys), source)
        check_keys(v, schema.keys[k], source, where)


def key_rows(schema: Schema, path: str = "") -> list[tuple[str, str]]:
    """(key path, meaning) of every key the schema declares, depth first (docs/formats.md)."""
    rows: list[tuple[str, str]] = []
    if isinstance(schema, OneOf):
        return key_rows(schema.schema, path)
    if isinstance(schema, ListOf):
        return key_rows(schema.schema, f"{path}[i]")
    if isinstance(schema, Each):
        return key_rows(schema.schema, f"{path}.<{schema.what}>" if path else f"<{schema.what}>")
    if isinstance(schema, Keys):
        for k, sub in schema.keys.items():
            where = f"{path}.{k}" if path else k
            rows.append((where, schema.doc.get(k, "")))
            rows += key_rows(sub, where)
    return rows
