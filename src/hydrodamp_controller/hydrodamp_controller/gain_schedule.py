"""Gain scheduler of seed 4.4 (Eq. 4.16): P*, I*, D* = f(M_L, p_WR, p_WL, i_n) as interpolated tables.

One table set per section and per direction of the valve current (raise: i_n >= 0, lower: i_n < 0,
as the seed's wheel loader uses separate raise / lower gains, 9.1). Each table is defined over any
subset of the scheduling axes, always in this order:

    load_kg      estimated load mass M_L (H9)
    p_raise_bar  raise workport pressure p_WR
    p_lower_bar  lower workport pressure p_WL
    current      |i_n|, the operator's normalised command
    angle_deg    the section's own joint angle (psi for the outer boom; the estimator's, H8) when
                 its lever last left zero: the boom position a motion starts from, which the
                 seed's pressures stand in for; held through the motion and the stop after it, as
                 the tuner tunes one set of gains per motion (seed Table 3)

Inside the grid the gains are multilinear interpolations; outside they are clamped to the edge and
the lookup says so (the controller reports it on /diagnostics). The file format is the one the tuner
writes; see docs/formats.md for a worked example. The lookup is a compiled loop over the 2^n
corners: scipy's RegularGridInterpolator gives the same numbers (the tests check it) but costs
~40 us per call, more than the controller's whole step budget.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml
from numba import njit

from hydrodamp_common.config_files import read_yaml
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.strict_keys import VALUE, Each, Keys, check_keys

from .boom_angle_compensator import AngleHoldConfig
from .rest_watch import LIMITS as REST_WATCH_LIMITS
from .rest_watch import RestWatchConfig

AXES = ("load_kg", "p_raise_bar", "p_lower_bar", "current", "angle_deg")
AXIS_SCALE = {"load_kg": 1.0, "p_raise_bar": 1e5, "p_lower_bar": 1e5, "current": 1.0,
              "angle_deg": math.pi / 180.0}  # to SI
DIRECTIONS = ("raise", "lower")
# optional tables for the lever at rest after a motion (the stop): the section's axes without
# ``current`` (|C_n| is 0 there); absent, the last direction's table acts at rest
REST_TABLES = ("rest_after_raise", "rest_after_lower")
TABLES = DIRECTIONS + REST_TABLES
GAIN_TABLE_KEYS = Keys({"P": VALUE, "I": VALUE, "D": VALUE},
                       {"P": "P* over the axes' grid (nested lists) or one number", "I": "I*, as P", "D": "D*, as P"})
SCHEDULE_KEYS = Keys({
    "machine": VALUE, "feedback": VALUE, "hp_cutoff_hz": VALUE, "lp_cutoff_hz": VALUE, "valve_overlap": VALUE,
    "sections": Each(Keys({"axes": Each(VALUE, "axis"), **{t: GAIN_TABLE_KEYS for t in TABLES}},
                          {"axes": f"grid values per axis ({', '.join(AXES)})", "raise": "gains while raising",
                           "lower": "gains while lowering", "rest_after_raise": "the stop after a raise (optional)",
                           "rest_after_lower": "the stop after a lowering (optional)"}), "section"),
    "tuning": Keys({}, open=True), "angle_hold": VALUE, "lowering_balance": VALUE,
    "rest_watch": Keys({**{k: VALUE for k in REST_WATCH_LIMITS}, "one_way": VALUE},
                       {**{k: f"rest_watch.{k} ({lo:g}..{hi:g})" for k, (lo, hi) in REST_WATCH_LIMITS.items()},
                        "one_way": "whether a correction that keeps metering one way is withdrawn (true, false)"}),
}, {"machine": "the machine's name (informative)", "feedback": "pressure, raise_pressure, rod or acceleration",
    "hp_cutoff_hz": "H10's high-pass, Hz", "lp_cutoff_hz": "H10's low-pass, Hz (optional)",
    "valve_overlap": "override of the edges' overlap", "sections": "per section: axes and tables",
    "tuning": "the tuner's record of every point (not read by the controller but for flagged points)",
    "angle_hold": "per section: the boom angle compensator", "lowering_balance": "lowering corrections scaled at rest",
    "rest_watch": "the bounds of the watch on the boom at rest (controller's rest_watch; defaults if absent)"})
GAIN_NAMES = ("P", "I", "D")
FEEDBACKS = ("pressure", "raise_pressure", "rod", "acceleration")


@njit(cache=True)
def multilinear(grid_flat, offsets, sizes, table, point, out):
    """Interpolate ``table`` (flattened, C order, last axis = gains) at ``point``; clamps at the edges.

    Returns True if the point lay inside the grid on every axis."""
    n = sizes.shape[0]
    inside = True
    idx = np.empty(n, np.int64)
    frac = np.empty(n)
    for a in range(n):
        g = grid_flat[offsets[a]:offsets[a] + sizes[a]]
        x = point[a]
        if sizes[a] == 1:
            idx[a], frac[a] = 0, 0.0
            continue
        if x <= g[0]:
            inside = inside and x == g[0]
            idx[a], frac[a] = 0, 0.0
        elif x >= g[sizes[a] - 1]:
            inside = inside and x == g[sizes[a] - 1]
            idx[a], frac[a] = sizes[a] - 2, 1.0
        else:
            j = np.searchsorted(g, x) - 1
            idx[a], frac[a] = j, (x - g[j]) / (g[j + 1] - g[j])
    m = out.shape[0]
    out[:] = 0.0
    for corner in range(1 << n):
        w = 1.0
        flat = 0
        for a in range(n):
            bit = (corner >> a) & 1
            if sizes[a] == 1:
                if bit:
                    w = 0.0
                k = 0
            else:
                k = idx[a] + bit
                w *= frac[a] if bit else 1.0 - frac[a]
            flat = flat * sizes[a] + k
        if w != 0.0:
            for c in range(m):
                out[c] += w * table[flat * m + c]
    return inside


@dataclass
class GainTable:
    axes: tuple[str, ...]            # subset of AXES, in AXES order
    grids: list[np.ndarray]          # SI
    values: np.ndarray               # shape (*len(grids), 3): P, I, D

    def __post_init__(self) -> None:
        self._flat_grid = np.concatenate(self.grids) if self.grids else np.zeros(0)
        self._sizes = np.array([len(g) for g in self.grids], np.int64)
        self._offsets = np.concatenate([[0], np.cumsum(self._sizes)[:-1]]).astype(np.int64)
        self._table = np.ascontiguousarray(self.values.reshape(-1))
        self._point = np.zeros(len(self.axes))
        self._out = np.zeros(3)
        self._pick = [AXES.index(a) for a in self.axes]

    def lookup(self, operating_point: np.ndarray) -> tuple[tuple[float, float, float], bool]:
        """Gains (P, I, D) at the operating point (all of AXES, SI); and whether it was inside."""
        if not self.axes:
            return tuple(self._table.tolist()), True
        for j, a in enumerate(self._pick):
            self._point[j] = operating_point[a]
        inside = multilinear(self._flat_grid, self._offsets, self._sizes, self._table, self._point, self._out)
        # a tuple of floats: the compensator keeps its gains as plain floats (its step is per sample)
        return tuple(self._out.tolist()), bool(inside)


@dataclass(frozen=True)
class LoweringBalance:
    """Equal flow per unit correction both ways on a post-compensated load-sensing section at rest.

    A raise correction meters P -> A across the pressure compensator's margin,
    q = c_d A_PA(u) sqrt(2 Delta p_m / rho); a lowering one meters A -> T across the whole raise
    pressure, q = c_d A_AT(u) sqrt(2 p_WR / rho) (seed 7.1, 9.2.2). With edges of the same shape the
    lowering answers (A_AT / A_PA) sqrt(p_WR / Delta p_m) times more strongly (2.2 on the wheel loader
    at its carry pressure), so a correction that oscillates about zero rectifies into a net lowering
    the boom angle hold has to fight. Negative corrections are scaled by the inverse."""
    area_ratio: float      # A_PA / A_AT at equal opening (supply-to-workport over workport-to-tank)
    margin_pa: float       # Delta p_m, the load-sensing margin across the compensated edge

    def factor(self, p_raise: float) -> float:
        """Scale of a lowering correction at raise pressure p_WR (Pa); never above ``area_ratio``."""
        return self.area_ratio * math.sqrt(self.margin_pa / max(p_raise, self.margin_pa))

    def to_yaml(self) -> dict:
        return {"area_ratio": self.area_ratio, "margin_bar": self.margin_pa / 1e5}


def parse_lowering_balance(d, valve_overlap: float, key: str = "lowering_balance") -> LoweringBalance | None:
    """``{area_ratio, margin_bar}`` or absent; only with a ``valve_overlap``, the lever's range it acts in."""
    if d is None:
        return None
    if not isinstance(d, dict) or set(d) != {"area_ratio", "margin_bar"}:
        raise ConfigError(key, d, "must be {area_ratio, margin_bar} (A_PA / A_AT, load-sensing margin in bar)")
    if not valve_overlap:
        raise ConfigError(key, d, "acts only with the lever inside valve_overlap: give valve_overlap too")
    for name, lo, hi in (("area_ratio", 0.05, 20.0), ("margin_bar", 1.0, 100.0)):
        v = d[name]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
            raise ConfigError(f"{key}.{name}", v, f"must be a number in [{lo:g}, {hi:g}]")
    return LoweringBalance(float(d["area_ratio"]), float(d["margin_bar"]) * 1e5)


