"""Loading a machine description file: the ``kind:`` key selects its schema.

``kind`` absent: a valve-controlled boom on a planar chain (:mod:`hydrodamp_common.machine`, the
crane and the excavator); ``kind: wheel_loader``: :mod:`hydrodamp_common.wheel_loader`. This module
sits above both schemas, so neither imports the other.
"""
from __future__ import annotations

from pathlib import Path
from typing import Union

from . import machine, wheel_loader
from .config_files import read_yaml_extends
from .errors import ConfigError

MachineDescription = Union[machine.Machine, wheel_loader.WheelLoader]
KINDS = {"boom": machine.build, "wheel_loader": wheel_loader.build}


def load_machine(path: str | Path) -> MachineDescription:
    """Load and validate a machine description (``extends:`` resolved).

    Raises:
        ConfigError: naming the file, the key path, the value and the reason."""
    path = Path(path).resolve()
    return machine_from_data(read_yaml_extends(path), str(path))


def machine_from_data(data: dict, source: str = "") -> MachineDescription:
    """A machine description from its mapping (YAML units, ``extends:`` already resolved), e.g. a
    file's values changed in memory by the calibration; ``source`` names it in errors."""
    data = dict(data)
    kind = data.get("kind", "boom")
    try:
        if kind not in KINDS:
            raise ConfigError("kind", kind, f"must be one of {', '.join(KINDS)} (absent: boom)")
        if kind == "boom":
            data.pop("kind", None)
        return KINDS[kind](data)
    except ConfigError as e:
        raise ConfigError(e.key, e.value, e.reason, source) from None
