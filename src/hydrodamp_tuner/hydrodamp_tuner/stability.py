"""Small-signal stability of a tuned point: the poles of plant and controller, open against closed loop.

Seed 6.3 linearised the crane at a scheduling point and compared the poles with and without the
controller. Here, per point:

1. Operating point: the simulator (no sensor noise or quantisation) starts at the point's angle and
   load and runs ``settle_s`` at a steady lever ``lever`` (signed by the point's direction), open
   loop: a steady motion. The default lever, 0.7, is where the valve meters (at the full lever the
   saturated valve makes every gain invisible to a linear analysis; the schedule has no current axis,
   so the point's gains also act at part lever, which is what this check is for).
2. Plant: the one-sample map x_{k+1} = F(x_k, u_k) (RK4 over one control period dt, valve current
   held) is linearised by central differences about that state: A = dF/dx, B = dF/du of the tuned
   section; the feedback y = C x is the pressure sensors' lagged states (p_WR - p_WL in MPa). The
   supply-energy integrator does not act on anything and is left out. The boom angle itself is a
   slow state (the motion goes on); its eigenvalue sits at about 1.
3. Controller: the compensator's own recursion (high-pass, derivative with roll-off, integrator:
   states y_prev, hp_prev, e_prev, der_prev, integral) written as x_c' = A_c x_c + B_c y,
   u = C_c x_c + D_c y, with the soft dead band taken as passing (an oscillation beyond it) and
   ``delay_samples`` unit delays on u, as the tuner ran it.
4. Closed loop: [[A + B D_c C, B C_c], [B_c C, A_c]]; discrete poles z -> s = ln(z) / dt, natural
   frequency |s| / 2 pi and damping ratio -Re(s) / |s|.

A point is **flagged** when the closed loop has a pole outside the unit circle by more than
``INTEGRATOR_TOL`` (|z| <= 1 + 1e-4 tolerates the slow position mode and the integrator, whose poles
sit at z = 1 up to round-off; and never less than the open loop's own largest |z|: the open-loop
motion itself linearises to a mode at 1 + 3e-4 at some points), or when its least damped oscillatory mode in [0.3, 30] Hz is less
damped than the open loop's by more than ``DAMPING_TOL``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hydrodamp_common.machine import Machine
from hydrodamp_controller.compensator import H10Compensator
from hydrodamp_plant import boom_model as bm
from hydrodamp_plant.simulator import Simulator

INTEGRATOR_TOL = 1e-4          # |z| - 1 allowed (slow position mode, integrator)
DAMPING_TOL = 0.005            # closed loop may be this much less damped than open loop
BAND_HZ = (0.3, 30.0)          # modes considered oscillatory and relevant


@dataclass
class Modes:
    z: np.ndarray                 # discrete poles
    s: np.ndarray                 # their continuous equivalents ln(z) / dt, 1/s
    wn_hz: np.ndarray
    zeta: np.ndarray

    @classmethod
    def of(cls, a: np.ndarray, dt: float) -> "Modes":
        z = np.linalg.eigvals(a)
        with np.errstate(divide="ignore", invalid="ignore"):   # z = 0 (pure delays): s = -inf
            s = np.log(z.astype(complex)) / dt
            wn = np.abs(s)
            zeta = np.where(wn > 0, -s.real / np.where(wn > 0, wn, 1.0), 1.0)
        return cls(z, s, wn / (2 * math.pi), zeta)

    def dominant(self) -> tuple[float, float]:
        """(natural frequency Hz, damping ratio) of the least damped oscillatory mode in BAND_HZ."""
        osc = (self.wn_hz >= BAND_HZ[0]) & (self.wn_hz <= BAND_HZ[1]) & (np.abs(np.angle(self.z)) > 1e-9)
        if not osc.any():
            return math.nan, math.nan
        i = np.argmin(np.where(osc, self.zeta, np.inf))
        return float(self.wn_hz[i]), float(self.zeta[i])

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.z)))


@dataclass
class StabilityResult:
    lever: float
    open_loop: Modes
    closed_loop: Modes

    @property
    def stable(self) -> bool:
        """No pole further out than the open loop's own slowest (the position mode, ~1) or 1 + tol."""
        return self.closed_loop.max_abs <= max(1.0, self.open_loop.max_abs) + INTEGRATOR_TOL

    @property
    def damped_as_open_loop(self) -> bool:
        _, z_ol = self.open_loop.dominant()
        _, z_cl = self.closed_loop.dominant()
        if math.isnan(z_cl) or math.isnan(z_ol):
            return True
        return z_cl >= z_ol - DAMPING_TOL

    @property
    def flagged(self) -> bool:
        return not (self.stable and self.damped_as_open_loop)

    def record(self) -> dict:
        f_ol, z_ol = self.open_loop.dominant()
        f_cl, z_cl = self.closed_loop.dominant()
        return {"lever": self.lever, "stable": self.stable, "flagged": self.flagged,
                "max_abs_z": round(self.closed_loop.max_abs, 6),
                "open_loop": {"f_hz": round(f_ol, 3), "zeta": round(z_ol, 4)},
                "closed_loop": {"f_hz": round(f_cl, 3), "zeta": round(z_cl, 4)}}