@dataclass
class GainSchedule:
    feedback: str
    hp_cutoff_hz: float
    tables: dict[str, dict[str, GainTable]]     # section -> direction -> table
    machine: str = ""
    source: str = ""
    tuning: dict | None = None      # the tuner's record of every point (not used by the lookup)
    angle_hold: dict[str, AngleHoldConfig] | None = None   # section -> boom angle compensator (Fig. 80)
    lp_cutoff_hz: float | None = None   # the feedback's low-pass (compensator.H10Compensator); None: none
    valve_overlap: float = 0.0          # spool overlap the correction jumps at rest (controller.DampingController)
    lowering_balance: LoweringBalance | None = None   # lowering corrections scaled at rest (controller.DampingController)
    rest_watch: RestWatchConfig | None = None   # the watch on the boom at rest (rest_watch); None: its defaults

    def lookup(self, section: str, current: float, operating_point: np.ndarray) -> tuple[tuple[float, float, float], bool]:
        return self.tables[section]["raise" if current >= 0.0 else "lower"].lookup(operating_point)

    def to_yaml(self) -> str:
        """The file format, as the tuner writes it."""
        out: dict = {"machine": self.machine, "feedback": self.feedback, "hp_cutoff_hz": self.hp_cutoff_hz}
        if self.lp_cutoff_hz is not None:
            out["lp_cutoff_hz"] = self.lp_cutoff_hz
        if self.valve_overlap:
            out["valve_overlap"] = self.valve_overlap
        if self.lowering_balance is not None:
            out["lowering_balance"] = self.lowering_balance.to_yaml()
        out["sections"] = {}
        for sec, dirs in self.tables.items():
            d: dict = {}
            first = next(iter(dirs.values()))
            d["axes"] = {a: (g / AXIS_SCALE[a]).tolist() for a, g in zip(first.axes, first.grids)}
            for name in TABLES:
                if name in dirs:
                    t = dirs[name]
                    d[name] = {gn: t.values[..., i].tolist() for i, gn in enumerate(GAIN_NAMES)}
            out["sections"][sec] = d
        if self.angle_hold:
            out["angle_hold"] = {sec: angle_hold_yaml(c) for sec, c in self.angle_hold.items()}
        if self.rest_watch is not None:
            out["rest_watch"] = dataclasses.asdict(self.rest_watch)
        if self.tuning is not None:
            out["tuning"] = self.tuning
        return yaml.safe_dump(out, sort_keys=False, default_flow_style=None, width=110)


