"""Plausibility of the workport and supply pressure readings: what a stale-timeout cannot see.

A transducer that freezes (a stuck ADC, a CAN gateway that repeats its last frame) keeps arriving on
time, so the staleness check passes it; a controller then damps on a constant and an estimator
integrates a wrong pressure (seen: a frozen raise sensor took the load estimate 54 % high and the
boom 3 deg lower than open loop). Two checks, each O(1) per sample (the controller's step budget is
tens of microseconds):

- **frozen**: a reading that stays within its quantisation step (``resolution``, the description's
  Table 5 value, or a floor of 0.01 bar for an ideal sensor) for ``window_s`` while the section's
  valve meters (|i_n| beyond the metering edges' overlap all that time) or while the other workport
  of the same section moves by more than ``moving_pa``. A live sensor's noise moves it past its
  quantisation within a few samples; an ideal, noise-free reading of a boom at rest with the valve
  closed is constant and is not flagged.
- **frozen after it was alive**: a reading whose noise moved it past its step ``r`` times a second
  (a low-pass of its moves over ``live_tau_s``) that then stays within its step for
  max(``window_s``, ``missed_moves`` / r) - a live sensor misses that many expected moves in a row
  with a chance of about e^-missed_moves. It is how a sensor that freezes with the boom at rest is
  found (the noise is the only thing that moves then); a noise-free sensor never arms it. At a range
  limit only with the valve closed: a workport that cavitates while the valve meters reads its
  floor without noise, and so may one that is emptied to tank.
- **supply contradicts a workport**: with the valve open beyond its saturation into a workport W
  (spool fully open, ``window_s`` long), oil flows from the pump to W through the fully open edge,
  so p_P >= p_W - tol (no pump pushes oil into a higher pressure; a load-check valve holds it, and
  then the closed centre builds p_P up to the relief) and p_P <= p_W + dp_open + tol, where dp_open
  is the drop of the pump's whole flow across the fully open edge, rho/2 (Q_P / (c_d A_max))^2.

- **stuck at a range limit**: a jump of more than ``flicker_pa`` in one sample onto a range limit
  (a broken wire or a shorted transducer; at once; ``rest_jump_pa`` with the valve closed on a
  section whose workports are trapped chambers, where a chamber's pressure moves only with the
  piston and the other chamber with it); a reading at full scale (within a step of ``range_max``) for
  ``window_s`` (a 4-20 mA transducer with a broken wire reads over range; no workport of the suite's
  machines reaches its sensor's full scale, the reliefs lie far below it); a raise reading at the
  range's floor for ``window_s`` while the valve meters into the raise workport (the supply lifts
  the load through it, so it carries the load pressure; at rest a workport behind a counterbalance
  valve may well read zero, and the lower workport of a boom that the load pulls down reads near
  tank even while it is fed, so neither is a fault);
- **flicker**: ``flicker_count`` jumps of more than ``flicker_pa`` from one sample to the next within
  ``flicker_window_s``, alternating in sign (a loose connector between two values). The fastest
  hydraulic ringing of these machines (a few Hz at tens of bar) moves a reading by a few bar per
  2 ms sample: a 20 bar jump back and forth is no pressure;
- **the held load drifts**: with the valve closed (|i_n| inside the overlap) for ``hold_settle_s``,
  the load force the two workports hold, p_WR A_R - p_WL A_L low-passed over ``hold_tau_s``, must
  stay where it settled; a slow offset drift of one transducer against the other moves it (by more
  than ``drift_pa`` on the raise side's area: the pair is named, which one drifted cannot be told).
  Only for a standing machine's sections whose workports are the cylinder's chambers (no
  counterbalance valves, whose pilot chambers trap the workports' oil at rest; not a wheel loader,
  whose boom's load moves with the road); ``drift_pa`` 0 switches it off. A sample another check
  finds faulty starts the held load afresh: it settles again on healthy readings after the fault.
- **supply too low for damping**: below ``supply_min_pa``, half the supply's pressure with every
  section at rest (the load-sensing standby, or the constant flow's drop across the open centres):
  the pump is off or unloaded. The valve can then still let oil out of the raise chamber but not in,
  so a correction that swings about zero would rectify into a sinking boom.

All give a reason string (None when plausible); the caller falls back as for a stale sensor.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .machine import piston_areas

MIN_RESOLUTION_PA = 1e3     # 0.01 bar: what "unchanged" means for a sensor without quantisation
DRIFT_PA = 15e5             # the held load's tolerance: 50 sigma of the low-passed 0.3 bar noise, a few
                            # times the low-passed tail of a stop's ringing 2 s after the valve closed


@dataclass(kw_only=True)
class PlausibilityConfig:
    window_s: float = 0.25          # how long a reading may stay frozen under motion
    resolution_pa: float = 0.0      # the sensor's quantisation step; 0 = none (MIN_RESOLUTION_PA used)
    moving_pa: float = 5e5          # the other workport 'moves': it changed by more than this meanwhile
    overlap: float = 0.4            # |i_n| beyond this: the valve meters (the edges' overlap)
    saturation: float = 0.9         # |i_n| beyond this: the valve is fully open
    open_drop_pa: float = 10e5      # dp_open: the pump's flow across the fully open edge
    supply_tolerance_pa: float = 20e5
    supply_min_pa: float = 0.0      # Pa: below this the supply cannot feed a raising correction
    flicker_pa: float = 20e5        # a jump between two samples larger than this is no pressure
    flicker_count: int = 6
    flicker_window_s: float = 0.1
    drift_pa: float = 0.0           # Pa on the raise side: the held load may move this much; 0 = no check
    area_ratio: float = 1.0         # A_L / A_R: the load force in raise-side pressure, p_WR - ratio p_WL
    hold_settle_s: float = 2.0      # valve closed this long before the held load counts as settled
    hold_tau_s: float = 1.0         # its low-pass (the ringing after a stop dies out meanwhile)
    rest_jump_pa: float = 5e5       # a jump onto a range limit with the trapped chambers' valve closed
    live_rate: float = 20.0         # moves per second past its step that make a reading 'alive'
    live_tau_s: float = 2.0         # the low-pass of its moves per second
    missed_moves: float = 30.0      # expected moves a live reading may miss before it is frozen
    range_pa: tuple[float, float] = (-math.inf, math.inf)   # a reading at a range limit is clipped, not frozen

    def __post_init__(self) -> None:
        if not 0.0 < self.window_s <= 10.0:
            raise ValueError(f"window_s: {self.window_s!r}: must lie in (0, 10] s")
        if not 0.0 <= self.overlap < self.saturation <= 1.0:
            raise ValueError(f"overlap {self.overlap!r}, saturation {self.saturation!r}: need 0 <= overlap < saturation <= 1")

    @property
    def step_pa(self) -> float:
        return max(self.resolution_pa, MIN_RESOLUTION_PA)


class FrozenReading:
    """One pressure signal: how long it has stayed within its quantisation step, and how often it
    moved past it before (its moves per second, low-passed over ``tau_s``)."""

    def __init__(self, step_pa: float, tau_s: float = 2.0):
        self.step, self.tau = step_pa, tau_s
        self.anchor = math.nan      # the value it last moved to
        self.unchanged_s = 0.0
        self.rate = 0.0             # moves per second
        self.rate_at_anchor = 0.0   # ... when it last moved

    def update(self, value: float, dt: float) -> bool:
        """Returns True when the reading moved past its step (a new anchor)."""
        k = min(dt / self.tau, 1.0)
        if not abs(value - self.anchor) <= self.step:       # also true for the first (NaN) anchor
            if self.anchor == self.anchor:
                self.rate += (1.0 / dt - self.rate) * k
            self.anchor = value
            self.unchanged_s = 0.0
            self.rate_at_anchor = self.rate
            return True
        self.rate -= self.rate * k
        self.unchanged_s += dt
        return False

    def reset(self) -> None:
        self.anchor, self.unchanged_s, self.rate, self.rate_at_anchor = math.nan, 0.0, 0.0, 0.0


class Flicker:
    """One signal: the recent jumps beyond ``flicker_pa``, alternating in sign."""

    def __init__(self, cfg: PlausibilityConfig):
        self.cfg = cfg
        self.last = math.nan
        self.count, self.sign, self.since = 0, 0.0, 0.0

    def update(self, value: float, dt: float) -> bool:
        cfg = self.cfg
        jump = value - self.last
        self.last = value
        self.since += dt
        if self.since > cfg.flicker_window_s:
            self.count = 0
        if abs(jump) > cfg.flicker_pa:          # False for the first (NaN) sample
            sign = math.copysign(1.0, jump)
            self.count = self.count + 1 if sign != self.sign or self.count == 0 else 1
            self.sign, self.since = sign, 0.0
        return self.count >= cfg.flicker_count


class HeldLoad:
    """The load force the closed valve holds, p_WR - ratio p_WL, low-passed; where it settled."""

    def __init__(self, cfg: PlausibilityConfig):
        self.cfg = cfg
        self.reset()

    def reset(self) -> None:
        self.closed_s, self.filtered, self.settled = 0.0, math.nan, math.nan

    def update(self, p_raise: float, p_lower: float, closed: bool, dt: float) -> float:
        """The drift from where it settled, Pa (0 until it has)."""
        cfg = self.cfg
        if not closed:
            self.reset()
            return 0.0
        f = p_raise - cfg.area_ratio * p_lower
        self.filtered = f if self.filtered != self.filtered else self.filtered + (f - self.filtered) * dt / cfg.hold_tau_s
        self.closed_s += dt
        if self.closed_s < cfg.hold_settle_s:
            return 0.0
        if self.settled != self.settled:
            self.settled = self.filtered
        return self.filtered - self.settled


class SectionPlausibility:
    """The checks of one section's two workport readings and the supply (module docstring)."""

    def __init__(self, cfg: PlausibilityConfig, labels: tuple[str, str] = ("raise pressure", "lower pressure")):
        self.cfg = cfg
        self.labels = labels
        self.readings = (FrozenReading(cfg.step_pa, cfg.live_tau_s), FrozenReading(cfg.step_pa, cfg.live_tau_s))
        self.flicker = (Flicker(cfg), Flicker(cfg))
        self.held = HeldLoad(cfg)
        self.other_at_anchor = [math.nan, math.nan]   # the other workport when this one last moved
        self.metering_s = 0.0
        self.open_s = [0.0, 0.0]                      # fully open into raise / lower this long
        self.feed_s = [0.0, 0.0]                      # metering into raise / lower this long
        self.suspect: list[str | None] = [None, None]  # found frozen or stuck: the reason, until it moves
        self.held_drifted = False

    def step(self, p_raise: float, p_lower: float, current: float, dt: float,
             p_supply: float | None = None) -> str | None:
        """One sample (Pa, normalised valve current as sent); the reason it is implausible, or None."""
        why = self._check(p_raise, p_lower, current, dt, p_supply)
        if why is not None and not self.held_drifted:
            self.held.reset()       # a faulty sample is no load held: it settles again after the fault
        return why

    def _check(self, p_raise: float, p_lower: float, current: float, dt: float, p_supply: float | None) -> str | None:
        cfg = self.cfg
        self.held_drifted = False
        a = abs(current)
        self.metering_s = self.metering_s + dt if a > cfg.overlap else 0.0
        into = 0 if current > 0.0 else 1
        self.open_s[into] = self.open_s[into] + dt if a >= cfg.saturation else 0.0
        self.open_s[1 - into] = 0.0
        self.feed_s[into] = self.feed_s[into] + dt if a > cfg.overlap else 0.0
        self.feed_s[1 - into] = 0.0
        values = (p_raise, p_lower)
        for k in (0, 1):
            if self.flicker[k].update(values[k], dt):
                return (f"{self.labels[k]}: flickers ({self.flicker[k].count} jumps of more than "
                        f"{cfg.flicker_pa / 1e5:.0f} bar back and forth within {cfg.flicker_window_s * 1e3:.0f} ms)")
        if cfg.drift_pa > 0.0:
            drift = self.held.update(p_raise, p_lower, a <= cfg.overlap, dt)
            if abs(drift) > cfg.drift_pa:
                self.held_drifted = True
                return (f"{self.labels[0]} and {self.labels[1]} drift apart with the valve closed: the load they "
                        f"hold moved {drift / 1e5:+.1f} bar (raise side) since it settled")
        if p_supply is not None and p_supply < cfg.supply_min_pa:
            return (f"supply pressure {p_supply / 1e5:.1f} bar below the {cfg.supply_min_pa / 1e5:.1f} bar damping "
                    "needs (pump off or unloaded: a correction could only lower)")
        for k in (0, 1):
            last = self.readings[k].anchor
            if self.readings[k].update(values[k], dt):
                self.other_at_anchor[k] = values[1 - k]
                self.suspect[k] = None       # it moved: alive again
                limit = self._at_limit(values[k])
                trapped = cfg.drift_pa > 0.0 and a <= cfg.overlap
                if limit and abs(values[k] - last) > (cfg.rest_jump_pa if trapped else cfg.flicker_pa):
                    # a held pressure does not fall 20 bar onto the range floor in one sample: a
                    # broken wire, a shorted transducer (or a burst hose: a fault all the same)
                    self.suspect[k] = (f"{self.labels[k]}: jumped from {last / 1e5:.1f} bar to {limit} "
                                       f"({values[k] / 1e5:.1f} bar) in one sample (until it moves again)")
                    return self.suspect[k]
            elif self.suspect[k] is not None:
                return self.suspect[k]       # found frozen or stuck, and not moved since
        for k in (0, 1):
            why = self._stuck(k, a)
            if why:
                self.suspect[k] = why + " (until it moves again)"
                return why
        if p_supply is not None and self.open_s[into] >= cfg.window_s:
            p_w = values[into]
            if p_supply < p_w - cfg.supply_tolerance_pa:
                return (f"supply pressure {p_supply / 1e5:.1f} bar below the {self.labels[into]} it feeds "
                        f"({p_w / 1e5:.1f} bar) with the valve fully open")
            if p_supply > p_w + cfg.open_drop_pa + cfg.supply_tolerance_pa:
                return (f"supply pressure {p_supply / 1e5:.1f} bar above the {self.labels[into]} it feeds "
                        f"({p_w / 1e5:.1f} bar) by more than the fully open edge drops "
                        f"({cfg.open_drop_pa / 1e5:.1f} bar)")
        return None

    def _at_limit(self, value: float) -> str:
        """'full scale' or 'zero' for a reading within a step of a range limit, else ''."""
        cfg = self.cfg
        if value >= cfg.range_pa[1] - cfg.step_pa:
            return "full scale"
        return "zero" if value <= cfg.range_pa[0] + cfg.step_pa else ""

    def _stuck(self, k: int, a: float) -> str | None:
        """Why reading k is frozen or stuck at a range limit (None if it is not)."""
        cfg, r = self.cfg, self.readings[k]
        if r.unchanged_s < cfg.window_s:
            return None
        limit = self._at_limit(r.anchor)
        if (r.rate_at_anchor >= cfg.live_rate and r.unchanged_s >= cfg.missed_moves / r.rate_at_anchor
                and (not limit or a <= cfg.overlap)):
            return (f"{self.labels[k]}: frozen at {r.anchor / 1e5:.2f} bar for {r.unchanged_s:.2f} s "
                    f"(its noise moved it {r.rate_at_anchor:.0f} times a second before)")
        if limit == "full scale":
            return f"{self.labels[k]}: stuck at full scale ({r.anchor / 1e5:.1f} bar) for {r.unchanged_s:.2f} s"
        if limit == "zero":
            if k == 0 and self.feed_s[0] >= cfg.window_s:
                return (f"{self.labels[k]}: stuck at zero ({r.anchor / 1e5:.2f} bar) for {r.unchanged_s:.2f} s "
                        f"while the valve meters into it (|i_n| {a:.2f})")
            return None
        if self.metering_s >= cfg.window_s:
            return (f"{self.labels[k]}: frozen at {r.anchor / 1e5:.2f} bar for {r.unchanged_s:.2f} s "
                    f"while the valve meters (|i_n| {a:.2f})")
        moved = abs(self.readings[1 - k].anchor - self.other_at_anchor[k])
        if moved > cfg.moving_pa:
            return (f"{self.labels[k]}: frozen at {r.anchor / 1e5:.2f} bar for {r.unchanged_s:.2f} s "
                    f"while the {self.labels[1 - k]} moved {moved / 1e5:.1f} bar")
        return None

    def reset(self) -> None:
        self.suspect = [None, None]
        for r in self.readings:
            r.reset()
        self.flicker = (Flicker(self.cfg), Flicker(self.cfg))
        self.held.reset()
        self.metering_s = 0.0
        self.open_s = [0.0, 0.0]
        self.feed_s = [0.0, 0.0]


