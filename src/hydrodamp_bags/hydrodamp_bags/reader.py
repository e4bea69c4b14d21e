"""Reading a recorded bag, for every command that does: one way to open it, one error.

A bag is a rosbag2 directory (metadata.yaml beside its MCAP or sqlite3 files) as the recorder
writes it, given as the directory or as one of its .mcap files. :func:`info` gives its time base
and its topics with their types and counts; :func:`read_messages` yields the wanted topics'
messages, deserialised, in log-time order, within a time window if asked; :func:`stamp_ns` is a
message's own sample time; :func:`open_reader` opens it for raw playback. A bag that cannot be used - missing, a file
where the directory belongs, no or bad metadata.yaml, a storage file missing, empty, truncated or
not MCAP, a message that does not decode, a suite topic recorded with another message type - is a
:class:`ConfigError` on key ``bag`` naming the directory and the reason, at whichever point the
damage shows (rosbags reads some of it only when it gets there): the commands make that one line
and exit 2.
"""
from __future__ import annotations

import re
import struct
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import yaml

from hydrodamp_common.errors import ConfigError
from hydrodamp_common.topics import TOPICS


def _suite_types() -> tuple:
    """(name pattern, rosbags message type) of every topic of the suite's table: a bag that holds
    another type there was recorded by something else, or decodes into nonsense."""
    out = []
    for t in TOPICS:
        pattern = "^" + re.sub(r"\\\{\w+\\\}", "[^/]+", re.escape(t.pattern)) + "$"
        pkg, name = t.type.split("/")
        out.append((re.compile(pattern), f"{pkg}/msg/{name}"))
    return tuple(out)


SUITE_TYPES = _suite_types()
# what rosbags and the storage formats raise on a damaged file (rosbags wraps only some of it)
_DAMAGE = (struct.error, ValueError, KeyError, TypeError, IndexError, AttributeError, EOFError, OSError,
           UnicodeDecodeError, AssertionError)


def expected_type(topic: str) -> str | None:
    for pattern, msgtype in SUITE_TYPES:
        if pattern.search(topic):
            return msgtype
    return None


def _refuse(bag: Path, reason: str) -> ConfigError:
    return ConfigError("bag", str(bag), reason)


def _first_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return f"{type(e).__name__}: {text[0][:200] if text else ''}".rstrip(": ")


def check_layout(bag: str | Path) -> Path:
    """The bag directory, checked before rosbags sees it.

    Raises:
        ConfigError: missing, not a directory, no or unreadable metadata.yaml, a storage file it
            names missing."""
    bag = Path(bag)
    if bag.is_file() and bag.suffix == ".mcap":
        # an .mcap inside its bag directory: the bag (the directory's metadata lists its files)
        if not (bag.parent / "metadata.yaml").is_file():
            raise _refuse(bag, "an .mcap without its bag's metadata.yaml (bag_recover DIR rebuilds it from the .mcap)")
        bag = bag.parent
    if not bag.exists():
        raise _refuse(bag, "no such bag directory")
    if not bag.is_dir():
        raise _refuse(bag, "is a file, not a bag directory (a rosbag2 directory holds metadata.yaml and the .mcap)")
    meta = bag / "metadata.yaml"
    if not meta.is_file():
        raise _refuse(bag, "has no metadata.yaml (a killed recording needs bag_recover first)")
    try:
        info = yaml.safe_load(meta.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise _refuse(bag, f"metadata.yaml cannot be read ({_first_line(e)})") from None
    body = info.get("rosbag2_bagfile_information") if isinstance(info, dict) else None
    if not isinstance(body, dict) or not isinstance(body.get("relative_file_paths"), list):
        raise _refuse(bag, "metadata.yaml is not rosbag2's (no rosbag2_bagfile_information.relative_file_paths)")
    for name in body["relative_file_paths"]:
        f = bag / str(name)
        if not f.is_file():
            raise _refuse(bag, f"its storage file {name} is missing")
        if f.stat().st_size == 0:
            raise _refuse(bag, f"its storage file {name} is empty")
    return bag


@dataclass(frozen=True)
class TopicInfo:
    type: str          # rosbags' name: sensor_msgs/msg/FluidPressure
    count: int         # messages recorded


@dataclass(frozen=True)
class BagInfo:
    start_ns: int      # log time of the first message (the recorder's receive time, one clock)
    end_ns: int        # log time of the last message
    topics: dict[str, TopicInfo]


def info(bag: str | Path) -> BagInfo:
    """The bag's time base and every topic with its type and message count.

    Raises:
        ConfigError: the bag cannot be read."""
    with open_reader(bag) as r:
        counts: dict[str, TopicInfo] = {}
        for c in r.connections:
            prev = counts.get(c.topic)
            counts[c.topic] = TopicInfo(c.msgtype, c.msgcount + (prev.count if prev else 0))
        # rosbags' end_time is exclusive: one past the last message's
        return BagInfo(int(r.start_time), int(r.end_time) - 1, counts)


def topics(bag: str | Path) -> dict[str, str]:
    """Topic -> message type of every connection in the bag.

    Raises:
        ConfigError: the bag cannot be read."""
    return {t: i.type for t, i in info(bag).topics.items()}


def stamp_ns(msg) -> int:
    """A message's header stamp, ns (its sample time: the sensor's or the simulator's clock)."""
    return int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)


@contextmanager
def open_reader(bag: str | Path):
    """rosbags' ``AnyReader`` on the bag, open, with its failures and the storage's turned into
    the bag's ConfigError (also those raised while the caller reads messages from it).

    Raises:
        ConfigError: the bag cannot be read."""
    from rosbags.highlevel import AnyReader, AnyReaderError  # the bag reader only where a bag is read
    from rosbags.rosbag2 import ReaderError
    bag = check_layout(bag)
    try:
        with AnyReader([bag]) as r:
            yield r
    except ConfigError:
        raise
    except (AnyReaderError, ReaderError, *_DAMAGE) as e:
        raise _refuse(bag, f"cannot be read ({_first_line(e)})") from None


def read_messages(bag: str | Path, wanted: Iterable[str], start_ns: int | None = None,
                  stop_ns: int | None = None) -> Iterator[tuple[str, int, object]]:
    """(topic, log time ns, message) of the ``wanted`` topics present, in log-time order, with a log
    time in [start_ns, stop_ns) if given.

    Raises:
        ConfigError: the bag cannot be read, or a suite topic in it has another message type."""
    wanted = set(wanted)
    with open_reader(bag) as r:
        conns = [c for c in r.connections if c.topic in wanted]
        for c in conns:
            want = expected_type(c.topic)
            if want is not None and c.msgtype != want:
                raise _refuse(Path(bag), f"{c.topic} is {c.msgtype}, the suite's is {want}")
        for c, t_ns, raw in r.messages(connections=conns, start=start_ns, stop=stop_ns):
            yield c.topic, t_ns, r.deserialize(raw, c.msgtype)
