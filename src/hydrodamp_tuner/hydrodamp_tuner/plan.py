"""The tuning plan: which gain schedule to tune, over which points, with which episodes (YAML).

The plan's grid is the schedule's: every ``load_kg`` times every ``angle_deg`` of ``axes``, for the
raise and the lower table (and every ``current``, the lever magnitude, if given: the episode's lever
is scaled to it), is one scheduling point, tuned on its own episode (seed 4.5: "one tuning
per scheduling point"). ``episodes`` gives, per direction and starting angle, the lever input; the
load comes from the grid. The controller schedules over the angle at which the lever left zero
(``controller``), so an episode that starts at its grid angle runs the gains the schedule will use.
See ``config/tuning_crane.yaml`` for a documented example.
"""
from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field
from dataclasses import fields as dataclass_fields
from pathlib import Path

from hydrodamp_common.config_files import config_dir, read_yaml_extends, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.operator_profile import PROFILE_KEYS, load_profiles, parse_profile
from hydrodamp_common.strict_keys import VALUE, Each, Keys, OneOf, check_keys, did_you_mean
from hydrodamp_controller.gain_schedule import (
    FEEDBACKS,
    GAIN_NAMES,
    LoweringBalance,
    parse_angle_hold,
    parse_lowering_balance,
    parse_rest_watch,
)
from hydrodamp_controller.rest_watch import RestWatchConfig
from hydrodamp_controller.supervisor import SLEW_RATE_MIN, SupervisorConfig

from .costs import COST_KINDS, CostSpec
from .episode import DIRECTIONS, MOVING, TARGETS, Episode, is_target, scale_lever, with_start
from .extremum_seeking import ESConfig, GainBounds

PLAN_AXES = ("load_kg", "current", "angle_deg")   # in the gain schedule's axis order

COST_KEYS = Keys({k: VALUE for k in ("kind", "target", "t1_s", "t2_s", "f1_hz", "f2_hz", "highpass_hz", "end_tol_deg",
                                     "tolerance", "terms")},
                 {"kind": f"one of {', '.join(COST_KINDS)}", "target": "angle, accelerometer[.<name>], p_raise, p_lower",
                  "t1_s": "window start, s", "t2_s": "window end, s", "f1_hz": "band low edge, Hz",
                  "f2_hz": "band high edge, Hz", "highpass_hz": "high-pass of the target before the cost, Hz",
                  "end_tol_deg": "final angle tolerance (lost travel), deg",
                  "tolerance": "final_offset / creep: allowed in the target's unit; else a fraction",
                  "terms": "weighted: a list of [weight, {cost}]"})
