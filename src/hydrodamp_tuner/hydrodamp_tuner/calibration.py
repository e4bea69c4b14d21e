"""Calibration of a machine description from recorded open-loop motions (output-error identification).

Each recording's valve currents are replayed through the simulator from the recorded initial state
(at rest at the angle sensors' first reading), and the description's uncertain parameters theta are
fitted so that the simulated sensors match the recorded ones:

    min_theta  sum_recordings sum_k  r_k(theta)^2,   r = (y_sim(theta) - y_meas) / sigma

over the workport pressures p_WR, p_WL of every section, the supply pressure p_P and, where the
machine has them, the joint angle sensors; sigma is each sensor's noise from the description
(pressures in Pa, angles in rad), so a residual RMS of 1 means "as good as the sensor". The solver
is :func:`scipy.optimize.least_squares` (trust-region reflective, bounded); the Jacobian is taken by
forward differences, one simulation per parameter, run on the executor the tuner uses (processes
on one PC, a Dask cluster for a fleet).

Parameters are declared by their YAML key path (sections addressed by name, as ``extends:`` merges
them), either as a **scale** theta = theta_0 e^x (volumes, areas, bulk modulus, spool bandwidth,
friction: |x| <= ``bound``) or as an **offset** theta = theta_0 + x step (the sensors' offset, the
load mass of one recording).

The residuals of a model of another structure than the machine are neither white nor the sensors'
noise: what the model lacks leaves errors tens of sensor-noise units large that last through a
motion. So the fit weighs them by what they are (:func:`error_model`): their variance s^2 and their
integrated autocorrelation time tau (in samples), so that m samples count as m / tau independent
ones, each with the residual's own spread. Against that, each machine parameter carries its
data-sheet uncertainty sigma_0 (``Parameter.prior``; in x: relative for a scale) and the fit is the
maximum a posteriori one (MAP):

    min_x  |r(x)|^2 / (s^2 tau)  +  |r_ring(x)|^2  +  sum_i (x_i / sigma_0,i)^2

a parameter the recordings say little about stays near the data sheet's value instead of taking up
what the model lacks. r_ring holds what damping depends on: after each stop of a recording, the
frequency and damping ratio of the load pressure's ringing in the replay against the recording's
(:mod:`hydrodamp_tuner.ringing`), in units of ``RING_F_REL`` and ``RING_ZETA``: samples alone let
a stiffer oil on a heavier link pass for the machine while their phases agree. s^2 and tau are
taken at the first guess, then again after each of ``REWEIGH_STAGES`` runs of the solver (at the
residuals it ended on): iteratively reweighted, so the data weigh as much as the residuals they
leave say they may. A recording's load has no prior (it is unknown).

Each parameter's uncertainty is taken two ways, and the larger counts: the posterior 1-sigma
(J^T J)^-1 of the weighted problem at the solution, and the spread of the solution over a block
bootstrap of the recordings (:func:`bootstrap_sigmas`: ``BLOCK_S`` stretches of each recording,
about one motion and its stop, drawn with replacement; one Gauss-Newton step from the solution per
draw), which keeps the residuals' correlation and the structure error as they are. A parameter whose
1-sigma exceeds ``IDENTIFIABLE_SIGMA`` of its value (an offset: of its step), or that the solution
leaves at its bound, is reported as one the data cannot identify and is not written: it stays at
the first guess.

The result is a description that ``extends:`` the original with only the fitted keys.

A fit on a model of another structure than the machine's compensates what the model lacks with
wrong parameters and still lowers its own residual; the Jacobian's 1-sigma, which assumes white
residuals and a right model, does not show it. So the fit is checked on recordings it never saw
(:func:`check`: another load or motion, held back): the description as it would be written -
only the identified machine parameters - must predict them better than the original, each check
recording's load fitted from its statics on each description alike where it is not known.
"""
from __future__ import annotations

import copy
import math
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import least_squares

from hydrodamp_common.description import machine_from_data
from hydrodamp_common.errors import CalibrationError, ConfigError

from . import ringing

IDENTIFIABLE_SIGMA = 0.05      # relative 1-sigma above which a parameter counts as not identified
BLOCK_S = 2.0                  # the bootstrap's blocks: about one motion and its stop
BOOTSTRAP_DRAWS = 400
REWEIGH_STAGES = 4             # solver runs, each under the error model of where the last one ended
REST_S = 0.2                   # the recording's start at rest, where the load's statics are read
LOAD_GRID = 21                 # candidate loads of the statics' first guess
DIFF_STEP = 0.01               # forward-difference step in x (1 % of a scaled parameter)
RING_F_REL = 0.1              # a stop's ringing frequency to within 10 %: beyond its spread over a recording's stops
RING_ZETA = 0.03               # and its damping ratio to within 0.03 (what noise leaves of a pencil's estimate)
RING_MISSING = 10.0            # the rows of a stop the replay does not ring after (in those tolerances)
RING_MIN_NOISE = 5.0           # a stop counts where its ringing is this many times the pressure noise
MIN_SIGMA_PA = 5e3             # 0.05 bar: the residual weight of an ideal (noise-free) pressure sensor
MIN_SIGMA_RAD = 1e-4


