"""A rosbag2 directory with MCAP storage, written on its own thread from a bounded queue.

rosbags writes metadata.yaml + <name>.mcap in the layout `ros2 bag info/play`, Foxglove and the mcap
readers open, with the message definitions and RIHS01 type hashes of the Jazzy types and the offered
QoS of each topic. Callbacks only enqueue (never block: a full queue drops the message and counts
it); the writer thread writes, closes the pending MCAP chunk and flushes it to disk every
``flush_period_s``, so that after a SIGKILL everything up to the last flush can be recovered
(:mod:`recovery`), and starts a new bag (``<dir>/<name>_<n>``) after ``split_seconds`` or
``split_bytes``.

What it says it kept is on the disk: each flush, each split and the close end with an fsync of the
MCAP file (and, on close, of metadata.yaml and the directory), so a power cut loses at most one
flush period. Every chunk carries the CRC32 of its records (rosbags 0.11.9 writes 0, "no CRC"; an
MCAP reader checks it), and a chunk is only closed when it holds messages (rosbags' first chunk
held only the schemas and channels, with a placeholder time range). A failure of the writer thread
(disk full, an I/O error, a file size limit) stops the recording at once: :attr:`error` says why,
and :meth:`write` refuses further messages.
"""
from __future__ import annotations

import os
import queue
import threading
import time
import types
from dataclasses import dataclass, field
from pathlib import Path

from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer, storage_mcap
from rosbags.typesys import Stores, get_typestore

from hydrodamp_common.errors import BagError

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
_INFINITE = QosTime(sec=2147483647, nsec=4294967295)


def offered_qos(reliable: bool = True, transient_local: bool = False, depth: int = 10) -> Qos:
    return Qos(QosHistory.KEEP_LAST, depth,
               QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE,
               _INFINITE, _INFINITE, QosLiveliness.AUTOMATIC, _INFINITE, False)


@dataclass
class WriterStats:
    written: int = 0
    dropped: int = 0
    bags: list[str] = field(default_factory=list)
    per_topic: dict[str, int] = field(default_factory=dict)


class BagWriter:
    def __init__(self, path: str | Path, queue_size: int = 100_000, flush_period_s: float = 1.0,
                 split_seconds: float = 0.0, split_bytes: int = 0):
        self.base = Path(path)
        if self.base.exists():
            raise FileExistsError(f"{self.base}: the bag directory exists already (choose a new one)")
        self.q: queue.Queue = queue.Queue(maxsize=queue_size)
        self.flush_period, self.split_seconds, self.split_bytes = flush_period_s, split_seconds, split_bytes
        self.stats = WriterStats()
        self.topics: dict[str, tuple[str, Qos]] = {}
        self._writer: Writer | None = None
        self._conns: dict[str, object] = {}
        self._bag_started = 0.0
        self._thread = threading.Thread(target=self._run, name="bag_writer", daemon=True)
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._thread.start()

    # -- called from any thread --------------------------------------------------------------
    def add_topic(self, topic: str, msgtype: str, qos: Qos | None = None) -> None:
        """Register a topic ('sensor_msgs/msg/FluidPressure'); its messages may follow at once."""
        self.q.put(("topic", topic, msgtype, qos or offered_qos()))

    @property
    def error(self) -> BaseException | None:
        """Why the writer thread stopped (None while it writes)."""
        return self._error

    def write(self, topic: str, t_ns: int, data: bytes) -> bool:
        """Enqueue one serialized message; False (and counted) if the queue is full or the writer
        has failed."""
        if self._error is not None:
            self.stats.dropped += 1
            return False
        if t_ns < 0:
            # refused here, in the caller's thread: on the writer thread it would end the recording
            raise ValueError(f"{topic}: log time {t_ns} ns: must not be negative (MCAP stores unsigned ns)")
        try:
            self.q.put_nowait(("msg", topic, t_ns, data))
            return True
        except queue.Full:
            self.stats.dropped += 1
            return False

    def close(self, timeout: float = 30.0) -> WriterStats:
        """Write what is queued, close the bag (metadata.yaml), stop the thread."""
        self._stop.set()
        self.q.put(("stop",))
        self._thread.join(timeout)
        if self._error is not None:
            raise BagError(f"bag writer failed: {self._error!r}") from self._error
        return self.stats

    @property
    def queued(self) -> int:
        return self.q.qsize()

    # -- writer thread -----------------------------------------------------------------------
    def _open(self) -> None:
        n = len(self.stats.bags)
        path = self.base if n == 0 else self.base.parent / f"{self.base.name}_{n}"
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        st = getattr(self._writer, "storage", None)
        if isinstance(st, storage_mcap.McapWriter):
            st.close_chunk = types.MethodType(_close_chunk_with_crc, st)
        self._conns = {}
        for topic, (msgtype, qos) in self.topics.items():
            self._connect(topic, msgtype, qos)
        self.stats.bags.append(str(path))
        self._bag_started = time.monotonic()

    def _connect(self, topic: str, msgtype: str, qos: Qos) -> None:
        self._conns[topic] = self._writer.add_connection(topic, msgtype, typestore=TYPESTORE,
                                                         offered_qos_profiles=[qos])

    def _flush(self) -> None:
        # rosbags keeps the pending chunk in memory until it reaches 1 MiB: close it, flush and fsync
        # the file, so a SIGKILL or a power cut loses at most one flush period (rosbags' MCAP
        # storage internals); a chunk with no message yet stays open (no placeholder time range)
        st = getattr(self._writer, "storage", None)
        if st is not None and hasattr(st, "close_chunk") and st.chunk.msgs:
            st.close_chunk()
            st.bio.flush()
            os.fsync(st.bio.fileno())

    def _close_bag(self) -> None:
        """Close the current bag (metadata.yaml) and fsync it: the MCAP file, metadata, directory."""
        self._writer.close()
        path = Path(self.stats.bags[-1])
        for f in (path / f"{path.name}.mcap", path / "metadata.yaml", path):
            if f.exists():
                fd = os.open(f, os.O_RDONLY)
                try:
                    os.fsync(fd)
                finally:
                    os.close(fd)

    def _size(self) -> int:
        st = getattr(self._writer, "storage", None)
        return st.bio.tell() if st is not None else 0

    def _run(self) -> None:
        try:
            self._open()
            last_flush = time.monotonic()
            while True:
                try:
                    item = self.q.get(timeout=0.1)
                except queue.Empty:
                    item = None
                if item is not None:
                    if item[0] == "stop":
                        break
                    if item[0] == "topic":
                        _, topic, msgtype, qos = item
                        if topic not in self.topics:
                            self.topics[topic] = (msgtype, qos)
                            self._connect(topic, msgtype, qos)
                    else:
                        _, topic, t_ns, data = item
                        conn = self._conns.get(topic)
                        if conn is None:
                            self.stats.dropped += 1
                        else:
                            self._writer.write(conn, t_ns, data)
                            self.stats.written += 1
                            self.stats.per_topic[topic] = self.stats.per_topic.get(topic, 0) + 1
                now = time.monotonic()
                if now - last_flush >= self.flush_period:
                    self._flush()
                    last_flush = now
                    if (self.split_seconds and now - self._bag_started >= self.split_seconds) or \
                            (self.split_bytes and self._size() >= self.split_bytes):
                        self._close_bag()
                        self._open()
            # drain what was queued before the stop
            while True:
                try:
                    item = self.q.get_nowait()
                except queue.Empty:
                    break
                if item[0] == "msg" and item[1] in self._conns:
                    self._writer.write(self._conns[item[1]], item[2], item[3])
                    self.stats.written += 1
            self._close_bag()
            self._writer = None
        except BaseException as e:  # noqa: BLE001 - reported at once by .error and by close()
            self._error = e
        finally:
            if self._writer is not None:
                try:
                    self._close_bag()
                except Exception as e:  # noqa: BLE001 - the first error is the one reported
                    self._error = self._error or e


