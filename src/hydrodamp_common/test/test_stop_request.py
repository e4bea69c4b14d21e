"""StopRequest: a signal handler that only notes the stop."""
import os
import signal
import threading

from hydrodamp_common.stop_request import StopRequest


def test_a_stop_request_notes_every_signal_and_none_ends_the_process():
    """Signals that come while the main thread holds a lock are noted, the process lives on (a
    threading.Event set by the handler blocks there if the lock is the Event's own)."""
    request = StopRequest()
    previous = signal.signal(signal.SIGINT, request)
    held = threading.Lock()
    try:
        with held:                                  # the main thread holds a lock when it comes
            for _ in range(3):
                os.kill(os.getpid(), signal.SIGINT)
                signal.raise_signal(signal.SIGINT)
        assert request.requested
    finally:
        signal.signal(signal.SIGINT, previous)
    assert not StopRequest().requested
