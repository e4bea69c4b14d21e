"""Road profiles for the wheel loader: ISO 8608 classes, generated and seeded, or read from a file.

The seed's road came from the sponsor (10.3); we generate one instead (INDEX.md, "Gaps"). ISO 8608
describes a road by the one-sided displacement PSD over spatial frequency n (cycles/m)

    G_d(n) = G_d(n0) (n / n0)^(-w),     n0 = 0.1 cycles/m, w = 2,

with G_d(n0) the geometric mean of the class (A: 16e-6 m^3, each class 4 x the previous). A profile
is the sum of cosines of random phase (harmonic superposition), amplitude sqrt(2 G_d(n_i) dn), on
n = dn, 2 dn, ... between ``n_min`` and ``n_max``, synthesised with one inverse real FFT, so that the
profile is periodic over its length and its sample variance is int G_d dn exactly.

A file profile is a CSV of ``x_m, z_m`` rows (a header line allowed), x strictly increasing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hydrodamp_common.errors import ConfigError
from hydrodamp_common.iso8608 import ISO_CLASSES, N0, iso_psd

__all__ = ["ISO_CLASSES", "N0", "RoadProfile", "generate", "iso_psd", "read_profile"]


@dataclass(frozen=True)
class RoadProfile:
    """Road height z(x) (m) on a regular grid; beyond the grid the profile repeats (it is periodic
    when generated; a file profile is extended by its last value)."""
    x: np.ndarray      # m, increasing, x[0] = 0
    z: np.ndarray      # m
    periodic: bool
    description: str = ""

    def height(self, x: np.ndarray | float) -> np.ndarray:
        x = np.asarray(x, float)
        if self.periodic:
            length = self.x[-1] + (self.x[1] - self.x[0])
            x = np.mod(x, length)
            return np.interp(x, np.append(self.x, length), np.append(self.z, self.z[0]))
        return np.interp(x, self.x, self.z)


def generate(road_class: str, length: float = 400.0, seed: int = 0, n_min: float = 0.01,
             n_max: float = 3.0, dx: float = 0.02, waviness: float = 2.0) -> RoadProfile:
    """An ISO 8608 profile of ``length`` m (rounded to a power-of-two grid of step about ``dx``).

    ``n_min`` keeps the longest waves (100 m) from making a hill out of the drive; ``n_max``
    (0.33 m waves) is about what a loader tyre's contact patch still follows.
    """
    if not 0 < n_min < n_max:
        raise ConfigError("road.n_min", n_min, f"must be positive and below n_max ({n_max})")
    m = 1 << int(math.ceil(math.log2(length / dx)))
    dx = length / m
    dn = 1.0 / length
    n = np.arange(m // 2 + 1) * dn
    band = (n >= n_min) & (n <= min(n_max, 0.5 / dx))
    amp = np.zeros_like(n)
    amp[band] = np.sqrt(2.0 * iso_psd(n[band], road_class, waviness) * dn)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, n.size)
    # irfft of X gives (1/m) sum X_k e^{...}: a cosine of amplitude a needs |X_k| = a m / 2
    spectrum = amp * m / 2.0 * np.exp(1j * phase)
    z = np.fft.irfft(spectrum, m)
    return RoadProfile(np.arange(m) * dx, z, True,
                       f"ISO 8608 class {road_class}, {length:g} m, seed {seed}, n {n_min:g}-{n_max:g} cycles/m")


def read_profile(path: str | Path) -> RoadProfile:
    """A measured profile from a CSV of x_m, z_m (ConfigError naming the file and the row)."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as e:
        raise ConfigError("road.file", str(path), f"cannot be read ({e.strerror})") from None
    rows = []
    for i, line in enumerate(lines):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        parts = line.replace(";", ",").split(",")
        try:
            rows.append((float(parts[0]), float(parts[1])))
        except (ValueError, IndexError):
            if rows:     # only a header may come before the data
                raise ConfigError("road.file", f"{path}:{i + 1}", f"not an 'x_m, z_m' row: {line!r}") from None
    if len(rows) < 2:
        raise ConfigError("road.file", str(path), "needs at least two x_m, z_m rows")
    a = np.array(rows)
    if np.any(np.diff(a[:, 0]) <= 0) or not np.all(np.isfinite(a)):
        raise ConfigError("road.file", str(path), "x_m must increase strictly and every value be finite")
    return RoadProfile(a[:, 0] - a[0, 0], a[:, 1], False, f"file {path.name}")