def _close_chunk_with_crc(self) -> None:
    """rosbags' ``McapWriter.close_chunk`` (0.11.9) with the chunk's CRC32 of its uncompressed
    records, which rosbags leaves 0 ("not computed"); the layout is the MCAP spec's Chunk, Message
    Index and Chunk Index records, unchanged. (rosbags' own ``close`` calls it for the last chunk.)
    A chunk without messages is not written: the schemas and channels it holds are in the summary
    that ``close`` writes after it, and only ``close`` calls it so (:meth:`BagWriter._flush` waits
    for a message)."""
    m = storage_mcap
    if not self.chunk.msgs:
        self.chunk = m.PendingChunk(2**63 - 1, 0, m.BytesIO(), m.defaultdict(list))
        return
    raw = self.chunk.bio.getvalue()
    rec = m.BytesIO()
    m.write_uint64(rec, self.chunk.message_start_time)
    m.write_uint64(rec, self.chunk.message_end_time)
    m.write_uint64(rec, len(raw))
    m.write_uint32(rec, m.crc32(raw))
    compressed = self.compressor(raw)
    m.write_string(rec, self.compression)
    m.write_uint64(rec, len(compressed))
    rec.write(compressed)
    chunk_start = self.bio.tell()
    m.write_record(self.bio, 0x06, rec)
    chunk_end = self.bio.tell()
    offsets = []
    for cid, msgs in self.chunk.msgs.items():
        offsets.append((cid, self.bio.tell()))
        rec = m.BytesIO()
        m.write_uint16(rec, cid)
        m.write_uint32(rec, len(msgs) * 16)
        for ts, offset in msgs:
            m.write_uint64(rec, ts)
            m.write_uint64(rec, offset)
        m.write_record(self.bio, 0x07, rec)
    rec = m.BytesIO()
    m.write_uint64(rec, self.chunk.message_start_time)
    m.write_uint64(rec, self.chunk.message_end_time)
    m.write_uint64(rec, chunk_start)
    m.write_uint64(rec, chunk_end - chunk_start)
    m.write_uint32(rec, len(offsets) * 10)
    for cid, offset in offsets:
        m.write_uint16(rec, cid)
        m.write_uint64(rec, offset)
    m.write_uint64(rec, self.bio.tell() - chunk_end)
    m.write_string(rec, self.compression)
    m.write_uint64(rec, len(compressed))
    m.write_uint64(rec, len(raw))
    self.chunks.append(rec)
    self.chunk = m.PendingChunk(2**63 - 1, 0, m.BytesIO(), m.defaultdict(list))