@dataclass(frozen=True)
class Parameter:
    """One fitted description value: ``path`` in YAML keys (``sections.<name>.valve.spool_frequency_hz``)."""
    path: str
    kind: str = "scale"            # scale: theta_0 e^x | offset: theta_0 + x step
    bound: float = 0.5             # |x| <= bound
    step: float = 1.0              # offset: the value of x = 1 (YAML unit)
    recording: str | None = None   # a value of one recording only (its load), not of the machine
    lower: float | None = None     # the value's own limits (YAML unit), the schema's range
    upper: float | None = None
    prior: float | None = None     # the data sheet's 1-sigma in x (a scale: relative); None: no prior

    @property
    def name(self) -> str:
        return self.path if self.recording is None else f"{self.path}@{self.recording}"


@dataclass
class Recording:
    """One open-loop recording on the sensors' sample grid ``t`` (s, uniform)."""
    name: str
    t: np.ndarray                      # (k,) sample times from the first sample
    commands: np.ndarray               # (k, N) valve current applied over the step that ends at t
    p_wr: np.ndarray                   # (k, N) Pa
    p_wl: np.ndarray                   # (k, N) Pa
    p_supply: np.ndarray | None        # (k,) Pa
    angles: np.ndarray | None          # (k, N) rad, joint angle sensors
    initial_angles: dict[str, float]   # rad, published angles at rest at t[0]
    load_kg: float | None = None       # the load the recording was made with, if known

    @property
    def dt(self) -> float:
        return float(np.median(np.diff(self.t)))

    def head(self, seconds: float) -> "Recording":
        """The first ``seconds`` of the recording."""
        k = max(2, int(np.searchsorted(self.t, self.t[0] + seconds)))
        cut = lambda a: None if a is None else a[:k]     # noqa: E731
        return Recording(self.name, self.t[:k], self.commands[:k], self.p_wr[:k], self.p_wl[:k], cut(self.p_supply),
                         cut(self.angles), self.initial_angles, self.load_kg)


@dataclass
class Signals:
    """What the simulator's noise-free sensors give on a recording's grid."""
    p_wr: np.ndarray
    p_wl: np.ndarray
    p_supply: np.ndarray
    angles: np.ndarray


@dataclass
class Fit:
    parameters: list[Parameter]
    x: np.ndarray                      # the solution (x units)
    values0: dict[str, float]          # name -> value of the original description (YAML unit)
    values: dict[str, float]           # name -> fitted value
    sigma: dict[str, float]            # name -> 1-sigma (YAML unit)
    identifiable: dict[str, bool]
    residual_before: dict[str, float]  # signal -> RMS of r (1 = the sensor's noise)
    residual_after: dict[str, float]
    evaluations: int
    interrupted: bool = False
    why_not: dict[str, str] = field(default_factory=dict)   # name -> why it is not identified
    sigma_posterior: dict[str, float] = field(default_factory=dict)   # name -> 1-sigma of the weighted fit (YAML unit)
    sigma_bootstrap: dict[str, float] = field(default_factory=dict)   # name -> over the block bootstrap (YAML unit)
    error_model: tuple[float, float] = (math.nan, math.nan)          # (s, tau): the residual's RMS and correlation (samples)
    prior: bool = True                 # fitted with the parameters' priors


# -- the description as data ----------------------------------------------------------------------
def _node(data: dict, path: str, create: bool = False):
    """The mapping holding ``path``'s last key, and that key; sections addressed by name."""
    keys = path.split(".")
    node = data
    i = 0
    while i < len(keys) - 1:
        k = keys[i]
        if k == "sections" and create and "sections" not in node:
            node["sections"] = []
        if k == "sections" and isinstance(node.get("sections"), list):
            name = keys[i + 1]
            found = [s for s in node["sections"] if isinstance(s, dict) and s.get("name") == name]
            if not found:
                if not create:
                    raise ConfigError(path, None, f"no section named {name!r}")
                found = [{"name": name}]
                node["sections"].append(found[0])
            node = found[0]
            i += 2
            continue
        if k not in node:
            if not create:
                raise ConfigError(path, None, f"no key {k!r} in the description")
            node[k] = {}
        node = node[k]
        i += 1
    return node, keys[-1]


def get_value(data: dict, path: str) -> float:
    node, k = _node(data, path)
    if k not in node:
        raise ConfigError(path, None, "not in the description")
    v = node[k]
    if isinstance(v, str):          # YAML 1.1 reads 0.7e9 (no sign in the exponent) as a string
        try:
            v = float(v)
        except ValueError:
            pass
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(path, v, "must be a number to be calibrated")
    return float(v)


def set_value(data: dict, path: str, value: float) -> None:
    node, k = _node(data, path, create=True)
    node[k] = float(value)