PLAN_KEYS = Keys({
    "machine": VALUE, "section": VALUE, "feedback": VALUE, "hp_cutoff_hz": VALUE, "lp_cutoff_hz": VALUE,
    "valve_overlap": VALUE, "lowering_balance": VALUE, "description": VALUE, "on_flagged": VALUE,
    "directions": VALUE, "angle_hold": VALUE, "delay_samples": VALUE, "sensor_noise": VALUE, "stop_grid": VALUE,
    "rest_watch": VALUE,
    "supervisor": Keys({"authority": VALUE, "slew_rate": VALUE},
                       {"authority": "largest correction, share of full opening (default 0.3)",
                        "slew_rate": "largest change of the correction, opening per s (default 20)"}),
    "gains": Each(Keys({"lower": VALUE, "upper": VALUE, "start": VALUE, "scale": VALUE},
                       {"lower": "lowest gain the search may try", "upper": "highest",
                        "start": "where it starts (default: 0, or the bound nearest it)",
                        "scale": "a second, fine search in this unit (optional)"}), "gain"),
    "extremum_seeking": Keys({f.name: VALUE for f in dataclass_fields(ESConfig)},
                             {f.name: "see hydrodamp_tuner.extremum_seeking.ESConfig" for f in dataclass_fields(ESConfig)}),
    "iterations": Keys({"max": VALUE, "min": VALUE, "tolerance": VALUE, "window": VALUE},
                       {"max": "episodes per point at most (default 150)", "min": "at least (default 30)",
                        "tolerance": "converged: the estimate moves less than this share ...",
                        "window": "... over this many iterations"}),
    "cost": COST_KEYS,
    "axes": Each(VALUE, "axis"),
    "episodes": Each(Keys({"direction": VALUE, "angle_deg": VALUE, "profile": OneOf(PROFILE_KEYS), "cost": COST_KEYS},
                          {"direction": "the table the episode tunes", "angle_deg": "its angle on axes.angle_deg",
                           "profile": "a profile of config/cycles.yaml by name, or one inline",
                           "cost": "this episode's cost instead of the plan's"}), "episode"),
}, {"machine": "machine description (name in config/ or path)", "section": "the section tuned",
    "feedback": "pressure, raise_pressure, rod or acceleration", "hp_cutoff_hz": "H10's high-pass, Hz",
    "lp_cutoff_hz": "H10's low-pass, Hz (optional)", "valve_overlap": "override of the edges' overlap",
    "lowering_balance": "lowering corrections scaled at rest", "description": "free text",
    "on_flagged": "safe or keep: what a point the stability check flags gets",
    "directions": "the tables tuned (raise, lower, rest_after_raise, rest_after_lower)",
    "angle_hold": "per section: the boom angle compensator's gains", "delay_samples": "extra loop delay, samples",
    "sensor_noise": "simulate the sensors' noise", "stop_grid": "gain: halvings of a stop point's candidate grid",
    "rest_watch": "the schedule's rest_watch (the watch on the boom at rest), used while tuning too",
    "supervisor": "authority and slew rate while tuning", "gains": "P, I, D: their bounds",
    "extremum_seeking": "the seeker's settings", "iterations": "per point: max, min, tolerance, window",
    "cost": "the cost every episode uses unless it gives its own", "axes": "load_kg, current, angle_deg grids",
    "episodes": "name: the episode of each direction (and angle)"})


@dataclass
class TuningPlan:
    machine: str                          # machine description (config name or path)
    section: str                          # the tuned section; the others keep zero gains
    feedback: str
    hp_cutoff_hz: float
    supervisor: SupervisorConfig
    gains: list[GainBounds]               # the tuned gains (P, D and I when enabled)
    es: ESConfig
    axes: dict[str, list[float]]          # load_kg; current (|C_n|) and angle_deg if the schedule is over them
    episodes: list[Episode]               # one per scheduling point
    max_iterations: int = 150
    min_iterations: int = 30
    tolerance: float = 0.01               # converged: theta^ moved less than this (normalised) ...
    window: int = 20                      # ... over this many iterations
    delay_samples: int = 0                # sample-to-command latency of the graph the gains are for
    noise: bool = True
    on_flagged: str = "safe"              # safe: write the best gains the stability check passes; keep: write them flagged
    directions: tuple = DIRECTIONS        # tuned tables; a plan with raise only writes its gains to both
    angle_hold: dict | None = None        # section -> AngleHoldConfig: the boom angle compensator (Fig. 80)
    lp_cutoff_hz: float | None = None     # the feedback's low-pass, as the schedule's key
    valve_overlap: float = 0.0            # the spool overlap the correction jumps at rest, as the schedule's key
    lowering_balance: LoweringBalance | None = None   # lowering corrections scaled at rest, as the schedule's key
    rest_watch: RestWatchConfig | None = None   # the watch on the boom at rest, as the schedule's key
    stop_grid: dict[str, int] = field(default_factory=dict)   # gain -> halvings: a stop point's grid of candidates
    source: str = ""
    extra: dict = field(default_factory=dict)
    # robust tuning (hydrodamp_tuner.robust): descriptions drawn about ``machine``, every point scored
    # on it and on each, the ``robust_quantile`` of J / J_ol over them the cost
    variants: tuple[str, ...] = ()
    robust_quantile: float = 1.0


