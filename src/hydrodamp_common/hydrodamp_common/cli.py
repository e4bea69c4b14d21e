"""Command-line conventions every hydrodamp command follows.

- ``main(argv: list[str] | None = None) -> int``; the module ends with ``raise SystemExit(main())``.
- ``--help`` is instant and harmless: arguments are parsed first, rclpy, matplotlib and rosbags are
  imported afterwards; help texts give units, and the defaults are shown (:class:`HelpFormatter`).
- Exit codes: 0 did what was asked (a requested stop included); 1 ran but failed or was
  interrupted; 2 bad input (usage, a :class:`ConfigError`, a missing file, an output that exists).
- An error prints one line, ``<prog>: <message>``, with no traceback; ``--debug`` re-raises.
- An existing result is never overwritten silently (:func:`refuse_existing`).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable

from .errors import ConfigError, HydrodampError

EXIT_CODES = "Exit code: 0 done; 1 the run failed or was interrupted; 2 bad input (arguments, files)."


class HelpFormatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The module docstring as written, and every argument's default (unless its help states it)."""

    def _get_help_string(self, action):
        if "(default" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)


def parser(prog: str, doc: str | None, **kw) -> argparse.ArgumentParser:
    """An argument parser with the suite's formatter, the module docstring as description and
    ``--debug``."""
    ap = argparse.ArgumentParser(prog=prog, description=(doc or "").strip(), formatter_class=HelpFormatter, **kw)
    add_debug(ap)
    return ap


def add_debug(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--debug", action="store_true", help="show the traceback of an error instead of one line")


def run(prog: str, body: Callable[[], int], debug: bool = False) -> int:
    """``body()``'s exit code, with the suite's errors turned into one line and an exit code."""
    try:
        return int(body() or 0)
    except (ConfigError, FileNotFoundError, FileExistsError) as e:
        if debug:
            raise
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    except HydrodampError as e:
        if debug:
            raise
        print(f"{prog}: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        if debug:
            raise
        print(f"{prog}: interrupted", file=sys.stderr)
        return 1


def refuse_existing(path: str | Path, force: bool, what: str = "output") -> Path:
    """``path``, or a ConfigError if it exists and ``force`` was not given.

    Raises:
        ConfigError: the path exists (say --force to replace it)."""
    p = Path(path)
    if p.exists() and not force:
        raise ConfigError(f"--{what}", str(p), "exists already: choose another path or give --force to replace it")
    return p
