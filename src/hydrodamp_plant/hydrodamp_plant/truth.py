"""What a simulator knows that no sensor reports: the noise-free state, per section and of the supply.

Both simulators (:mod:`simulator` for the boom machines, :mod:`loader_dynamics` for the wheel
loader) return these records, so the plant node, the tuner and the benchmarks read either alike.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class SectionTruth:
    """Noise-free state of one section (SI)."""
    angle: float          # published joint angle (rad)
    rate: float           # rad/s
    acceleration: float   # rad/s^2
    stroke: float         # m, 0 = fully retracted
    stroke_rate: float    # m/s
    p_wr: float           # Pa, raise workport
    p_wl: float
    p_cr: float           # Pa, raise (bore) chamber
    p_cl: float
    force: float          # N, net cylinder force incl. friction and end stop
    torque: float         # N m, cylinder torque about the joint


@dataclass
class Truth:
    time: float
    sections: list[SectionTruth]
    p_supply: float
    p_tank: float
    supply_power: float   # W, p_P * Q_P
    supply_energy: float  # J since reset
    accelerometers: np.ndarray  # rows [f_along, f_across, omega] per accelerometer