# Every episode that ends in a stop is scored on where the boom goes after it, unless its cost says
# itself: a high-passed accelerometer does not see a boom that sinks after a damped stop (a schedule
# tuned on the vibration alone let a boom sink 0.3-4 deg in the seconds after every stop)
STOP_TERM_WEIGHT = 5.0
STOP_FINAL_TOL_DEG = 0.3       # where the boom ends against the open loop's end
STOP_CREEP_AFTER_S = 1.5       # the creep window: from this long after the release (the stop has rung out) ...
STOP_CREEP_MIN_S = 0.5         # ... to the episode's end, at least this long
STOP_CREEP_TOL_DEG = 0.05      # drift beyond the open loop's own over that window


def with_stop_terms(ep: Episode) -> CostSpec:
    """The episode's cost with a final_offset and a creep term on the angle added if it ends in a
    stop (the tuned lever back at zero) and its cost has none of that kind."""
    cost, t_release, duration = ep.cost, ep.t_release, ep.profile.duration
    if t_release >= duration:
        return cost
    kinds = {s.kind for _, s in cost.terms} if cost.kind == "weighted" else {cost.kind}
    add = []
    if "final_offset" not in kinds:
        add.append((STOP_TERM_WEIGHT, CostSpec("final_offset", "angle", tolerance=STOP_FINAL_TOL_DEG)))
    t1 = t_release + STOP_CREEP_AFTER_S
    if "creep" not in kinds and duration - t1 >= STOP_CREEP_MIN_S:
        add.append((STOP_TERM_WEIGHT, CostSpec("creep", "angle", t1=t1, tolerance=STOP_CREEP_TOL_DEG)))
    if not add:
        return cost
    terms = list(cost.terms) if cost.kind == "weighted" else [(1.0, cost)]
    return CostSpec("weighted", terms=terms + add)


def _num(d: dict, key: str, default, lo: float, hi: float, where: str, source: str) -> float:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (lo <= v <= hi) or not math.isfinite(v):
        raise ConfigError(f"{where}{key}", v, f"must be a number in [{lo:g}, {hi:g}]", source)
    return float(v)


def _cost(d, where: str, source: str) -> CostSpec:
    if not isinstance(d, dict):
        raise ConfigError(where, d, "must be a mapping with kind, target, ...", source)
    check_keys(d, COST_KEYS, source, where)       # a weighted cost's terms are checked as they are read
    kind = d.get("kind", "j_psi")
    if kind not in COST_KINDS:
        raise ConfigError(f"{where}.kind", kind, f"must be one of {', '.join(COST_KINDS)}", source)
    target = d.get("target", "angle")
    if kind != "weighted" and not is_target(str(target)):
        raise ConfigError(f"{where}.target", target, f"must be one of {', '.join(TARGETS)} (psi: an alias of angle) "
                          "or accelerometer.<name>", source)
    terms = []
    if kind == "weighted":
        raw = d.get("terms")
        if not isinstance(raw, list) or not raw:
            raise ConfigError(f"{where}.terms", raw, "must be a list of [weight, {kind: ..., target: ...}]", source)
        for i, term in enumerate(raw):
            if not (isinstance(term, list) and len(term) == 2 and isinstance(term[0], (int, float))):
                raise ConfigError(f"{where}.terms[{i}]", term, "must be [weight, {cost}]", source)
            terms.append((float(term[0]), _cost(term[1], f"{where}.terms[{i}]", source)))
    opt = {k: d.get(k) for k in ("t1_s", "t2_s", "highpass_hz")}
    for k, v in opt.items():
        if v is not None and (not isinstance(v, (int, float)) or v < 0):
            raise ConfigError(f"{where}.{k}", v, "must be a non-negative number", source)
    tol = d.get("tolerance", 0.0)
    if kind in ("final_offset", "creep"):
        if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not 0.0 <= tol < 1e3:
            raise ConfigError(f"{where}.tolerance", tol, "must be a non-negative number in the target's unit", source)
    elif not isinstance(tol, (int, float)) or not 0.0 <= tol < 1.0:
        raise ConfigError(f"{where}.tolerance", tol, "must be a fraction in [0, 1)", source)
    return CostSpec(kind, target, opt["t1_s"], opt["t2_s"], float(d.get("f1_hz", 0.0)), float(d.get("f2_hz", 8.0)),
                    opt["highpass_hz"], float(d.get("end_tol_deg", 0.1)), float(tol), terms)


