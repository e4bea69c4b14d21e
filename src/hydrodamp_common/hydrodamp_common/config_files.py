"""Reading the suite's YAML files and finding ``config/``: one place for the errors a file can give.

A file may start with ``extends: other.yaml``: the other file is loaded first and this one's keys
override it (mappings merge key by key, ``sections`` merge by ``name``), so a variant such as the
energy-efficient counterbalance setting, or a calibrated description, is a few lines, not a copy.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError


def deep_merge(base: Any, over: Any, key: str = "") -> Any:
    """``over`` merged onto ``base``: mappings key by key, ``sections`` lists by each entry's name."""
    if isinstance(base, dict) and isinstance(over, dict):
        out = dict(base)
        for k, v in over.items():
            out[k] = deep_merge(base[k], v, f"{key}.{k}" if key else k) if k in base else v
        return out
    if key == "sections" and isinstance(base, list) and isinstance(over, list):
        by_name = {s.get("name"): i for i, s in enumerate(base) if isinstance(s, dict)}
        out = list(base)
        for s in over:
            name = s.get("name") if isinstance(s, dict) else None
            if name not in by_name:
                raise ConfigError("sections", name, "an overriding section must name a section of the base file")
            out[by_name[name]] = deep_merge(base[by_name[name]], s, "section")
        return out
    return over


class StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader that refuses a key given twice in one mapping (PyYAML keeps the last,
    so the first of two ``authority:`` lines would be dropped without a word)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue      # '<<: *anchor': the merged keys may be overridden, that is what it is for
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, StrictLoader.construct_mapping)


def read_yaml(path: str | Path) -> dict:
    """A YAML file's top-level mapping.

    Raises:
        ConfigError: naming the file (and the line of a syntax error) if it cannot be read, is not
            YAML or is not a mapping. Every config file of the suite comes in here."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ConfigError("file", str(path), f"cannot be read ({e.strerror})", str(path)) from None
    except UnicodeDecodeError:
        raise ConfigError("file", str(path), "is not text (not UTF-8): not a YAML file", str(path)) from None
    try:
        data = yaml.load(text, Loader=StrictLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "?"
        raise ConfigError("file", str(path), f"is not valid YAML ({where}: {getattr(e, 'problem', e)})",
                          str(path)) from None
    if not isinstance(data, dict):
        raise ConfigError("file", str(path), "top level must be a mapping", str(path))
    return data


def read_yaml_extends(path: str | Path, seen: tuple = ()) -> dict:
    """:func:`read_yaml`, then the file named by its ``extends:`` key (relative to it) merged under it.

    A bare file name that is not beside the file is looked up in ``config/``: a shipped
    description copied out to start one's own (``cp config/open_centre_boom_first_guess.yaml
    my_boom.yaml``) still extends the shipped one it extended.

    Raises:
        ConfigError: as :func:`read_yaml`, and for a circular ``extends``."""
    path = Path(path)
    if path in seen:
        raise ConfigError("extends", str(path), "circular extends")
    data = read_yaml(path)
    parent = data.pop("extends", None)
    if parent is not None:
        target = (path.parent / str(parent)).resolve()
        if not target.exists() and Path(str(parent)).name == str(parent):
            try:
                shipped = config_dir() / str(parent)
            except FileNotFoundError:
                shipped = target
            target = shipped if shipped.is_file() else target
        base = read_yaml_extends(target, seen + (path,))
        data = deep_merge(base, data)
    return data


def config_dir() -> Path:
    """The repository's ``config/`` (source checkout), or ``share/hydrodamp_common/config`` when
    installed by colcon.

    Raises:
        FileNotFoundError: neither exists."""
    here = Path(__file__).resolve()
    for parent in here.parents:
        cand = parent / "config"
        if (cand / "crane.yaml").is_file():
            return cand
    try:  # installed by colcon on a full ROS install
        from ament_index_python.packages import (
            PackageNotFoundError,
            get_package_share_directory,
        )
    except ImportError:
        raise FileNotFoundError("config/ not found next to the sources, and ament_index_python is not installed") from None
    try:
        return Path(get_package_share_directory("hydrodamp_common")) / "config"
    except PackageNotFoundError:
        raise FileNotFoundError("config/ not found next to the sources nor in the package share") from None


def resolve_config(name_or_path: str) -> Path:
    """``crane`` -> config/crane.yaml; a path (or anything ending in .yaml) is returned as is."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        return p
    return config_dir() / f"{name_or_path}.yaml"