def config_for(machine, section_index: int, **overrides) -> PlausibilityConfig:
    """The checks' settings from a machine description: the pressure sensors' quantisation, the
    section's metering overlap and saturation (the later of its supply and tank edges), and dp_open
    from the supply flow and the fully open supply edge (c_d, rho of the fluid)."""
    s = machine.sections[section_index]
    v = s.valve
    edges = [v.supply_to_workport, v.workport_to_tank]
    overlap = max(e.start for e in edges)
    saturation = max(e.end for e in edges)
    f = machine.fluid
    flow = getattr(getattr(machine, "supply", None), "flow", None)
    a_max = v.supply_to_workport.max_area
    drop = 0.5 * f.density * (flow / (f.discharge_coefficient * a_max)) ** 2 if flow and a_max > 0 else 10e5
    pr = machine.sensors.pressure
    kw = dict(resolution_pa=pr.resolution, overlap=overlap, saturation=saturation, open_drop_pa=drop,
              range_pa=(pr.range_min, pr.range_max), supply_min_pa=0.5 * idle_supply_pressure(machine))
    cyl = getattr(s, "cylinder", None)
    if cyl is not None and getattr(s, "counterbalance", None) is None and getattr(machine, "kind", "") != "wheel_loader":
        # the workports are the chambers: the load they hold is p_WR - (A_L / A_R) p_WL
        a_bore, a_rod = piston_areas(cyl)
        kw.update(drift_pa=DRIFT_PA, area_ratio=a_rod / a_bore)
    kw.update(overrides)
    return PlausibilityConfig(**kw)


def idle_supply_pressure(machine) -> float:
    """The supply pressure with every section at rest, Pa: a load-sensing pump's standby pressure;
    on a constant flow Q_P the drop across the sections' fully open centres in parallel,
    rho/2 (Q_P / (c_d sum A_PT,max))^2 (seed 6.1, the orifice law 3.16); 0 for a machine without
    a described supply (nothing to check)."""
    supply = getattr(machine, "supply", None)
    if supply is None:
        return 0.0
    if supply.kind == "load_sensing":
        return supply.standby_pressure
    centres = [s.valve.open_centre.max_area for s in machine.sections if getattr(s.valve, "open_centre", None)]
    if not centres or not supply.flow:
        return 0.0
    f = machine.fluid
    return 0.5 * f.density * (supply.flow / (f.discharge_coefficient * sum(centres))) ** 2