def load_plan(path: str | Path) -> TuningPlan:
    """Read and check a plan; ConfigError names the key, the value and the reason."""
    path = Path(resolve_config(path) if not Path(path).exists() else path)
    src = str(path)
    d = read_yaml_extends(path)
    if not isinstance(d, dict):
        raise ConfigError("file", type(d).__name__, "top level must be a mapping", src)
    check_keys(d, PLAN_KEYS, src)
    machine_name = d.get("machine", "crane")
    machine = load_machine(resolve_config(machine_name))
    section = d.get("section")
    if section not in machine.section_names:
        raise ConfigError("section", section, f"must be a section of {machine.name}: {', '.join(machine.section_names)}", src)
    feedback = d.get("feedback", "pressure")
    if feedback not in FEEDBACKS:
        raise ConfigError("feedback", feedback, f"must be one of {', '.join(FEEDBACKS)}", src)
    hp = _num(d, "hp_cutoff_hz", 1.0, 0.01, 50.0, "", src)
    lp = None if d.get("lp_cutoff_hz") is None else _num(d, "lp_cutoff_hz", None, hp, 200.0, "", src)
    if lp == hp:
        raise ConfigError("lp_cutoff_hz", lp, "must lie above hp_cutoff_hz (nothing would pass)", src)
    overlap = _num(d, "valve_overlap", 0.0, 0.0, 0.49, "", src)
    try:
        balance = parse_lowering_balance(d.get("lowering_balance"), overlap)
        rest_watch = parse_rest_watch(d.get("rest_watch"))
    except ConfigError as e:
        raise ConfigError(e.key, e.value, e.reason, src) from None

    sup_d = d.get("supervisor") or {}
    if not isinstance(sup_d, dict):
        raise ConfigError("supervisor", sup_d, "must be a mapping", src)
    sup = SupervisorConfig(authority=_num(sup_d, "authority", 0.3, 0.0, 1.0, "supervisor.", src),
                           slew_rate=_num(sup_d, "slew_rate", 20.0, SLEW_RATE_MIN, 1e6, "supervisor.", src),
                           recovery_hold_s=0.0, recovery_ramp_s=0.0)

    gains_d = d.get("gains")
    if not isinstance(gains_d, dict) or not gains_d:
        raise ConfigError("gains", gains_d, "must map P, I, D to their bounds {lower, upper[, start, scale]}", src)
    bounds = []
    for g in GAIN_NAMES:                         # in P, I, D order whatever the file's order
        if g not in gains_d:
            continue
        b = gains_d[g]
        if not isinstance(b, dict):
            raise ConfigError(f"gains.{g}", b, "must be {lower: ..., upper: ...}", src)
        lo, hi = _num(b, "lower", None, -1e6, 1e6, f"gains.{g}.", src), _num(b, "upper", None, -1e6, 1e6, f"gains.{g}.", src)
        if not lo < hi:
            raise ConfigError(f"gains.{g}", b, "lower must be below upper", src)
        # the seed starts from zero gains, the machine without control; zero outside the bounds: the nearest
        start = _num(b, "start", min(max(0.0, lo), hi), lo, hi, f"gains.{g}.", src)
        scale = _num(b, "scale", None, 1e-9, 1e6, f"gains.{g}.", src) if "scale" in b else None
        bounds.append(GainBounds(g, lo, hi, start, scale))
    bad = [g for g in gains_d if g not in GAIN_NAMES]
    if bad:
        raise ConfigError(f"gains.{bad[0]}", gains_d[bad[0]], did_you_mean(bad[0], GAIN_NAMES) + " (gains: P, I, D)", src)

    es_d = d.get("extremum_seeking") or {}
    try:
        es = ESConfig(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in es_d.items()})
    except TypeError as e:
        raise ConfigError("extremum_seeking", es_d, f"unknown setting ({e})", src) from None
    except ValueError as e:
        raise ConfigError("extremum_seeking", es_d, str(e), src) from None
    it = d.get("iterations") or {}
    cost = _cost(d.get("cost", {}), "cost", src)

    axes_d = d.get("axes")
    if not isinstance(axes_d, dict) or "load_kg" not in axes_d:
        raise ConfigError("axes", axes_d, "must give load_kg (and optionally current, angle_deg) grid values", src)
    axes = {}
    for a, v in axes_d.items():
        if a not in PLAN_AXES:
            raise ConfigError(f"axes.{a}", v, f"unknown axis; the tuner schedules over {', '.join(PLAN_AXES)}", src)
        if not isinstance(v, list) or not v or any(not isinstance(x, (int, float)) for x in v) or sorted(set(v)) != v:
            raise ConfigError(f"axes.{a}", v, "must be a list of strictly increasing numbers", src)
        axes[a] = [float(x) for x in v]
    if "current" in axes and not all(0.0 < c <= 1.0 for c in axes["current"]):
        raise ConfigError("axes.current", axes_d["current"], "lever magnitudes must lie in (0, 1]", src)

    profiles = load_profiles(config_dir() / "cycles.yaml")
    eps_d = d.get("episodes")
    if not isinstance(eps_d, dict) or not eps_d:
        raise ConfigError("episodes", eps_d, "must map episode names to {direction, angle_deg, profile}", src)
    templates: dict[tuple[str, float | None], tuple[str, object, CostSpec]] = {}
    for name, e in eps_d.items():
        w = f"episodes.{name}"
        if not isinstance(e, dict):
            raise ConfigError(w, e, "must be a mapping", src)
        direction = e.get("direction")
        if direction not in DIRECTIONS:
            raise ConfigError(f"{w}.direction", direction, f"must be one of {', '.join(DIRECTIONS)}", src)
        prof = e.get("profile")
        if isinstance(prof, str):
            if prof not in profiles:
                raise ConfigError(f"{w}.profile", prof, f"not a profile of config/cycles.yaml ({', '.join(sorted(profiles))})", src)
            profile = profiles[prof]
        elif isinstance(prof, dict):
            profile = parse_profile(name, prof, src)
        else:
            raise ConfigError(f"{w}.profile", prof, "must name a profile of config/cycles.yaml or give one inline", src)
        try:
            profile.check_against(machine)
        except ConfigError as err:
            raise ConfigError(f"{w}.{err.key}", err.value, err.reason, src) from None
        if "angle_deg" in axes:
            ang = e.get("angle_deg")
            if ang not in axes["angle_deg"]:
                raise ConfigError(f"{w}.angle_deg", ang, f"must be one of axes.angle_deg {axes['angle_deg']}", src)
        else:
            ang = None
        ep_cost = _cost(e["cost"], f"{w}.cost", src) if "cost" in e else cost
        if (direction, ang) in templates:
            raise ConfigError(w, name, f"a second episode for {direction} at angle {ang}", src)
        templates[(direction, ang)] = (name, profile, ep_cost)
    directions = d.get("directions", list(MOVING))
    if (not isinstance(directions, list) or not directions or any(x not in DIRECTIONS for x in directions)
            or len(set(directions)) != len(directions)):
        raise ConfigError("directions", directions, f"must list tables of {', '.join(DIRECTIONS)} "
                          "(raise only: its gains for both moving tables)", src)
    if not any(x in MOVING for x in directions):
        raise ConfigError("directions", directions, "must tune raise or lower too (the tables a moving lever uses)", src)
    if [x for x in directions if x in MOVING] == ["lower"]:
        raise ConfigError("directions", directions, "a single tuned direction must be raise (the controller's table at a zero lever)", src)
    try:
        angle_hold = parse_angle_hold(d.get("angle_hold"), machine.section_names)
    except ConfigError as err:
        raise ConfigError(err.key, err.value, err.reason, src) from None
    angles = axes.get("angle_deg", [None])
    currents = axes.get("current", [None])
    episodes = []
    for direction in directions:
        for ang in angles:
            if (direction, ang) not in templates:
                raise ConfigError("episodes", sorted(eps_d), f"no episode for {direction} at angle_deg {ang}", src)
            name, profile, ep_cost = templates[(direction, ang)]
            # a stop point is the lever at rest: the rest tables have no current axis, the episode
            # plays its lever as written
            for cur in (currents if direction in MOVING else [None]):
                # the current axis scales the episode's lever (written for the full lever)
                prof = profile if cur is None else scale_lever(profile, section, cur)
                for load in axes["load_kg"]:
                    a = ang if ang is not None else math.degrees(profile.initial_angles.get(section, math.nan))
                    tag = "" if cur is None else f"_{round(100 * cur):d}pct"
                    ep = Episode(f"{name}{tag}_{load:g}kg", section, direction, load, a,
                                 with_start(prof, section, a, load), ep_cost, 1.0 if cur is None else cur)
                    episodes.append(dataclasses.replace(ep, cost=with_stop_terms(ep)))
    stop_grid = d.get("stop_grid") or {}
    if not isinstance(stop_grid, dict):
        raise ConfigError("stop_grid", stop_grid, "must be a mapping gain: halvings, e.g. {P: 5, D: 3}", src)
    for g, n in stop_grid.items():
        if g not in [b.name for b in bounds]:
            raise ConfigError(f"stop_grid.{g}", n, f"must be a tuned gain: {', '.join(b.name for b in bounds)}", src)
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 8:
            raise ConfigError(f"stop_grid.{g}", n, "must be a whole number of halvings in [1, 8]", src)
    on_flagged = d.get("on_flagged", "safe")
    if on_flagged not in ("safe", "keep"):
        raise ConfigError("on_flagged", on_flagged, "must be 'safe' (best gains that pass the stability check) or 'keep'", src)
    return TuningPlan(
        on_flagged=on_flagged, directions=tuple(directions), angle_hold=angle_hold, machine=str(machine_name), section=section, feedback=feedback, hp_cutoff_hz=hp, supervisor=sup,
        lp_cutoff_hz=lp, valve_overlap=overlap, lowering_balance=balance, rest_watch=rest_watch, stop_grid=dict(stop_grid),
        gains=bounds, es=es, axes=axes, episodes=episodes,
        max_iterations=int(_num(it, "max", 150, 2, 100000, "iterations.", src)),
        min_iterations=int(_num(it, "min", 30, 1, 100000, "iterations.", src)),
        tolerance=_num(it, "tolerance", 0.01, 0.0, 1.0, "iterations.", src),
        window=int(_num(it, "window", 20, 2, 10000, "iterations.", src)),
        delay_samples=int(_num(d, "delay_samples", 0, 0, 1000, "", src)),
        noise=bool(d.get("sensor_noise", True)), source=src)


def select_episodes(plan: TuningPlan, pattern: str | None) -> list[Episode]:
    """The plan's points whose name matches the regular expression ``pattern`` (all if None).

    Raises:
        ConfigError: nothing matches (the points are listed)."""
    eps = [e for e in plan.episodes if not pattern or re.search(pattern, e.name)]
    if not eps:
        raise ConfigError("--points", pattern, f"matches no point of the plan ({', '.join(e.name for e in plan.episodes)})")
    return eps
