"""CAN frames <-> topic values, by the mapping and the DBC (cantools does the bit-level work).

Decoding checks what a real bus delivers: unknown IDs, a wrong data length, and the J1939 reserved
ranges of a signal of 8 bits or more (the top 1/256 of the raw range "not available", the 1/256
below it "error indicator"), and values outside the DBC's [min, max]. Each is counted by kind and
never passed on as data. Encoding turns a normalised valve current i_n into the raise or the lower
coil's current (seed 4.1: one of i_R, i_L is zero), with the driver's range and dead band.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .can_mapping import Mapping

FAULTS = ("unknown_id", "wrong_dlc", "not_available", "error_indicator", "out_of_range", "error_frames")


@dataclass
class _SignalSlot:
    sensor: int
    name: str
    length: int
    minimum: float | None
    maximum: float | None
    scale: float
    offset: float


class FrameDecoder:
    def __init__(self, mapping: Mapping):
        self.mapping = mapping
        n = len(mapping.sensors)
        self.values = [math.nan] * n      # SI, last good value per sensor field
        self.stamps = [-math.inf] * n     # receive time of that value, s
        self.counts = {k: 0 for k in ("frames", "decoded", "unmapped") + FAULTS}
        self.last_fault = ""
        self._slots: dict[int, tuple] = {}
        for fid, idx in mapping.by_frame.items():
            msg = mapping.db.get_message_by_frame_id(fid)
            slots = []
            for i in idx:
                s = mapping.sensors[i]
                sig = msg.get_signal_by_name(s.signal)
                slots.append(_SignalSlot(i, sig.name, sig.length, sig.minimum, sig.maximum,
                                         float(sig.scale), float(sig.offset)))
            self._slots[fid] = (msg, slots)
        self._known = {m.frame_id for m in mapping.db.messages}

    def _fault(self, kind: str, text: str) -> None:
        self.counts[kind] += 1
        self.last_fault = text

    def decode(self, frame_id: int, data: bytes, stamp: float, is_error_frame: bool = False) -> list[int]:
        """One frame; returns the sensor fields it updated (their values and stamps are stored)."""
        self.counts["frames"] += 1
        if is_error_frame:
            self._fault("error_frames", "error frame on the bus")
            return []
        entry = self._slots.get(frame_id)
        if entry is None:
            if frame_id in self._known:
                self.counts["unmapped"] += 1
            else:
                self._fault("unknown_id", f"unknown frame id 0x{frame_id:X}")
            return []
        msg, slots = entry
        if len(data) != msg.length:
            self._fault("wrong_dlc", f"{msg.name}: {len(data)} bytes, the DBC says {msg.length}")
            return []
        raw = msg.decode(bytes(data), scaling=False, decode_choices=False)
        updated = []
        for sl in slots:
            r = raw[sl.name]
            if sl.length >= 8:
                top = 1 << sl.length
                step = 1 << (sl.length - 8)
                if r >= top - step:
                    self._fault("not_available", f"{msg.name}.{sl.name}: not available (0x{r:X})")
                    continue
                if r >= top - 2 * step:
                    self._fault("error_indicator", f"{msg.name}.{sl.name}: sensor error (0x{r:X})")
                    continue
            phys = r * sl.scale + sl.offset
            if (sl.minimum is not None and phys < sl.minimum - 1e-9) or (sl.maximum is not None and phys > sl.maximum + 1e-9):
                self._fault("out_of_range", f"{msg.name}.{sl.name}: {phys:g} outside [{sl.minimum}, {sl.maximum}]")
                continue
            s = self.mapping.sensors[sl.sensor]
            self.values[sl.sensor] = phys * s.scale + s.offset
            self.stamps[sl.sensor] = stamp
            updated.append(sl.sensor)
        self.counts["decoded"] += 1
        return updated

    def stale(self, now: float) -> list[int]:
        """Sensor fields without a good value within their timeout at ``now``."""
        return [i for i, s in enumerate(self.mapping.sensors) if now - self.stamps[i] > s.timeout_s]


class ValveEncoder:
    """Normalised valve currents -> valve-driver frames (one per section channel)."""

    def __init__(self, mapping: Mapping, current_max_ma: float, deadband: float):
        if not current_max_ma > 0:
            raise ValueError(f"current_max_ma: {current_max_ma}: must be positive")
        if not 0.0 <= deadband < 1.0:
            raise ValueError(f"deadband: {deadband}: must lie in [0, 1)")
        self.mapping, self.i_max, self.deadband = mapping, current_max_ma, deadband
        self._msgs = [mapping.db.get_message_by_name(v.message) for v in mapping.valves]
        self._counters = [0] * len(mapping.valves)
        self._counter_mod = []
        for v, m in zip(mapping.valves, self._msgs):
            if v.counter:
                sig = m.get_signal_by_name(v.counter)
                self._counter_mod.append(int(sig.maximum if sig.maximum is not None else (1 << sig.length) - 1) + 1)
            else:
                self._counter_mod.append(0)
        self._limit = []
        for v, m in zip(mapping.valves, self._msgs):
            hi = [m.get_signal_by_name(n).maximum for n in (v.raise_signal, v.lower_signal)]
            self._limit.append(min([current_max_ma] + [h for h in hi if h is not None]))

    def coil_currents(self, k: int, i_n: float) -> tuple[float, float]:
        """(raise coil mA, lower coil mA) for a normalised current i_n of channel k."""
        if not math.isfinite(i_n) or abs(i_n) < self.deadband:
            return 0.0, 0.0
        ma = min(abs(i_n), 1.0) * self.i_max
        ma = min(float(round(ma)), self._limit[k])
        return (ma, 0.0) if i_n > 0 else (0.0, ma)

    def encode(self, k: int, i_n: float) -> tuple[int, bytes]:
        v = self.mapping.valves[k]
        r, low = self.coil_currents(k, i_n)
        sig = {v.raise_signal: r, v.lower_signal: low}
        if v.counter:
            sig[v.counter] = self._counters[k]
            self._counters[k] = (self._counters[k] + 1) % self._counter_mod[k]
        msg = self._msgs[k]
        for s in msg.signals:        # signals the mapping does not drive are sent as 0
            sig.setdefault(s.name, 0)
        return v.frame_id, msg.encode(sig)