def _table(values, shape: tuple[int, ...], key: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float) if not isinstance(values, (int, float)) else np.full(shape, float(values))
    if arr.shape == ():
        arr = np.full(shape, float(arr))
    if arr.shape != shape:
        raise ConfigError(key, values if arr.size < 20 else f"array of shape {list(arr.shape)}",
                          f"a table of shape {list(arr.shape)} where the axes want {list(shape)} "
                          "(one entry per grid point) or one number")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(key, values, "must be finite")
    return arr


def parse_schedule(data: dict, sections: list[str] | None = None, source: str = "",
                   allow_flagged: bool = False) -> GainSchedule:
    """Validate a gain-schedule mapping; raises ConfigError naming the key, the value and why.

    A point the tuner's stability check flagged (closed loop unstable, or less damped than open
    loop) refuses the whole schedule unless ``allow_flagged``."""
    try:
        if not isinstance(data, dict):
            raise ConfigError("file", type(data).__name__, "top level must be a mapping")
        check_keys(data, SCHEDULE_KEYS)
        feedback = data.get("feedback", "pressure")
        if feedback not in FEEDBACKS:
            raise ConfigError("feedback", feedback, f"must be one of {', '.join(FEEDBACKS)}")
        hp = data.get("hp_cutoff_hz", 1.0)
        if not isinstance(hp, (int, float)) or not 0.0 < hp < 50.0:
            raise ConfigError("hp_cutoff_hz", hp, "must be a number between 0 and 50 Hz")
        lp = data.get("lp_cutoff_hz")
        if lp is not None and (isinstance(lp, bool) or not isinstance(lp, (int, float)) or not hp < lp < 200.0):
            raise ConfigError("lp_cutoff_hz", lp, f"must be a number between hp_cutoff_hz ({hp:g}) and 200 Hz, or absent")
        overlap = data.get("valve_overlap", 0.0)
        if isinstance(overlap, bool) or not isinstance(overlap, (int, float)) or not 0.0 <= overlap < 0.5:
            raise ConfigError("valve_overlap", overlap, "must be a normalised current in [0, 0.5)")
        secs = data.get("sections")
        if not isinstance(secs, dict) or not secs:
            raise ConfigError("sections", secs, "must map section names to their tables")
        tables: dict[str, dict[str, GainTable]] = {}
        for name, sd in secs.items():
            key = f"sections.{name}"
            if sections is not None and name not in sections:
                raise ConfigError(key, name, f"not a section of the machine ({', '.join(sections)})")
            if not isinstance(sd, dict):
                raise ConfigError(key, sd, "must be a mapping with axes, raise and lower")
            axes = sd.get("axes") or {}
            if not isinstance(axes, dict):
                raise ConfigError(f"{key}.axes", axes, "must map axis names to increasing grid values")
            names = [a for a in AXES if a in axes]
            bad = [a for a in axes if a not in AXES]
            if bad:
                raise ConfigError(f"{key}.axes.{bad[0]}", axes[bad[0]], f"unknown axis (axes: {', '.join(AXES)})")
            grids = []
            for a in names:
                g = np.asarray(axes[a], dtype=float).ravel() if isinstance(axes[a], list) else None
                if g is None or len(g) == 0 or not np.all(np.isfinite(g)) or np.any(np.diff(g) <= 0):
                    raise ConfigError(f"{key}.axes.{a}", axes[a], "must be a non-empty list of strictly increasing numbers")
                grids.append(g * AXIS_SCALE[a])
            tables[name] = {}
            extra_keys = set(sd) - {"axes", *TABLES}
            if extra_keys:
                k0 = sorted(extra_keys)[0]
                raise ConfigError(f"{key}.{k0}", sd[k0], f"unknown key (axes, {', '.join(TABLES)})")
            for d in TABLES:
                gd = sd.get(d)
                if d in REST_TABLES:
                    if gd is None:
                        continue
                    keep = [i for i, a in enumerate(names) if a != "current"]
                    t_names, t_grids = tuple(names[i] for i in keep), [grids[i] for i in keep]
                else:
                    t_names, t_grids = tuple(names), grids
                t_shape = tuple(len(g) for g in t_grids)
                if not isinstance(gd, dict):
                    raise ConfigError(f"{key}.{d}", gd, "must give the gains P, I, D for this direction")
                extra = set(gd) - set(GAIN_NAMES)
                if extra:
                    raise ConfigError(f"{key}.{d}.{sorted(extra)[0]}", gd[sorted(extra)[0]], "unknown gain (P, I, D)")
                vals = np.stack([_table(gd.get(gn, 0.0), t_shape, f"{key}.{d}.{gn}") for gn in GAIN_NAMES], axis=-1)
                tables[name][d] = GainTable(t_names, t_grids, vals)
        missing = [s for s in (sections or []) if s not in tables]
        if missing:
            raise ConfigError("sections", sorted(tables), f"has no tables for section {missing[0]}")
        tuning = data.get("tuning")
        if tuning is not None and not isinstance(tuning, dict):
            raise ConfigError("tuning", tuning, "must be the tuner's mapping of point records")
        for i, rec in enumerate((tuning or {}).get("points") or []):
            # the tuner writes every record whole, ``tuned`` last: a record without it, or with an
            # empty value, is a file cut short (a truncated copy whose cut lands in the record still
            # parses as YAML)
            if not isinstance(rec, dict) or "tuned" not in rec or any(v is None for v in rec.values()):
                raise ConfigError(f"tuning.points[{i}]", rec if not isinstance(rec, dict) else rec.get("episode"),
                                  "an incomplete record: the file is truncated or damaged")
        if tuning is not None and not allow_flagged:
            for i, rec in enumerate(tuning.get("points") or []):
                if isinstance(rec, dict) and rec.get("flagged"):
                    st = rec.get("stability") or {}
                    raise ConfigError(f"tuning.points[{i}]", rec.get("episode"),
                                      f"flagged by the tuner's stability check (stable: {st.get('stable')}, "
                                      f"closed-loop zeta {st.get('closed_loop', {}).get('zeta')} against open-loop "
                                      f"{st.get('open_loop', {}).get('zeta')}); allow_flagged_gains:=true loads it anyway")
        hold = parse_angle_hold(data.get("angle_hold"), sorted(tables))
        return GainSchedule(feedback, float(hp), tables, str(data.get("machine", "")), source, tuning, hold,
                            None if lp is None else float(lp), float(overlap),
                            parse_lowering_balance(data.get("lowering_balance"), overlap),
                            parse_rest_watch(data.get("rest_watch")))
    except ConfigError as e:
        if source and not e.source:
            raise ConfigError(e.key, e.value, e.reason, source) from None
        raise


