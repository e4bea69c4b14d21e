"""Counting what DDS lost before the recorder took it, from the writers' sequence numbers."""
from hydrodamp_bags.dds_losses import DdsLosses


def feed(losses: DdsLosses, topic: str, seqs) -> None:
    for q in seqs:
        losses.received(topic, q)


def test_a_jump_in_a_single_writers_numbers_is_what_was_lost():
    losses = DdsLosses()
    losses.writers("/a", 1)
    feed(losses, "/a", [5, 6, 7, 10, 11, 20])        # the first number seen is where counting starts
    assert losses.total == 2 + 8 and losses.by_topic() == {"/a": 10}


def test_several_writers_are_not_counted():
    losses = DdsLosses()
    losses.writers("/diagnostics", 3)
    feed(losses, "/diagnostics", [100, 4, 101, 9, 250])
    assert losses.total == 0 and losses.unchecked() == ["/diagnostics"]


def test_a_number_going_back_waits_for_the_next_discovery():
    """A second writer the last discovery did not see yet, or one that started again: its numbers
    start low, the old writer's next one would look like a jump of hundreds."""
    losses = DdsLosses()
    losses.writers("/a", 1)
    feed(losses, "/a", [500, 501, 1, 502, 2, 503])
    assert losses.total == 0
    losses.writers("/a", 1)                          # the old one gone: a single writer again
    feed(losses, "/a", [3, 4, 6])
    assert losses.by_topic() == {"/a": 1}


def test_no_number_no_count():
    losses = DdsLosses()
    losses.writers("/a", 1)
    feed(losses, "/a", [1, None, 9, 10])
    assert losses.total == 0
