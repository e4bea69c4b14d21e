"""Valve-driver feedback: the coil currents each driver measured, checked against what was sent.

A current-controlled valve driver reports the current it drives through each coil. The bridge
compares it with the current it commanded: a driver whose report is missing (no frame within
``timeout_s``: unpowered, off the bus, its own watchdog tripped), which reports a fault code (open
or shorted coil), or whose measured current stays further than ``tolerance_ma`` outside the range of the
last SENT_KEPT commands for longer than ``mismatch_s`` (the coil lags by its L/R time of some
10-30 ms and a report answers an earlier frame: a slewing command and a short mismatch are normal) cannot be trusted with a correction. Its
section reads NaN on /hydrodamp/valve/feedback, the controller takes the section to pass-through
of the lever, and the bridge says why on /diagnostics.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .can_mapping import DriverFeedback, Mapping

SENT_KEPT = 3       # frames of the command a report is compared with (30 ms at the 10 ms frame period)


@dataclass
class DriverState:
    measured_ma: float = math.nan    # raise coil minus lower coil (seed 4.1: one of i_R, i_L is 0)
    stamp: float = -math.inf         # receive time of the last feedback frame, s
    code: int = 0                    # the driver's fault code, 0 = none
    sent_ma: tuple = ()              # the currents last commanded, newest last, signed like measured_ma
    mismatch_since: float | None = None


class DriverFeedbackMonitor:
    """Per valve channel of the mapping: decodes the feedback frames and says what is wrong."""

    def __init__(self, mapping: Mapping, current_max_ma: float):
        self.channels: list[DriverFeedback | None] = [v.feedback for v in mapping.valves]
        self.enabled = any(f is not None for f in self.channels)
        self.i_max = current_max_ma
        self.state = [DriverState() for _ in self.channels]
        self._by_frame = {f.frame_id: (k, mapping.db.get_message_by_frame_id(f.frame_id))
                          for k, f in enumerate(self.channels) if f is not None}

    def decode(self, frame_id: int, data: bytes, stamp: float) -> bool:
        """One frame; True if it was a feedback frame (a malformed one leaves the driver missing)."""
        entry = self._by_frame.get(frame_id)
        if entry is None:
            return False
        k, msg = entry
        if len(data) != msg.length:
            return True
        f, st = self.channels[k], self.state[k]
        sig = msg.decode(bytes(data), decode_choices=False)
        st.measured_ma = float(sig[f.raise_signal]) - float(sig[f.lower_signal])
        st.code = int(sig[f.fault_signal]) if f.fault_signal else 0
        st.stamp = stamp
        return True

    def sent(self, k: int, raise_ma: float, lower_ma: float) -> None:
        # the last SENT_KEPT frames: a report answers one of them (the frame before the newest, as a
        # rule), and a correction that slews moves the command by more than the tolerance per frame
        self.state[k].sent_ma = (*self.state[k].sent_ma[-(SENT_KEPT - 1):], raise_ma - lower_ma)

    def fault(self, k: int, now: float) -> str | None:
        """Why channel ``k``'s driver cannot be trusted at ``now`` (s, the frames' clock), or None."""
        f, st = self.channels[k], self.state[k]
        if f is None:
            return None
        if now - st.stamp > f.timeout_s:
            age = "never received" if st.stamp == -math.inf else f"{(now - st.stamp) * 1e3:.0f} ms old"
            return f"driver feedback {f.message} missing ({age}, timeout {f.timeout_s * 1e3:.0f} ms)"
        if st.code:
            return f"driver {f.message} reports fault code {st.code}"
        lo, hi = min(st.sent_ma or (0.0,)), max(st.sent_ma or (0.0,))
        if lo - f.tolerance_ma <= st.measured_ma <= hi + f.tolerance_ma:
            st.mismatch_since = None
            return None
        if st.mismatch_since is None:
            st.mismatch_since = now
        if now - st.mismatch_since > f.mismatch_s:
            sent = f"{lo:.0f} mA" if lo == hi else f"{lo:.0f} to {hi:.0f} mA"
            return (f"driver {f.message} measures {st.measured_ma:.0f} mA for {sent} sent "
                    f"(tolerance {f.tolerance_ma:.0f} mA, for {(now - st.mismatch_since) * 1e3:.0f} ms)")
        return None

    def measured(self, k: int) -> float:
        """The measured current of channel ``k`` as a normalised i_n."""
        return self.state[k].measured_ma / self.i_max