def parse_rest_watch(d, key: str = "rest_watch") -> RestWatchConfig | None:
    """``{travel_deg, creep_deg, settle_s, withdraw_s, one_way}`` (any of them) or absent."""
    if d is None:
        return None
    if not isinstance(d, dict):
        raise ConfigError(key, d, f"must map {', '.join(REST_WATCH_LIMITS)}, one_way to values")
    if "one_way" in d and not isinstance(d["one_way"], bool):
        raise ConfigError(f"{key}.one_way", d["one_way"], "must be true or false")
    for k, (lo, hi) in REST_WATCH_LIMITS.items():
        v = d.get(k, 0.5 * (lo + hi))
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
            raise ConfigError(f"{key}.{k}", v, f"must be a number in [{lo:g}, {hi:g}]")
    return RestWatchConfig(**{k: float(v) if k != "one_way" else v for k, v in d.items()})


def angle_hold_yaml(c: AngleHoldConfig) -> dict:
    return {"kp_per_deg": c.kp * math.pi / 180.0, "ki_per_deg_s": c.ki * math.pi / 180.0, "limit": c.limit}


def parse_angle_hold(d, sections: list[str], key: str = "angle_hold") -> dict[str, AngleHoldConfig] | None:
    """``{section: {kp_per_deg, ki_per_deg_s, limit}}`` (normalised current per degree of error)."""
    if d is None:
        return None
    if not isinstance(d, dict) or not d:
        raise ConfigError(key, d, "must map section names to {kp_per_deg, ki_per_deg_s, limit}")
    out = {}
    for sec, c in d.items():
        k = f"{key}.{sec}"
        if sec not in sections:
            raise ConfigError(k, sec, f"not a section of the schedule ({', '.join(sections)})")
        if not isinstance(c, dict) or set(c) - {"kp_per_deg", "ki_per_deg_s", "limit"}:
            raise ConfigError(k, c, "must be {kp_per_deg, ki_per_deg_s, limit}")
        vals = {}
        for name, lo, hi in (("kp_per_deg", 0.0, 10.0), ("ki_per_deg_s", 0.0, 10.0), ("limit", 0.0, 1.0)):
            v = c.get(name, 0.0)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
                raise ConfigError(f"{k}.{name}", v, f"must be a number in [{lo:g}, {hi:g}]")
            vals[name] = float(v)
        out[sec] = AngleHoldConfig(vals["kp_per_deg"] * 180.0 / math.pi, vals["ki_per_deg_s"] * 180.0 / math.pi, vals["limit"])
    return out


