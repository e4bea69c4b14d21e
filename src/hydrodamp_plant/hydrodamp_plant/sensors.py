"""Sensor model, seed Table 5: pressure transducers, accelerometers and angle sensors as the nodes see them.

The response lag of the pressure sensors is a state of the ODE (boom_model S_WR, S_WL, G_SP); here
we add what happens after the sensing element: offset, white noise, quantisation and the range
limits (a transducer saturates at its range, it never reports beyond it).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydrodamp_common.machine import Sensors


@dataclass
class Reading:
    """What the machine's sensors report (SI, with noise, offset, quantisation, lag, range)."""
    p_wr: np.ndarray
    p_wl: np.ndarray
    p_supply: float
    p_tank: float
    accelerometers: np.ndarray  # rows [f_along, f_across, omega]


class SensorModel:
    def __init__(self, cfg: Sensors, seed: int | None = 0, enabled: bool = True):
        self.cfg = cfg
        self.seed = seed
        self.enabled = enabled
        self.reset()

    def reset(self) -> None:
        self.rng = np.random.default_rng(self.seed)

    def pressure(self, p: np.ndarray | float) -> np.ndarray:
        c = self.cfg.pressure
        p = np.asarray(p, float)
        if self.enabled:
            p = p + c.offset + c.noise * self.rng.standard_normal(p.shape)
            if c.resolution > 0:
                p = np.round(p / c.resolution) * c.resolution
        return np.clip(p, c.range_min, c.range_max)

    def acceleration(self, acc: np.ndarray) -> np.ndarray:
        """acc rows [f_along, f_across, omega]; noise, quantisation, range on the two forces."""
        out = np.array(acc, float, copy=True)
        for i, a in enumerate(self.cfg.accelerometers):
            f = out[i, :2]
            if self.enabled:
                f = f + a.noise * self.rng.standard_normal(2)
                if a.resolution > 0:
                    f = np.round(f / a.resolution) * a.resolution
            out[i, :2] = np.clip(f, -a.range, a.range)
        return out

    def angles(self, q: np.ndarray) -> np.ndarray:
        """Joint angles (rad) as the angle sensors read them: white noise, quantisation."""
        c = getattr(self.cfg, "angles", None)
        q = np.array(q, float, copy=True)
        if c is not None and self.enabled:
            q = q + c.noise * self.rng.standard_normal(q.shape)
            if c.resolution > 0:
                q = np.round(q / c.resolution) * c.resolution
        return q

    def read(self, p_wr, p_wl, p_supply, p_tank, acc):
        pw = self.pressure(np.concatenate([p_wr, p_wl, [p_supply, p_tank]]))
        n = len(p_wr)
        return Reading(pw[:n], pw[n:2 * n], float(pw[2 * n]), float(pw[2 * n + 1]), self.acceleration(acc))
