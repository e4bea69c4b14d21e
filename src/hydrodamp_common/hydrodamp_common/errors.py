"""The suite's errors, by name: one base class, one class a kind of failure.

Every command maps them to its exit code (:mod:`hydrodamp_common.cli`): a :class:`ConfigError`
(bad file, parameter or argument) is exit 2, any other :class:`HydrodampError` (a run that failed)
is exit 1.
"""
from __future__ import annotations

from typing import Any


class HydrodampError(Exception):
    """Base of every error the suite raises on purpose."""


class ConfigError(HydrodampError, ValueError):
    """A configuration that cannot be used (a file, a parameter or a command-line value): says
    which key, which value, why, and where it came from."""

    def __init__(self, key: str, value: Any, reason: str, source: str | None = None):
        self.key, self.value, self.reason, self.source = key, value, reason, source
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{key}: {value!r}: {reason}")

    def at(self, source: str) -> "ConfigError":
        """The same error, naming the file it came from (if it does not name one yet)."""
        return self if self.source else ConfigError(self.key, self.value, self.reason, source)


class TuningError(HydrodampError):
    """A tuning run (offline or live) that cannot go on: a node that does not answer, an episode
    without data, a controller that refuses the gains."""


class BagError(HydrodampError):
    """A bag that cannot be written or read as asked: a missing path, no such topic, a failed writer."""


class CalibrationError(HydrodampError):
    """A calibration that cannot run on the data given (no usable episode, nothing to fit)."""


class SuiteError(HydrodampError):
    """A node of a started suite that did not come up or ended early."""
