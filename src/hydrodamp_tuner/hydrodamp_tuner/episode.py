"""Episodes: what one tuning iteration runs (seed Table 3, step 2), and the target output it yields.

An episode is a scheduling point (load M_L, the tuned section's starting angle, the direction of its
lever) with an input (the operator's lever profile C_n(t)), a duration and a cost on a target
output. Its input comes from ``config/cycles.yaml`` (a named profile), from the plan file itself, or
from a recorded bag: the operator commands recorded on ``/hydrodamp/operator/joy`` are replayed as
the episode's lever profile (:func:`profile_from_bag`), with the angles and load of the recording.

Target outputs (``TARGETS``), each an array over the episode's samples:

| name | signal | unit |
|---|---|---|
| ``angle`` | the tuned section's joint angle (simulator truth or the machine's angle sensor); ``psi`` is an alias kept for older plans (the crane's outer boom's angle is psi) | deg |
| ``accelerometer`` | the first accelerometer's second reading (across the boom on the crane) | m/s^2 |
| ``accelerometer.<name>`` | the named accelerometer's second reading (vertical on the wheel loader: ``accelerometer.cab``, ``accelerometer.bucket``, seed 9.3) | m/s^2 |
| ``p_raise``, ``p_lower`` | the tuned section's workport pressures (the sensors) | bar |
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from hydrodamp_bags.reader import read_messages
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_common.topics import ESTIMATOR_LOAD, JOINT_STATES, OPERATOR_JOY, SIM_JOINT_STATES

from .costs import TARGET_ALIASES, CostSpec

TARGETS = ("angle", "accelerometer", "p_raise", "p_lower")
# the schedule's moving tables, then its tables for the lever at rest after a raise / a lowering
# (the stop: the episode's cost window starts where the lever returns to zero)
DIRECTIONS = ("raise", "lower", "rest_after_raise", "rest_after_lower")
MOVING = ("raise", "lower")


def canonical_target(name: str) -> str:
    """A target's name, an alias (``psi``) resolved."""
    return TARGET_ALIASES.get(name, name)


def is_target(name: str) -> bool:
    return canonical_target(name) in TARGETS or name.startswith("accelerometer.")


@dataclass(frozen=True)
class Episode:
    name: str
    section: str                 # the tuned section
    direction: str               # raise | lower: which table of the schedule the point belongs to
    load: float                  # kg
    angle_deg: float             # the schedule's angle_deg coordinate of this point (the start: profile)
    profile: OperatorProfile     # lever input, duration, initial angles of all sections (rad)
    cost: CostSpec
    current: float = 1.0         # |C_n| of the motion: the schedule's current coordinate

    def __post_init__(self) -> None:
        if self.direction not in DIRECTIONS:
            raise ValueError(f"episode {self.name}: direction {self.direction!r} must be one of {', '.join(DIRECTIONS)}")
        for t in self.cost.targets():
            if not is_target(t):
                raise ValueError(f"episode {self.name}: cost target {t!r} must be one of {', '.join(TARGETS)}"
                                 " or accelerometer.<name>")

    @property
    def at_rest(self) -> bool:
        """A stop episode: its point is the lever at rest after a motion."""
        return self.direction not in MOVING

    @property
    def lever(self) -> float:
        """The largest |lever| the tuned section's profile plays: where the valve meters during the
        episode (0 for a ride with the lever held at zero, whatever ``current`` defaults to)."""
        bp = self.profile.commands.get(self.section)
        return 0.0 if bp is None or len(bp) == 0 else float(np.max(np.abs(np.asarray(bp)[:, 1])))

    @property
    def t_step(self) -> float:
        """The first time the tuned section's lever leaves zero (t1 of Eq. 6.41 by default)."""
        bp = self.profile.commands.get(self.section)
        if bp is None:
            return 0.0
        moving = np.nonzero(bp[:, 1] != 0.0)[0]
        return float(bp[moving[0], 0]) if len(moving) else 0.0

    @property
    def t_release(self) -> float:
        """The first time the tuned section's lever returns to zero after it moved (the stop)."""
        bp = self.profile.commands.get(self.section)
        if bp is None:
            return 0.0
        t0 = self.t_step
        back = np.nonzero((bp[:, 0] > t0) & (bp[:, 1] == 0.0))[0]
        return float(bp[back[0], 0]) if len(back) else self.profile.duration

    @property
    def t_window(self) -> float:
        """Where the cost window starts by default: the lever step, or for a stop the release."""
        return self.t_release if self.at_rest else self.t_step