def value_of(p: Parameter, v0: float, x: float) -> float:
    v = v0 * math.exp(x) if p.kind == "scale" else v0 + x * p.step
    lo = -math.inf if p.lower is None else p.lower
    hi = math.inf if p.upper is None else p.upper
    return min(max(v, lo), hi)


def default_parameters(data: dict, recordings: list[Recording]) -> list[Parameter]:
    """The uncertain values of a crane-type description a data sheet leaves open: per section the
    two line (dead) volumes, the two metering edges' areas and overlaps, the main spool's bandwidth and
    the cylinder's viscous friction; the oil's effective bulk modulus, the pressure sensors' offset;
    and the load of each recording whose load is not known. With every recording's load known, each
    section's link mass too (its static moment about the joint: a drawing's mass or centre of
    gravity off by a fifth moves the held pressures as a load of a few hundred kg would; with a
    load unknown the two cannot be told apart)."""
    if data.get("kind", "boom") != "boom":
        raise CalibrationError(f"calibration fits crane-type descriptions (crane, excavator); this one is kind {data['kind']!r}")
    # the priors: how far a data sheet's value is typically off (the oil's effective modulus with
    # hoses and air, a hose's volume, a catalogue spool's areas and overlaps, a friction nobody
    # measured, a drawing's mass; a transducer's offset within its class)
    out = [Parameter("fluid.bulk_modulus_p0_pa", bound=0.7, prior=0.4)]
    for s in data["sections"]:
        base = f"sections.{s['name']}"
        for line in ("line_raise", "line_lower"):
            out.append(Parameter(f"{base}.{line}.volume_l", bound=0.7, prior=0.4))
        for edge in ("supply_to_workport", "workport_to_tank"):
            e = s["valve"][edge]
            out.append(Parameter(f"{base}.valve.{edge}.max_area_mm2", bound=0.7, prior=0.3))
            # the overlap may not reach the edge's saturation
            out.append(Parameter(f"{base}.valve.{edge}.start", bound=0.4, lower=0.0, upper=float(e["end"]) - 0.05,
                                 prior=0.25))
        out.append(Parameter(f"{base}.valve.spool_frequency_hz", bound=0.7, prior=0.3))
        out.append(Parameter(f"{base}.cylinder.viscous_friction_n_s_m", bound=1.0, prior=0.7))
        if recordings and all(r.load_kg is not None for r in recordings) and "link" in s:
            out.append(Parameter(f"{base}.link.mass_kg", bound=0.7, prior=0.2))
    out.append(Parameter("sensors.pressure.offset_bar", kind="offset", bound=5.0, step=1.0, lower=-50, upper=50,
                         prior=2.0))
    max_load = float(data["load"]["max_mass_kg"])
    for r in recordings:
        if r.load_kg is None:
            # x = 1 is a tenth of the rated load; the search starts at the description's load
            out.append(Parameter("load.mass_kg", kind="offset", bound=10.0, step=max(0.1 * max_load, 1.0),
                                 recording=r.name, lower=0.0, upper=max_load))
    return out


def select(params: list[Parameter], names: list[str] | None) -> list[Parameter]:
    """The parameters whose name contains one of ``names`` (all if None)."""
    if not names:
        return params
    out = [p for p in params if any(n in p.name for n in names)]
    if not out:
        raise ConfigError("--params", names, f"matches none of {', '.join(p.name for p in params)}")
    return out


def apply(data: dict, params: list[Parameter], values0: dict[str, float], x: np.ndarray,
          recording: Recording | None = None) -> dict:
    """A copy of ``data`` with the machine's parameters (and ``recording``'s own) at x."""
    d = copy.deepcopy(data)
    for p, xi in zip(params, x):
        if p.recording is not None and (recording is None or p.recording != recording.name):
            continue
        set_value(d, p.path, value_of(p, values0[p.name], float(xi)))
    if recording is not None and recording.load_kg is not None:
        set_value(d, "load.mass_kg", recording.load_kg)
    return d


# -- simulation of a recording --------------------------------------------------------------------
def simulate(data: dict, rec: Recording) -> Signals:
    """Replay the recording's valve currents on the description ``data`` from rest at its initial
    angles; the noise-free sensors (pressure lag, no noise, offset applied, quantisation none)."""
    from hydrodamp_plant.simulator import make_simulator
    machine = machine_from_data(data, "calibration")
    sim = make_simulator(machine, seed=None, noise=False, initial_angles=rec.initial_angles)
    k, n = rec.commands.shape
    off = machine.sensors.pressure.offset
    out = Signals(np.empty((k, n)), np.empty((k, n)), np.empty(k), np.empty((k, n)))
    dt = rec.dt
    for i in range(k):
        sim.step(rec.commands[i], dt)
        rd = sim.read_sensors()
        out.p_wr[i], out.p_wl[i], out.p_supply[i] = rd.p_wr + off, rd.p_wl + off, rd.p_supply + off
        out.angles[i] = sim.angles()
    return out


