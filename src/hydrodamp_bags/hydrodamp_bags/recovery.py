"""Recover a bag whose recorder was killed (SIGKILL, power loss): no metadata.yaml, no MCAP summary.

The MCAP file is read as a stream, record by record (schemas, channels and messages inside the
complete chunks), until the truncated tail; every complete message is written to a new, closed bag
next to it (``<bag>_recovered``) with the same topics, types and offered QoS. What is lost is at most
what the recorder had not yet flushed (one flush period).

    python -m hydrodamp_bags.recovery BAG_DIR [--out DIR]     (console script: bag_recover)
"""
from __future__ import annotations

import shutil
import struct
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.rosbag2 import StoragePlugin, Writer

from hydrodamp_common import cli
from hydrodamp_common.errors import ConfigError

from .writer import TYPESTORE

MCAP_MAGIC = b"\x89MCAP0\r\n"


def recover(bag: str | Path, out: str | Path | None = None) -> tuple[Path, int]:
    """Returns (the recovered bag's directory, the number of messages in it).

    Raises:
        ConfigError: no such bag, no .mcap file in it, a file that is not MCAP, or not one complete
            message to recover (then nothing is written)."""
    bag = Path(bag)
    if not bag.exists():
        raise ConfigError("bag", str(bag), "no such bag directory or file")
    files = sorted(bag.glob("*.mcap")) if bag.is_dir() else [bag]
    if not files:
        raise ConfigError("bag", str(bag), "holds no .mcap file to recover")
    for f in files:
        with f.open("rb") as fh:
            if fh.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
                raise ConfigError("bag", str(bag), f"{f.name} is not an MCAP file (no MCAP magic at its start)")
    out = Path(out) if out else bag.parent / f"{bag.name}_recovered"
    if out.exists():
        raise FileExistsError(f"{out}: exists already (choose another --out)")
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    conns: dict[int, object] = {}
    n = 0
    with Writer(out, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        for f in files:
            with f.open("rb") as fh:
                try:
                    for rec in StreamReader(fh, skip_magic=False, emit_chunks=False).records:
                        if isinstance(rec, Schema):
                            schemas[rec.id] = rec
                        elif isinstance(rec, Channel):
                            channels[rec.id] = rec
                        elif isinstance(rec, Message):
                            ch = channels.get(rec.channel_id)
                            if ch is None:
                                continue
                            if rec.channel_id not in conns:
                                qos = ch.metadata.get("offered_qos_profiles", "")
                                conns[rec.channel_id] = w.add_connection(
                                    ch.topic, schemas[ch.schema_id].name, typestore=TYPESTORE,
                                    offered_qos_profiles=_qos(qos))
                            w.write(conns[rec.channel_id], rec.log_time, rec.data)
                            n += 1
                except (McapError, EOFError, ValueError, OSError, struct.error):
                    pass   # the truncated tail: everything before it is kept
    if n == 0:
        shutil.rmtree(out, ignore_errors=True)
        raise ConfigError("bag", str(bag), "not one complete message to recover (nothing was flushed, or the "
                                           "file is damaged from its start)")
    return out, n


def _qos(text: str):
    from rosbags.rosbag2 import ReaderError
    from rosbags.rosbag2.metadata import parse_qos
    try:
        return parse_qos(text) if text else []
    except (ReaderError, TypeError, KeyError, AttributeError):
        return []   # an unreadable QoS string is not worth losing the data


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("bag_recover", __doc__ + "\n" + cli.EXIT_CODES)
    ap.add_argument("bag", help="the bag directory a killed recorder left (its .mcap files, no metadata.yaml)")
    ap.add_argument("--out", default=None, help="directory of the recovered bag (must not exist); "
                                                  "default: BAG_recovered")
    a = ap.parse_args(argv)

    def body() -> int:
        out, n = recover(a.bag, a.out)
        print(f"recovered {n} messages into {out}")
        return 0
    return cli.run("bag_recover", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