def load_schedule(path: str | Path, sections: list[str] | None = None, allow_flagged: bool = False) -> GainSchedule:
    return parse_schedule(read_yaml(path), sections, str(path), allow_flagged)


def constant_schedule(sections: list[str], gains: dict[str, dict[str, tuple[float, float, float]]] | None = None,
                      feedback: str = "pressure", hp_cutoff_hz: float = 1.0,
                      angle_hold: dict[str, AngleHoldConfig] | None = None, lp_cutoff_hz: float | None = None,
                      valve_overlap: float = 0.0, lowering_balance: LoweringBalance | None = None,
                      rest_watch: RestWatchConfig | None = None) -> GainSchedule:
    """A schedule without axes (the same gains everywhere): the grid search and tests start here.
    ``gains[section]`` maps raise, lower and optionally rest_after_raise / rest_after_lower to (P, I, D)."""
    tables = {}
    for s in sections:
        tables[s] = {}
        given = (gains or {}).get(s, {})
        for d in TABLES:
            if d in REST_TABLES and d not in given:
                continue
            g = given.get(d, (0.0, 0.0, 0.0))
            tables[s][d] = GainTable((), [], np.array(g, float).reshape(3))
    return GainSchedule(feedback, hp_cutoff_hz, tables, angle_hold=angle_hold, lp_cutoff_hz=lp_cutoff_hz,
                        valve_overlap=valve_overlap, lowering_balance=lowering_balance, rest_watch=rest_watch)