def operating_point(machine: Machine, section: str, load: float, angles: dict[str, float], lever: float,
                    settle_s: float = 0.4, dt: float = 0.002) -> tuple[np.ndarray, np.ndarray, Simulator]:
    """State and valve currents of a steady open-loop motion at ``lever`` on ``section``."""
    sim = Simulator(machine.with_load(load), seed=None, noise=False, initial_angles=angles)
    u = np.zeros(len(machine.section_names))
    u[machine.section_names.index(section)] = lever
    for _ in range(int(round(settle_s / dt))):
        sim.step(u, dt)
    return sim.state.copy(), u, sim


def plant_linearisation(sim: Simulator, x0: np.ndarray, u0: np.ndarray, k: int, dt: float = 0.002):
    """A, B, C of the one-sample map about (x0, u0) for section k; the energy state is removed."""
    steps = max(1, int(round(dt / sim.dt)))
    g, sp = sim.params, sim.section_params

    def f(x, u):
        y = x.copy()
        bm.advance(y, u, g, sp, dt / steps, steps)
        return y

    n = len(x0)
    keep = [i for i in range(n) if i != sim.n * bm.NS + bm.G_ENERGY]
    A = np.zeros((n, n))
    for i in range(n):
        h = 1e-6 * max(1.0, abs(x0[i]))
        if 0.0 < abs(x0[i]) < 1e-3:       # small states (openings, strokes rates): relative step
            h = 1e-6
        xp, xm = x0.copy(), x0.copy()
        xp[i] += h
        xm[i] -= h
        A[:, i] = (f(xp, u0) - f(xm, u0)) / (2 * h)
    du = 1e-5
    up, um = u0.copy(), u0.copy()
    up[k] += du
    um[k] -= du
    B = (f(x0, up) - f(x0, um)) / (2 * du)
    C = np.zeros(n)
    C[k * bm.NS + bm.S_WR] = 1e-6          # p_WR - p_WL in MPa: the pressure feedback's unit
    C[k * bm.NS + bm.S_WL] = -1e-6
    return A[np.ix_(keep, keep)], B[keep], C[keep]


def compensator_state_space(dt: float, hp_cutoff_hz: float, gains, delay_samples: int = 0,
                            lp_cutoff_hz: float | None = None):
    """The H10 recursion of ``compensator`` (dead band passing) and the delay, as (A_c, B_c, C_c, D_c),
    behind the feedback's low-pass if there is one (a valve overlap's jump and the lowering balance are
    not linear: not in it)."""
    if lp_cutoff_hz is not None:
        return _series(_lowpass_state_space(dt, hp_cutoff_hz, lp_cutoff_hz),
                       compensator_state_space(dt, hp_cutoff_hz, gains, delay_samples))
    comp = H10Compensator(dt, hp_cutoff_hz, deadband=0.0)
    b0, b1, a1 = comp.hp
    c0, c1, c2 = comp.der
    p, i_gain, d = (float(v) for v in gains)
    # states: y_prev, hp_prev, e_prev, der_prev, integral, its high-pass
    E, eD = np.array([b1, -a1, 0.0, 0.0, 0.0, 0.0]), b0                 # e = y_u = E x + eD y
    DE, dD = c0 * E + np.array([0.0, 0.0, c1, -c2, 0.0, 0.0]), c0 * b0   # de
    IN, iD = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0]) + i_gain * dt * E, i_gain * dt * eD   # integral'
    IU = b0 * IN + np.array([0.0, 0.0, 0.0, 0.0, b1, -a1]), b0 * iD    # its high-pass
    Ac = np.vstack([np.zeros(6), E, E, DE, IN, IU[0]])
    Bc = np.array([1.0, eD, eD, dD, iD, IU[1]])
    Cc = p * E + IU[0] + d * DE
    Dc = p * eD + IU[1] + d * dD
    if delay_samples:                       # u passes a chain of unit delays
        m = delay_samples
        k = len(Bc)
        n = k + m
        A2 = np.zeros((n, n))
        A2[:k, :k] = Ac
        A2[k, :k] = Cc
        for j in range(1, m):
            A2[k + j, k + j - 1] = 1.0
        B2 = np.concatenate([Bc, [Dc], np.zeros(m - 1)])
        C2 = np.zeros(n)
        C2[-1] = 1.0
        return A2, B2, C2, 0.0
    return Ac, Bc, Cc, Dc