def with_start(profile: OperatorProfile, section: str, angle_deg: float, load: float) -> OperatorProfile:
    """The profile started with ``section`` at ``angle_deg`` and carrying ``load``."""
    init = dict(profile.initial_angles)
    init[section] = math.radians(angle_deg)
    return replace(profile, initial_angles=init, load=load)


def scale_lever(profile: OperatorProfile, section: str, current: float) -> OperatorProfile:
    """The profile with ``section``'s lever scaled by ``current`` (a profile written for +-100 %)."""
    cmds = dict(profile.commands)
    bp = cmds[section].copy()
    bp[:, 1] *= current
    cmds[section] = bp
    return replace(profile, commands=cmds)


def signals(run, k: int) -> dict[str, np.ndarray]:
    """The target outputs of section k from an episode's run (``closed_loop.LoopRun``: SI in,
    TARGETS units out)."""
    out = {"angle": np.degrees(run.angles[:, k]), "p_raise": run.p_wr[:, k] / 1e5, "p_lower": run.p_wl[:, k] / 1e5}
    acc = run.accelerometers
    if acc is not None and acc.ndim == 3 and acc.shape[1]:
        out["accelerometer"] = acc[:, 0, 1]
        for i, name in enumerate(getattr(run, "accelerometer_names", ())):
            out[f"accelerometer.{name}"] = acc[:, i, 1]
    return out


def profile_from_bag(bag: str | Path, sections: list[str], angle_names: list[str], name: str | None = None,
                     joy_topic: str = OPERATOR_JOY.pattern) -> OperatorProfile:
    """The operator's lever commands of a recorded bag as a step-and-hold profile.

    Every Joy message is a breakpoint (``axes[k]`` = lever of section k, docs/topics.md); time
    runs from the first message. The initial angles are the first ``/hydrodamp/sim/joint_states``
    (simulator) or ``/hydrodamp/joint_states`` (machine angle sensors) sample, the load the last
    ``/hydrodamp/estimator/load_mass`` if recorded. ``angle_names``: the sections' joint names
    (the machine description's ``joint.angle_name``).

    Raises:
        ConfigError: the bag cannot be read, or holds no lever to replay."""
    bag = Path(bag)
    joy, first_angles, load = [], None, None
    want = {joy_topic, SIM_JOINT_STATES.pattern, JOINT_STATES.pattern, ESTIMATOR_LOAD.pattern}
    for topic, t_ns, m in read_messages(bag, want):
        if topic == joy_topic:
            ax = list(m.axes)[:len(sections)]
            joy.append([t_ns * 1e-9] + ax + [0.0] * (len(sections) - len(ax)))
        elif topic.endswith("joint_states") and first_angles is None:
            names = list(m.name)
            first_angles = {s: m.position[names.index(a)] for s, a in zip(sections, angle_names)
                            if a in names}
        elif topic == ESTIMATOR_LOAD.pattern:
            load = float(m.data)
    if not joy:
        raise ConfigError("bag", str(bag), f"has no {joy_topic} messages, nothing to replay")
    arr = np.array(joy)
    arr[:, 0] -= arr[0, 0]
    keep = np.concatenate([[True], np.any(np.diff(arr[:, 1:], axis=0) != 0.0, axis=1)])   # changes only
    arr = arr[keep]
    commands = {s: np.column_stack([arr[:, 0], np.clip(arr[:, 1 + k], -1.0, 1.0)]) for k, s in enumerate(sections)}
    duration = float(np.array(joy)[-1, 0] - joy[0][0]) + 0.5
    return OperatorProfile(name or bag.name, duration, commands, load, first_angles or {},
                           description=f"operator commands replayed from {bag}")
