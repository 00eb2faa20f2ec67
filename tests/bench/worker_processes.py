"""A sweep's worker processes, seen from a test: whether each still runs, and waiting for them to end."""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Sequence


def running(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def wait_gone(pids: Sequence[int], timeout_s: float = 30.0, poll_s: float = 0.3) -> list[int]:
    """Wait up to ``timeout_s`` [s] for ``pids`` to end; the ones still running, killed so no test leaves them."""
    deadline = time.monotonic() + timeout_s
    alive = list(pids)
    while alive and time.monotonic() < deadline:
        time.sleep(poll_s)
        alive = [pid for pid in alive if running(pid)]
    for pid in alive:
        os.kill(pid, signal.SIGKILL)
    return alive
