"""What ``hydrodamp inspect`` shows, without ROS: per-topic rate and age, per-section values, diagnostics.

The node (:mod:`hydrodamp_bringup.inspect`) feeds receive times and decoded messages in; :func:`render`
turns a :class:`View` into the text of one screen. Kept apart so the layout is tested without DDS.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

RATE_WINDOW_S = 2.0          # the rate is counted over the last this long
LEVELS = {0: "OK", 1: "WARN", 2: "ERROR", 3: "STALE"}


@dataclass
class TopicStats:
    type_name: str
    arrivals: deque = field(default_factory=lambda: deque(maxlen=5000))   # monotonic receive times, s
    count: int = 0

    def arrived(self, now: float) -> None:
        self.arrivals.append(now)
        self.count += 1

    def rate_hz(self, now: float) -> float:
        recent = [t for t in self.arrivals if now - t <= RATE_WINDOW_S]
        if len(recent) < 2:
            return 0.0
        # over the window, not just between the first and the last: a topic that stopped shows it
        return (len(recent) - 1) / max(now - recent[0], recent[-1] - recent[0], 1e-9)

    def age_s(self, now: float) -> float:
        return now - self.arrivals[-1] if self.arrivals else math.inf


@dataclass
class SectionValues:
    p_raise: float = math.nan      # Pa
    p_lower: float = math.nan
    lever: float = math.nan
    command: float = math.nan
    mode: str = ""
    reason: str = ""
    table: str = ""
    gains: str = ""


@dataclass
class View:
    machine: str
    sections: list[str]
    topics: dict[str, TopicStats] = field(default_factory=dict)
    values: dict[str, SectionValues] = field(default_factory=dict)
    load_kg: float = math.nan
    diagnostics: dict[str, tuple[int, str]] = field(default_factory=dict)   # name -> (level, message)

    def __post_init__(self) -> None:
        for s in self.sections:
            self.values.setdefault(s, SectionValues())

    # -- what the node hands in --------------------------------------------------------------
    def on_pressure(self, section: str, side: str, value: float) -> None:
        if section in self.values:
            setattr(self.values[section], "p_raise" if side == "raise" else "p_lower", value)

    def on_joy(self, axes) -> None:
        for k, s in enumerate(self.sections):
            if k < len(axes):
                self.values[s].lever = float(axes[k])

    def on_command(self, data) -> None:
        for k, s in enumerate(self.sections):
            if k < len(data):
                self.values[s].command = float(data[k])

    def on_diagnostic(self, name: str, level: int, message: str, values: dict[str, str]) -> None:
        self.diagnostics[name] = (level, message)
        prefix = "hydrodamp_controller: "
        if name.startswith(prefix) and name[len(prefix):] in self.values:
            v = self.values[name[len(prefix):]]
            v.mode, v.reason, v.table = values.get("mode", ""), message, values.get("table", "")
            v.gains = "/".join(values.get(g, "?") for g in ("P", "I", "D"))


def _f(v: float, fmt: str) -> str:
    return "-" if v != v else format(v, fmt)


def render(view: View, now: float) -> str:
    """One screen of text (no terminal control codes)."""
    lines = [f"hydrodamp inspect: {view.machine} ({', '.join(view.sections)})", ""]
    lines.append(f"{'topic':46s} {'type':34s} {'rate Hz':>8s} {'age s':>7s} {'count':>8s}")
    for name in sorted(view.topics):
        st = view.topics[name]
        age = st.age_s(now)
        lines.append(f"{name:46s} {st.type_name:34s} {st.rate_hz(now):8.1f} "
                     f"{('-' if math.isinf(age) else f'{age:7.2f}'):>7s} {st.count:8d}")
    if not view.topics:
        lines.append("(no hydrodamp topic seen yet: is the suite running, on this ROS_DOMAIN_ID?)")
    lines += ["", f"{'section':14s} {'p_WR bar':>9s} {'p_WL bar':>9s} {'lever':>7s} {'command':>8s} {'correction':>10s} "
              f"{'mode':10s} {'table':17s} {'P/I/D':24s} reason"]
    for s in view.sections:
        v = view.values[s]
        corr = v.command - v.lever if v.command == v.command and v.lever == v.lever else math.nan
        lines.append(f"{s:14s} {_f(v.p_raise / 1e5, '9.2f'):>9s} {_f(v.p_lower / 1e5, '9.2f'):>9s} "
                     f"{_f(v.lever, '7.3f'):>7s} {_f(v.command, '8.4f'):>8s} {_f(corr, '10.4f'):>10s} "
                     f"{v.mode or '-':10s} {v.table or '-':17s} {v.gains or '-':24s} {v.reason}")
    lines += ["", f"load estimate: {_f(view.load_kg, '.0f')} kg", "", "diagnostics:"]
    for name in sorted(view.diagnostics):
        level, msg = view.diagnostics[name]
        lines.append(f"  {LEVELS.get(level, str(level)):5s} {name}: {msg}")
    if not view.diagnostics:
        lines.append("  (none yet: nodes publish /diagnostics once a second)")
    return "\n".join(lines)
