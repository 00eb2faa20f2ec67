"""Hold a Ctrl-C while a trial's record is being completed, for the caller to raise afterwards."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from dataclasses import dataclass


@dataclass
class HeldInterrupt:
    """Whether a SIGINT came while `deferred_interrupt` held it."""

    received: bool = False


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[HeldInterrupt]:
    """Inside the block SIGINT is only noted (``held.received``); the caller raises it when done.

    For the few steps that turn what was recorded into outputs (metrics, the MCAP summary, the
    files), so that a second Ctrl-C cannot leave them half written. Outside the main thread, where
    no signal handler can be set, the block runs as it is.
    """
    held = HeldInterrupt()
    if threading.current_thread() is not threading.main_thread():
        yield held
        return

    def note(signum: int, frame: object) -> None:
        held.received = True

    previous = signal.signal(signal.SIGINT, note)
    try:
        yield held
    finally:
        signal.signal(signal.SIGINT, previous)