def sigmas(data: dict) -> tuple[float, float]:
    """The residual weights (pressure Pa, angle rad): each sensor's noise, with its quantisation."""
    s = data["sensors"]
    pr = s["pressure"]
    sp = math.hypot(pr.get("noise_bar", 0.0), pr.get("resolution_bar", 0.0) / math.sqrt(12.0)) * 1e5
    an = s.get("angles") or {}
    sa = math.radians(math.hypot(an.get("noise_deg", 0.0), an.get("resolution_deg", 0.0) / math.sqrt(12.0)))
    return max(sp, MIN_SIGMA_PA), max(sa, MIN_SIGMA_RAD)


def measured_ringing(rec: Recording, data: dict) -> list[tuple[ringing.Stop, ringing.Mode]]:
    """The recording's stops whose ringing stands out of the pressure sensors' noise
    (``RING_MIN_NOISE`` times it), with the mode measured there."""
    sp, _ = sigmas(data)
    at = ringing.stops(rec.commands, rec.dt)
    modes = ringing.stop_modes(rec.commands, rec.p_wr, rec.p_wl, rec.dt, at)
    return [(st, m) for st, m in zip(at, modes) if m is not None and m.amplitude >= RING_MIN_NOISE * sp]


def ringing_rows(measured: list[tuple[ringing.Stop, ringing.Mode]], rec: Recording, sig: Signals) -> np.ndarray:
    """Two rows per measured stop: the replay's ringing frequency against the recording's (in
    ``RING_F_REL`` of it) and its damping ratio (in ``RING_ZETA``); a replay that does not ring there
    scores ``RING_MISSING`` on both."""
    modes = ringing.stop_modes(rec.commands, sig.p_wr, sig.p_wl, rec.dt, [st for st, _ in measured])
    out = np.empty(2 * len(measured))
    for i, ((_, m), mm) in enumerate(zip(measured, modes)):
        if mm is None:
            out[2 * i:2 * i + 2] = RING_MISSING
        else:
            out[2 * i] = (mm.f_hz - m.f_hz) / (RING_F_REL * m.f_hz)
            out[2 * i + 1] = (mm.zeta - m.zeta) / RING_ZETA
    return out


def residual_parts(data: dict, rec: Recording, sig: Signals) -> dict[str, np.ndarray]:
    """r per signal (sensor-noise units), and last the ringing after the stops (``ringing``: in
    units of its tolerances, :func:`ringing_rows`)."""
    sp, sa = sigmas(data)
    parts = {"p_raise": ((sig.p_wr - rec.p_wr) / sp).ravel(), "p_lower": ((sig.p_wl - rec.p_wl) / sp).ravel()}
    if rec.p_supply is not None:
        parts["p_supply"] = (sig.p_supply - rec.p_supply) / sp
    if rec.angles is not None:
        parts["angle"] = ((sig.angles - rec.angles) / sa).ravel()
    parts["ringing"] = ringing_rows(measured_ringing(rec, data), rec, sig)
    return parts


def residuals(data: dict, params: list[Parameter], values0: dict[str, float], recordings: list[Recording],
              x: np.ndarray) -> np.ndarray:
    """The stacked residual vector of every recording at x (a description the schema refuses, or a
    simulation that fails, gives a large residual: the solver steps back)."""
    out = []
    for rec in recordings:
        d = apply(data, params, values0, x, rec)
        try:
            parts = residual_parts(d, rec, simulate(d, rec))
        except (ConfigError, FloatingPointError, ValueError):
            parts = {"failed": np.full(_size(rec, d), 1e3)}
        r = np.concatenate(list(parts.values()))
        out.append(np.where(np.isfinite(r), r, 1e3))
    return np.concatenate(out)


def _size(rec: Recording, data: dict) -> int:
    k, n = rec.p_wr.shape
    return (2 * k * n + (k if rec.p_supply is not None else 0) + (k * n if rec.angles is not None else 0)
            + 2 * len(measured_ringing(rec, data)))


def rms_by_signal(data: dict, params, values0, recordings, x) -> dict[str, float]:
    acc: dict[str, list[np.ndarray]] = {}
    for rec in recordings:
        d = apply(data, params, values0, x, rec)
        for k, v in residual_parts(d, rec, simulate(d, rec)).items():
            acc.setdefault(k, []).append(v)
    return rms_of(acc)


def rms_of(acc: dict[str, list[np.ndarray]]) -> dict[str, float]:
    """RMS per signal of the residual parts; the ringing only where some stop was measured."""
    out = {k: float(np.sqrt(np.mean(np.concatenate(v) ** 2))) for k, v in acc.items() if np.concatenate(v).size}
    return out


def _residuals_task(args) -> np.ndarray:
    return residuals(*args)