def _lowpass_state_space(dt: float, hp_cutoff_hz: float, lp_cutoff_hz: float):
    """The compensator's low-pass biquad (transposed direct form II, its states) as (A, B, C, D)."""
    b0, b1, b2, a1, a2 = H10Compensator(dt, hp_cutoff_hz, lowpass_hz=lp_cutoff_hz).lowpass
    # y = b0 u + s1;  s1' = b1 u - a1 y + s2;  s2' = b2 u - a2 y
    A = np.array([[-a1, 1.0], [-a2, 0.0]])
    B = np.array([b1 - a1 * b0, b2 - a2 * b0])
    return A, B, np.array([1.0, 0.0]), b0


def _series(first, second):
    """State-space of ``second`` driven by ``first``'s output (SISO, discrete)."""
    A1, B1, C1, D1 = first
    A2, B2, C2, D2 = second
    n1, n2 = len(B1), len(B2)
    A = np.block([[A1, np.zeros((n1, n2))], [np.outer(B2, C1), A2]])
    B = np.concatenate([B1, B2 * D1])
    C = np.concatenate([D2 * C1, C2])
    return A, B, C, D2 * D1


def closed_loop_matrix(A, B, C, comp) -> np.ndarray:
    Ac, Bc, Cc, Dc = comp
    top = np.hstack([A + Dc * np.outer(B, C), np.outer(B, Cc)])
    bottom = np.hstack([np.outer(Bc, C), Ac])
    return np.vstack([top, bottom])


def linearise(machine: Machine, section: str, load: float, angles: dict[str, float], direction: str,
              lever: float, dt: float = 0.002):
    """A, B, C of the plant about a steady motion at ``lever`` in ``direction`` (steps 1 and 2)."""
    signed = lever if direction == "raise" else -lever
    x0, u0, sim = operating_point(machine, section, load, angles, signed, dt=dt)
    return signed, plant_linearisation(sim, x0, u0, machine.section_names.index(section), dt)


def check_point(machine: Machine, section: str, load: float, angles: dict[str, float], direction: str,
                gains, hp_cutoff_hz: float, feedback: str = "pressure", delay_samples: int = 0,
                lever: float = 0.7, dt: float = 0.002, lp_cutoff_hz: float | None = None) -> StabilityResult:
    """Open- and closed-loop modes of one point (pressure feedback)."""
    if feedback != "pressure":
        raise ValueError(f"the stability check models pressure feedback only, not {feedback!r}")
    signed, (A, B, C) = linearise(machine, section, load, angles, direction, lever, dt)
    comp = compensator_state_space(dt, hp_cutoff_hz, gains, delay_samples, lp_cutoff_hz)
    zero = compensator_state_space(dt, hp_cutoff_hz, (0.0, 0.0, 0.0), delay_samples, lp_cutoff_hz)
    ol = Modes.of(closed_loop_matrix(A, B, C, zero), dt)
    cl = Modes.of(closed_loop_matrix(A, B, C, comp), dt)
    return StabilityResult(signed, ol, cl)


def root_locus(machine: Machine, section: str, load: float, angles: dict[str, float], direction: str,
               gains, hp_cutoff_hz: float, delay_samples: int = 0, lever: float = 0.7, dt: float = 0.002,
               scales=np.linspace(0.0, 2.0, 21), lp_cutoff_hz: float | None = None) -> list[tuple[float, Modes]]:
    """Closed-loop modes as the point's gains are scaled from 0 (open loop) to twice the tuned."""
    _, (A, B, C) = linearise(machine, section, load, angles, direction, lever, dt)
    g = np.asarray(gains, float)
    return [(float(s), Modes.of(closed_loop_matrix(A, B, C, compensator_state_space(dt, hp_cutoff_hz, s * g, delay_samples,
                                                                                     lp_cutoff_hz)), dt))
            for s in scales]


def plot_root_locus(path, locus: list[tuple[float, Modes]], title: str) -> None:
    """Dominant poles in the s-plane (Hz) as the gains scale; open loop (x), tuned (o)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5.5))
    cmap = plt.get_cmap("viridis")
    for s, m in locus:
        with np.errstate(invalid="ignore"):            # the delays' poles at s = -inf
            sp = m.s / (2 * math.pi)
        keep = (m.wn_hz >= BAND_HZ[0]) & (m.wn_hz <= BAND_HZ[1]) & (sp.imag >= 0)
        mk = "x" if s == 0.0 else ("o" if abs(s - 1.0) < 1e-9 else ".")
        ax.scatter(sp.real[keep], sp.imag[keep], color=cmap(s / 2.0), marker=mk, s=40 if mk != "." else 12)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("Re(s) / 2 pi, 1/s")
    ax.set_ylabel("Im(s) / 2 pi, Hz")
    ax.set_title(title + "\n(x open loop, o tuned gains, dots: gains x 0.1 .. x 2, colour by scale)", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)

