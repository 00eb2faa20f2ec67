"""One line on stdout that a closed stdout (``python -m bench | head``) cannot turn into a crash."""

from __future__ import annotations

import os
import sys


def print_line(line: str) -> None:
    """Print ``line`` on stdout, flushed; on a broken pipe, point stdout at the null device and drop it.

    The first IK solve and the first SLQ MPC period announce their path mid-trial, and the trial's
    summary follows its outputs: a reader that has gone must end neither the trial nor the run.
    """
    try:
        print(line, file=sys.stdout, flush=True)
    except BrokenPipeError:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, sys.stdout.fileno())
        os.close(null)