# -- the fit --------------------------------------------------------------------------------------
def first_guess(data: dict, params: list[Parameter], values0: dict[str, float], recordings: list[Recording]) -> np.ndarray:
    """x to start from: zero (the description), except each recording's load, taken from its statics.

    A wrong load shifts every motion's timing, and the cost is flat far from the right load and
    steep near it (Gauss-Newton crawls there): the load that best holds the boom still over the
    recording's first ``REST_S`` at rest is found on a grid of ``LOAD_GRID`` candidates instead."""
    x = np.zeros(len(params))
    for i, p in enumerate(params):
        if p.recording is None or p.path != "load.mass_kg":
            continue
        rec = next(r for r in recordings if r.name == p.recording)
        head = rec.head(REST_S)
        best = (math.inf, 0.0)
        for xi in np.linspace(-p.bound, p.bound, LOAD_GRID):
            trial = x.copy()
            trial[i] = xi
            r = residuals(data, params, values0, [head], trial)
            best = min(best, (float(r @ r), float(xi)))
        x[i] = best[1]
    return x



Progress = Callable[[int, float, np.ndarray], None]     # (evaluations, cost, x)


def row_layout(recordings: list[Recording], data: dict) -> tuple[np.ndarray, np.ndarray]:
    """For each row of :func:`residuals`' vector: the series it belongs to (one per recording, signal
    and section; -1 for a ringing row, which has its own weight) and the bootstrap block
    (``BLOCK_S`` of one recording; a ringing row goes with its stop's)."""
    series, blocks = [], []
    n_series = n_blocks = 0
    for rec in recordings:
        k, n = rec.p_wr.shape
        block = np.minimum((rec.t - rec.t[0]) // BLOCK_S, max(0.0, (rec.t[-1] - rec.t[0]) // BLOCK_S - 1)).astype(int)
        shapes = [n, n] + ([1] if rec.p_supply is not None else []) + ([n] if rec.angles is not None else [])
        for width in shapes:
            # (k, width) raveled row-major: sample i's values side by side
            series.append(n_series + np.tile(np.arange(width), k))
            blocks.append(n_blocks + np.repeat(block, width))
            n_series += width
        stops = [st for st, _ in measured_ringing(rec, apply(data, [], {}, np.zeros(0), rec))]
        series.append(np.full(2 * len(stops), -1))
        blocks.append(n_blocks + np.repeat(np.array([block[st.start] for st in stops], int), 2))
        n_blocks += int(block.max()) + 1
    return np.concatenate(series), np.concatenate(blocks)


def autocorrelation_time(r: np.ndarray) -> float:
    """The integrated autocorrelation time of one residual series, in samples: 1 + 2 sum rho_k
    over the lags until rho first drops below zero (Geyer's initial positive sequence, by FFT).
    m samples of it carry about m / tau independent ones."""
    r = np.asarray(r, float) - np.mean(r)
    m = len(r)
    if m < 4 or not np.any(r):
        return 1.0
    f = np.fft.rfft(r, 2 * m)
    acf = np.fft.irfft(f * np.conj(f))[:m]
    rho = acf / acf[0]
    neg = np.nonzero(rho[1:] < 0.0)[0]
    stop = int(neg[0]) + 1 if neg.size else m
    return float(max(1.0, 1.0 + 2.0 * np.sum(rho[1:stop])))


def error_model(r: np.ndarray, series: np.ndarray) -> tuple[float, float]:
    """(s, tau) of a residual vector: its RMS (sensor-noise units; structure error included) and the
    autocorrelation time of its series, weighted by each series' share of the squared residual."""
    taus, weights = [], []
    r = r[series >= 0]
    series = series[series >= 0]
    for k in np.unique(series):
        rk = r[series == k]
        taus.append(autocorrelation_time(rk))
        weights.append(float(rk @ rk))
    w = np.asarray(weights)
    tau = float(np.average(taus, weights=w)) if w.sum() > 0 else 1.0
    return float(np.sqrt(np.mean(r ** 2))), tau


def bootstrap_sigmas(J: np.ndarray, f: np.ndarray, blocks: np.ndarray, Jp: np.ndarray, fp: np.ndarray,
                     draws: int = BOOTSTRAP_DRAWS, seed: int = 0) -> np.ndarray:
    """The 1-sigma (x units) of the solution over a block bootstrap: per draw the blocks of the data
    rows (J, f: weighted, at the solution) taken with replacement, and one Gauss-Newton step from
    the solution on the drawn data plus the prior rows (Jp, fp). A parameter that no draw's data
    moves beyond its prior keeps the prior's spread; one no row depends on, infinity."""
    ids = np.unique(blocks)
    n = J.shape[1]
    Hb = np.array([J[blocks == b].T @ J[blocks == b] for b in ids])
    gb = np.array([J[blocks == b].T @ f[blocks == b] for b in ids])
    Hp, gp = Jp.T @ Jp, Jp.T @ fp
    rng = np.random.default_rng(seed)
    steps = np.empty((draws, n))
    for d in range(draws):
        c = np.bincount(rng.integers(0, len(ids), len(ids)), minlength=len(ids)).astype(float)
        H = np.tensordot(c, Hb, 1) + Hp
        g = np.tensordot(c, gb, 1) + gp
        steps[d] = -np.linalg.lstsq(H, g, rcond=1e-12)[0]
    out = np.std(steps, axis=0)
    unseen = ~np.any(J != 0.0, axis=0) & ~np.any(Jp != 0.0, axis=0)
    out[unseen] = math.inf
    return out


def calibrate(data: dict, recordings: list[Recording], params: list[Parameter] | None = None,
              executor: Executor | None = None, progress: Progress | None = None, max_nfev: int = 40,
              prior: bool = True) -> Fit:
    """Fit ``params`` (default :func:`default_parameters`) of the description mapping ``data``
    (``extends:`` resolved) to ``recordings``, MAP with each parameter's prior (``prior=False``: the
    recordings alone, weighted by their error model all the same). Ctrl-C ends the search with the
    best x met so far (``Fit.interrupted``)."""
    if not recordings:
        raise CalibrationError("no recordings to calibrate from")
    params = params if params is not None else default_parameters(data, recordings)
    names = [r.name for r in recordings]
    if len(set(names)) != len(names):
        raise CalibrationError(f"recordings need distinct names: {names}")
    values0 = {}
    for p in params:
        if p.recording is not None:
            values0[p.name] = get_value(data, p.path) if p.path != "load.mass_kg" else float(data["load"]["mass_kg"])
        else:
            values0[p.name] = get_value(data, p.path)
    for rec in recordings:
        if rec.commands.shape[1] != len(data["sections"]):
            raise CalibrationError(f"{rec.name}: {rec.commands.shape[1]} valve currents, the description has "
                                   f"{len(data['sections'])} sections")
    n = len(params)
    lo = np.array([-p.bound for p in params])
    hi = np.array([p.bound for p in params])
    series, blocks = row_layout(recordings, data)
    has_prior = np.array([prior and p.prior is not None for p in params])
    Jp = np.diag([1.0 / p.prior if h else 0.0 for p, h in zip(params, has_prior)])[has_prior]
    # each row's weight in the objective: a sample's 1 / sqrt(s^2 tau), a ringing row's 1 (its own tolerance)
    weight = {"w": np.ones(len(series))}
    best = {"cost": math.inf, "x": np.zeros(n), "evals": 0}

    def objective(x, r):
        return np.concatenate([weight["w"] * r, Jp @ x])

    def track(x, r):
        best["evals"] += 1
        c = 0.5 * float(np.sum(objective(x, r) ** 2))
        if c < best["cost"]:
            best["cost"], best["x"] = c, np.array(x)
        if progress:
            progress(best["evals"], best["cost"], best["x"])

    last: dict = {}

    def data_residuals(x):
        if "x" in last and np.array_equal(last["x"], x):
            return last["r"]
        r = residuals(data, params, values0, recordings, x)
        track(x, r)
        last["x"], last["r"] = np.array(x), r
        return r

    def data_jacobian(x, f0):
        xs = []
        for i in range(n):
            xi = np.array(x)
            h = DIFF_STEP if x[i] + DIFF_STEP <= hi[i] else -DIFF_STEP     # stay inside the bounds
            xi[i] += h
            xs.append((xi, h))
        tasks = [(data, params, values0, recordings, xi) for xi, _ in xs]
        results = list(executor.map(_residuals_task, tasks)) if executor is not None else [_residuals_task(t) for t in tasks]
        J = np.empty((len(f0), n))
        for i, ((xi, h), r) in enumerate(zip(xs, results)):
            track(xi, r)
            J[:, i] = (r - f0) / h
        return J

    def reweigh(x):
        """The error model at x's residuals; the best met so far is then re-scored under it."""
        s_, tau_ = error_model(data_residuals(x), series)
        weight["w"] = np.where(series >= 0, 1.0 / max(s_ * math.sqrt(tau_), 1e-9), 1.0)
        best["cost"] = 0.5 * float(np.sum(objective(x, last["r"]) ** 2))
        best["x"] = np.array(x)
        return s_, tau_

    x = first_guess(data, params, values0, recordings)
    before = rms_by_signal(data, params, values0, recordings, np.zeros(n))
    interrupted = False
    # iteratively reweighted: the error model follows the residuals down as the fit improves (with
    # the first guess's s and tau alone the data weighed as a handful of samples and the prior held
    # a perturbed excavator's parameters 3-21 % off the truth its own bags gave)
    k = max(1, min(REWEIGH_STAGES, max_nfev))
    stages = [max_nfev // k + (1 if i < max_nfev % k else 0) for i in range(k)]
    try:
        for budget in (b for b in stages if b > 0):
            reweigh(x)
            sol = least_squares(lambda z: objective(z, data_residuals(z)), x,
                                jac=lambda z: np.vstack([weight["w"][:, None] * data_jacobian(z, data_residuals(z)), Jp]),
                                bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=budget, ftol=1e-6, xtol=1e-6)
            x = sol.x if 0.5 * float(sol.fun @ sol.fun) <= best["cost"] else best["x"]
    except KeyboardInterrupt:
        interrupted, x = True, best["x"]
    sigma, ident, why, s_post, s_boot = {}, {}, {}, {}, {}
    values = {p.name: value_of(p, values0[p.name], float(xi)) for p, xi in zip(params, x)}
    model = (math.nan, math.nan)
    if not interrupted:
        model = reweigh(x)
        f = weight["w"] * last["r"]
        J = weight["w"][:, None] * data_jacobian(x, last["r"])
        post = parameter_sigmas(np.vstack([J, Jp]), np.concatenate([f, Jp @ x]), s2=1.0)
        boot = bootstrap_sigmas(J, f, blocks, Jp, Jp @ x)
        for p, xi, sp, sb in zip(params, x, post, boot):
            v = values[p.name]
            unit = v if p.kind == "scale" else p.step
            s_post[p.name], s_boot[p.name] = float(unit * sp), float(unit * sb)
            rel = max(sp, sb)            # x units: relative for a scale, steps for an offset
            sigma[p.name] = float(unit * rel)
            at_bound = abs(abs(xi) - p.bound) < 1e-6
            if math.isinf(rel):
                why[p.name] = "the recordings do not change with it (or only together with another)"
            elif at_bound:
                why[p.name] = f"left at its search bound ({'+' if xi > 0 else '-'}{p.bound:g} in x)"
            elif rel > IDENTIFIABLE_SIGMA:
                how = "over the resampled motions" if sb >= sp else "given the residuals' spread and correlation"
                why[p.name] = (f"1-sigma {100 * rel:.0f} % of its value {how}" if p.kind == "scale"
                               else f"1-sigma {sigma[p.name]:.3g} (more than {IDENTIFIABLE_SIGMA:g} of its step) {how}")
            ident[p.name] = p.name not in why
    else:
        for p in params:
            sigma[p.name], ident[p.name] = math.nan, False
            why[p.name] = "interrupted before the Jacobian at the solution"
    after = rms_by_signal(data, params, values0, recordings, x)
    return Fit(params, np.asarray(x), values0, values, sigma, ident, before, after, best["evals"], interrupted, why,
               s_post, s_boot, model, prior)


def parameter_sigmas(J: np.ndarray, f: np.ndarray, s2: float | None = None) -> np.ndarray:
    """1-sigma of each x from the Jacobian at the solution: cov = s^2 (J^T J)^-1, s^2 = |f|^2 / (m - n)
    unless given (1 for a problem already weighted by its error model).

    By the singular values of J: a direction the residuals do not change along (a parameter the
    recordings never excite, or two that only act together) has no finite variance, and every
    parameter with a share in it gets an infinite sigma (``pinv`` would give it zero: "perfectly
    known")."""
    m, n = J.shape
    if s2 is None:
        s2 = float(f @ f) / max(m - n, 1)
    _, sv, vt = np.linalg.svd(J, full_matrices=False)
    weak = sv <= sv[0] * 1e-9 if sv.size and sv[0] > 0 else np.ones_like(sv, bool)
    v2 = vt.T ** 2                                    # (n params, k directions)
    var = s2 * (v2[:, ~weak] @ (1.0 / sv[~weak] ** 2))
    var[(v2[:, weak] > 1e-12).any(axis=1)] = math.inf
    return np.sqrt(var)


def calibrated_description(extends: str, fit: Fit, header: str = "") -> str:
    """The YAML text of a description that ``extends:`` the original with only the identified
    machine parameters (per-recording values and unidentified ones stay out)."""
    import yaml
    d: dict = {}
    for p in fit.parameters:
        if p.recording is None and fit.identifiable.get(p.name):
            set_value(d, p.path, round(fit.values[p.name], 6))
    # sections merge by name: each entry keeps its name first
    if "sections" in d:
        d["sections"] = [{"name": s["name"], **{k: v for k, v in s.items() if k != "name"}} for s in d["sections"]]
    body = yaml.safe_dump({"extends": extends, **d}, sort_keys=False)
    return header + body


LOAD_TOLERANCE = 0.15         # share of the rated load: a known load the statics put further off is not explained


@dataclass
class Check:
    """The held-out recordings' residual RMS (sensor-noise units) on the original description and on
    the one written (per signal and over all); each one's load as used (known or fitted, kg) and,
    where it is known, the load the written description's statics give it."""
    before: dict[str, float]
    after: dict[str, float]
    loads_before: dict[str, float]
    loads_after: dict[str, float]
    statics_after: dict[str, float] = field(default_factory=dict)
    rated_kg: float = math.inf
    # per recording, per stop: the ringing measured, on the original description, on the written one
    rings: dict[str, list[tuple[ringing.Mode, ringing.Mode | None, ringing.Mode | None]]] = field(default_factory=dict)

    @property
    def ratio(self) -> float:
        """after / before over every sampled signal: below 1 the written description predicts them better."""
        return self.after["all"] / self.before["all"]

    @property
    def ringing_ratio(self) -> float:
        """after / before of the ringing rows (frequency and decay after the stops; nan: no stop
        rings measurably in the check recordings)."""
        if "ringing" not in self.before:
            return math.nan
        return self.after["ringing"] / max(self.before["ringing"], 1e-12)

    def load_disagreement(self) -> str | None:
        """Why a known load disagrees with the written description's statics (beyond
        ``LOAD_TOLERANCE`` of the rated load), or None."""
        for name, fitted in self.statics_after.items():
            known = self.loads_after[name]
            if abs(fitted - known) > LOAD_TOLERANCE * self.rated_kg:
                return (f"{name}: its known load {known:.0f} kg holds the boom where the calibrated description "
                        f"needs {fitted:.0f} kg (beyond {LOAD_TOLERANCE:.0%} of the rated {self.rated_kg:.0f} kg)")
        return None


def tuning_uncertainty(fit: Fit, written: bool) -> dict[str, tuple[str, float]]:
    """What robust tuning draws from (:mod:`hydrodamp_tuner.robust`): each machine parameter's kind
    and 1-sigma (a scale: relative; an offset: in its YAML unit) about the description to tune on.
    An identified one's fitted 1-sigma if the calibrated description is ``written``; one left at the
    description's value (not identified, or nothing written) its data sheet's (the prior). A
    parameter with neither (``--params`` without a prior) is left out."""
    out = {}
    for p in fit.parameters:
        if p.recording is not None:
            continue
        if written and fit.identifiable.get(p.name) and math.isfinite(fit.sigma.get(p.name, math.nan)):
            s = fit.sigma[p.name]
            out[p.path] = (p.kind, abs(s / fit.values[p.name]) if p.kind == "scale" else abs(s))
        elif p.prior is not None:
            out[p.path] = (p.kind, p.prior if p.kind == "scale" else p.prior * p.step)
    return out


def written_x(fit: Fit) -> np.ndarray:
    """x as :func:`calibrated_description` writes it: the identified machine parameters, zero (the
    original's value) for the rest and for every recording's own."""
    return np.array([xi if p.recording is None and fit.identifiable.get(p.name) else 0.0
                     for p, xi in zip(fit.parameters, fit.x)])


def _with_own_load(data: dict, rec: Recording) -> tuple[Recording, float]:
    """``rec`` with its load: the known one, else the one that best holds its statics on ``data``."""
    if rec.load_kg is not None:
        return rec, rec.load_kg
    p = default_parameters(data, [rec])[-1]
    v0 = {p.name: float(data["load"]["mass_kg"])}
    x = first_guess(data, [p], v0, [rec])
    load = value_of(p, v0[p.name], float(x[0]))
    return replace(rec, load_kg=load), load


def check(data: dict, fit: Fit, checks: list[Recording]) -> Check:
    """The held-out recordings ``checks`` on the original description ``data`` and on the one the
    fit writes (module docstring)."""
    if not checks:
        raise CalibrationError("no recordings to check the calibration on")
    clash = [r.name for r in checks if any(p.recording == r.name for p in fit.parameters)]
    if clash:
        raise CalibrationError(f"{clash[0]}: a check recording was fitted too; hold it back from the fit")
    after_data = apply(data, fit.parameters, fit.values0, written_x(fit))
    out = []
    for d in (data, after_data):
        recs, loads = zip(*(_with_own_load(d, r) for r in checks))
        by_signal: dict[str, list[np.ndarray]] = {}
        modes = {}
        for rec in recs:
            dd = apply(d, [], {}, np.zeros(0), rec)
            sig = simulate(dd, rec)
            for k, v in residual_parts(dd, rec, sig).items():
                by_signal.setdefault(k, []).append(v)
            at = [st for st, _ in measured_ringing(rec, dd)]
            modes[rec.name] = ringing.stop_modes(rec.commands, sig.p_wr, sig.p_wl, rec.dt, at)
        rms = rms_of(by_signal)
        every = np.concatenate([np.concatenate(v) for k, v in by_signal.items() if k != "ringing"])
        rms["all"] = float(np.sqrt(np.mean(every ** 2)))
        out.append((rms, {r.name: float(ld) for r, ld in zip(checks, loads)}, modes))
    statics = {r.name: _with_own_load(after_data, replace(r, load_kg=None))[1] for r in checks if r.load_kg is not None}
    measured = {r.name: [m for _, m in measured_ringing(r, apply(data, [], {}, np.zeros(0), r))] for r in checks}
    rings = {name: list(zip(measured[name], out[0][2][name], out[1][2][name])) for name in measured}
    return Check(out[0][0], out[1][0], out[0][1], out[1][1], statics, float(data["load"]["max_mass_kg"]), rings)

