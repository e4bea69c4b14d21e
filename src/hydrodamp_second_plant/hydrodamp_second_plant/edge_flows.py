"""The flow through each of the second plant's metering edges: the truth a valve test is scored against."""
from __future__ import annotations

from .open_centre_boom import P_PORT_A, P_PORT_B, P_PUMP, SPOOL, OpenCentreBoom, edge_area, orifice


def edge_flows(boom: OpenCentreBoom) -> dict[str, float]:
    """The flow (m^3/s) through each metering edge now, positive in the edge's own direction (``P->A``,
    ``B->T`` raising; ``P->B``, ``A->T`` lowering); a load check's passage counts only while the pump
    exceeds the port's pressure, as the plant's flows do."""
    y, p = boom.y, boom.kernel
    x, pp, pa, pb, pt = y[SPOOL], y[P_PUMP], y[P_PORT_A], y[P_PORT_B], p.tank_pressure

    def q(edge: str, xe: float, dp: float) -> float:
        area = edge_area(xe, *(getattr(p, f"{edge}_{f}") for f in ("start", "end", "area", "notch", "notch_width")))
        return orifice(p.cd, area, dp, p.density, p.laminar_dp) if dp > 0.0 else 0.0
    return {"P->A": q("pa", x, pp - pa), "B->T": q("bt", x, pb - pt),
            "P->B": q("pb", -x, pp - pb), "A->T": q("at", -x, pa - pt)}


# "oil starts to pass" is a band, not a point: from a trickle (0.05 l/min, above the closed spool's
# leakage) to 0.5 % of the pump's 60 l/min
Q_TRICKLE, Q_FLOWING = 0.05 / 6e4, 0.3 / 6e4
# the edges of each direction of the current (+1 raises, -1 lowers)
DIRECTION_EDGES = {1: ("P->A", "B->T"), -1: ("P->B", "A->T")}


class EdgeLog:
    """A probe to step beside a valve test on the plant: each step's time, current and edge flows,
    from which :meth:`onset_bands` gives the truth a threshold is scored against."""

    def __init__(self, boom: OpenCentreBoom):
        self.boom = boom
        self.rows: list[tuple[float, float, dict[str, float]]] = []

    def __call__(self, t: float, current: float) -> None:
        self.rows.append((t, current, edge_flows(self.boom)))

    def onset_bands(self, t0: float, t1: float, direction: int) -> dict[str, tuple[float, float]]:
        """For each edge of the direction that passed oil between t0 and t1: the band of |current|
        over which its flow rose from ``Q_TRICKLE`` to ``Q_FLOWING`` (its lower end twice if it never
        reached flowing)."""
        return onset_bands([(i, flows) for t, i, flows in self.rows if t0 < t <= t1], direction)


def onset_bands(samples, direction: int) -> dict[str, tuple[float, float]]:
    """For each edge of the direction that passed oil over ``samples`` ((current, edge flows) in
    time order): the band of |current| over which its flow rose from ``Q_TRICKLE`` to
    ``Q_FLOWING`` (its lower end twice if it never reached flowing)."""
    band: dict[str, list] = {}
    for i, flows in samples:
        for e in DIRECTION_EDGES[direction]:
            if e not in band and flows[e] > Q_TRICKLE:
                band[e] = [abs(i), None]
            if e in band and band[e][1] is None and flows[e] > Q_FLOWING:
                band[e][1] = abs(i)
    return {e: (lo, hi if hi is not None else lo) for e, (lo, hi) in band.items()}


def off_band(current: float, band: tuple[float, float]) -> float:
    """How far |current| lies outside the band (0 inside it)."""
    c = abs(current)
    return max(band[0] - c, c - band[1], 0.0)
