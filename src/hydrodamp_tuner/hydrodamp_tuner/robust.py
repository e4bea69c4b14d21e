"""Tuning that does not lean on a precise model: each point's gains scored over a handful of
descriptions drawn from what the calibration left uncertain.

``hydrodamp calibrate`` writes ``uncertainty.yaml`` beside its report: per machine parameter its
1-sigma about the description to tune on (an identified one's fitted 1-sigma, one the recordings
could not identify its data sheet's, :func:`hydrodamp_tuner.calibration.tuning_uncertainty`). A
scale parameter (a volume, an area, the oil's modulus) is drawn log-normal, theta = theta_0 e^(sigma u),
an offset (a sensor's offset) as theta_0 + sigma u, with u standard normal clipped at
``CLIP_SIGMAS``; a draw the schema refuses (an overlap past its edge's saturation) is pulled half
way back towards the description until it is accepted. Each draw is written as a description that
``extends:`` the one tuned on, so the engineer can read and replay it.

Every episode of a point then runs on the description and on each draw, and the cost the search
minimises is a high quantile (default the worst) of J / J_ol over them, each run against its own
open loop, times the description's J_ol: gains that damp the description but ring on a stiffer oil
or a later overlap score by the latter. The stability check and the final position of a stop stay
the description's (:func:`hydrodamp_tuner.offline.tune_point`).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from hydrodamp_common.config_files import read_yaml, read_yaml_extends
from hydrodamp_common.description import load_machine, machine_from_data
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.strict_keys import VALUE, Each, Keys, check_keys

from .calibration import get_value, set_value

CLIP_SIGMAS = 2.0
KINDS = ("scale", "offset")
UNCERTAINTY_KEYS = Keys({
    "description": VALUE,
    "parameters": Each(Keys({"kind": VALUE, "sigma": VALUE},
                            {"kind": "scale (sigma relative) or offset (sigma in the key's unit)",
                             "sigma": "the 1-sigma"}), "parameter"),
}, {"description": "the description the sigmas are about (information)",
    "parameters": "key path in the description: its uncertainty"})


@dataclass(frozen=True)
class Uncertainty:
    kind: str        # "scale": sigma relative (in log units); "offset": in the key's unit
    sigma: float


def uncertainty_yaml(sigmas: dict[str, Uncertainty], description: str, header: str = "") -> str:
    body = {"description": description,
            "parameters": {k: {"kind": u.kind, "sigma": float(f"{u.sigma:.4g}")} for k, u in sigmas.items()}}
    return header + yaml.safe_dump(body, sort_keys=False)


def load_uncertainty(path: str | Path, description: dict) -> dict[str, Uncertainty]:
    """The sigmas of ``path``, each key path checked against ``description`` (its data, ``extends:``
    resolved)."""
    d = read_yaml(path)
    check_keys(d, UNCERTAINTY_KEYS, str(path))
    params = d.get("parameters")
    if not isinstance(params, dict) or not params:
        raise ConfigError("parameters", params, "must map key paths to {kind, sigma}", str(path))
    out = {}
    for key, u in params.items():
        where = f"parameters.{key}"
        kind = u.get("kind")
        if kind not in KINDS:
            raise ConfigError(f"{where}.kind", kind, f"must be one of {', '.join(KINDS)}", str(path))
        sigma = u.get("sigma")
        if not isinstance(sigma, (int, float)) or isinstance(sigma, bool) or not 0.0 <= sigma < math.inf:
            raise ConfigError(f"{where}.sigma", sigma, "must be a non-negative number", str(path))
        try:
            get_value(description, key)
        except ConfigError as e:
            raise ConfigError(where, key, f"is not a number of the description ({e.reason})", str(path)) from None
        out[key] = Uncertainty(kind, float(sigma))
    return out


def draw_descriptions(description: str | Path, sigmas: dict[str, Uncertainty], draws: int, out_dir: str | Path,
                      seed: int = 0) -> list[Path]:
    """``draws`` descriptions drawn from ``sigmas`` about ``description`` (module docstring), written
    as ``out_dir/draw_<k>.yaml``; their paths."""
    description = Path(description).resolve()
    base = read_yaml_extends(description)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    keys = list(sigmas)
    paths = []
    for k in range(1, draws + 1):
        u = np.clip(rng.standard_normal(len(keys)), -CLIP_SIGMAS, CLIP_SIGMAS)
        for _ in range(8):
            values = {}
            data = read_yaml_extends(description)
            for key, ui in zip(keys, u):
                v0, s = float(get_value(base, key)), sigmas[key]
                values[key] = v0 * math.exp(s.sigma * ui) if s.kind == "scale" else v0 + s.sigma * ui
                set_value(data, key, values[key])
            try:
                machine_from_data(data, f"draw {k}")
                break
            except ConfigError:
                u = u / 2.0
        else:
            raise ConfigError("parameters", f"draw {k}", "no draw the description's schema accepts", str(description))
        doc: dict = {"extends": os.path.relpath(description, out_dir.resolve())}
        for key, v in values.items():
            set_value(doc, key, float(f"{v:.6g}"))   # sections by name, as extends: merges them
        path = out_dir / f"draw_{k}.yaml"
        path.write_text(f"# drawn from the calibration's uncertainty about {description.name} (seed {seed}, draw {k})\n"
                        + yaml.safe_dump(doc, sort_keys=False))
        load_machine(path)          # as the tuner will read it
        paths.append(path)
    return paths


class RobustScorer:
    """A point's cost over the description and its draws (module docstring): the ``quantile`` of
    J / J_ol over their :class:`~hydrodamp_tuner.offline.EpisodeScorer` s, times the description's J_ol.
    It stands in for the description's scorer; its attributes are that scorer's."""

    def __init__(self, scorers: list, quantile: float = 1.0):
        if not scorers:
            raise ValueError("a robust cost needs at least the description's scorer")
        self.scorers = scorers
        self.quantile = quantile
        nominal = scorers[0]
        self.plan, self.machine, self.episode = nominal.plan, nominal.machine, nominal.episode
        self.motion, self.k, self.cost = nominal.motion, nominal.k, nominal.cost
        self.open_loop_cost, self.open_loop_run = nominal.open_loop_cost, nominal.open_loop_run
        self.zero_cost = self._combine([s.zero_cost / s.open_loop_cost for s in scorers])

    def _combine(self, relative: list[float]) -> float:
        return float(np.quantile(np.asarray(relative, float), self.quantile)) * self.open_loop_cost

    def relative(self, gains) -> list[float]:
        """J / J_ol of the gains on the description and on each draw."""
        return [s(gains) / s.open_loop_cost for s in self.scorers]

    def __call__(self, gains) -> float:
        return self._combine(self.relative(gains))
