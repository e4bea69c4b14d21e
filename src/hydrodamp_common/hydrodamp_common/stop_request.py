"""A stop asked for by a signal, noted where a signal handler may safely note it."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class StopRequest:
    """Ctrl-C or SIGTERM asked the process to stop; safe to set from a signal handler.

    Use it as the handler (``signal.signal(signal.SIGINT, request)``) and poll ``requested``. A
    ``threading.Event`` is not safe there: its ``set`` takes a lock that cannot be re-entered, and a
    handler that runs while the main thread holds it (inside ``set`` or ``wait``; a second signal
    arriving during the first one's handler) waits on it for good, each further signal nesting one
    more handler. A recorder sent SIGINT every 10 ms while it closed its bag ended that way, in a
    RecursionError. Assigning an attribute takes no lock."""
    requested: bool = False

    def __call__(self, signum: int | None = None, frame=None) -> None:
        self.requested = True
