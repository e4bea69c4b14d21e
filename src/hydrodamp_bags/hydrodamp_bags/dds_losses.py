"""Messages DDS lost before the recorder took them, counted from the writers' sequence numbers.

A subscription's history holds ``depth`` samples; when the recorder is starved longer than that
(beside SCHED_FIFO nodes on two loaded cores, say) DDS drops the oldest without a word, and the
recorder's own count of what it dropped stays 0. Every DDS writer numbers its samples 1, 2, 3, ...
(``publication_sequence_number`` in the message info rmw hands the subscription), so on a topic
with a single publisher a jump from n to n + k means k - 1 samples never reached the recorder.

rmw does not say which writer a sample came from: on a topic with several publishers (/diagnostics)
their numbers interleave and a jump means nothing, so such a topic is not counted (``unchecked``).
A number that goes back is a writer that started again or a second one not yet discovered: the
count restarts from it, and waits until the next discovery says the topic has a single writer.
Samples lost after the last one received cannot be seen (there is no later number to jump to).
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class TopicSequence:
    last: int | None = None       # the last sequence number received, None: not counting now
    lost: int = 0
    single_writer: bool = False   # as the last discovery saw the topic
    suspended: bool = False       # a number went back since that discovery


@dataclass
class DdsLosses:
    topics: dict[str, TopicSequence] = field(default_factory=dict)

    def writers(self, topic: str, count: int) -> None:
        """What a discovery saw: ``count`` publishers on ``topic``."""
        s = self.topics.setdefault(topic, TopicSequence())
        s.single_writer = count == 1
        s.suspended = False
        if not s.single_writer:
            s.last = None

    def received(self, topic: str, seq: int | None) -> None:
        """A sample with publication sequence number ``seq`` (None: the rmw gives none) arrived."""
        s = self.topics.get(topic)      # a topic no discovery has seen yet is not counted
        if s is None:
            return
        if seq is None or not s.single_writer or s.suspended:
            s.last = None
            return
        if s.last is not None:
            if seq <= s.last:            # another writer, or the same one started again
                s.last, s.suspended = None, True
                return
            s.lost += seq - s.last - 1
        s.last = seq

    @property
    def total(self) -> int:
        return sum(s.lost for s in self.topics.values())

    def by_topic(self) -> dict[str, int]:
        """The topics that lost samples and how many."""
        return {t: s.lost for t, s in sorted(self.topics.items()) if s.lost}

    def unchecked(self) -> list[str]:
        """The topics not counted (several writers at the last discovery)."""
        return sorted(t for t, s in self.topics.items() if not s.single_writer)
