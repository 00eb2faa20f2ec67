"""A sweep's worker process ends when the sweep's own process is gone (``kill -9`` of the parent).

Joblib's workers otherwise wait for work that never comes, for minutes, ~270 MB each. A worker
that sees its parent vanish sends itself SIGTERM: a running trial stops as on Ctrl-C (its
outputs and its row are written); `GRACE_S` later the worker exits whatever it is doing.
"""

from __future__ import annotations

import os
import signal
import socket
import sys
import threading
import time
from pathlib import Path

#: The environment variable through which `python -m bench` tells its workers its process id.
SWEEP_PARENT_ENV = "BENCH_SWEEP_PARENT_PID"
#: How often a worker looks for its parent [s].
CHECK_PERIOD_S = 0.5
#: How long a worker whose parent is gone may take to stop its trial and write its outputs [s].
GRACE_S = 10.0
_started: list[int] = []
_gone: list[bool] = []


def parent_gone() -> bool:
    """Whether the watcher found this worker's parent gone (the worker should exit, not wait for work)."""
    return bool(_gone)


def announce_parent() -> None:
    """In the sweep's process: let worker processes started from here know whom to watch."""
    os.environ[SWEEP_PARENT_ENV] = f"{os.getpid()}@{socket.gethostname()}"


def stop_when_parent_dies(run_dir: Path | None = None, sweep_dir: Path | None = None) -> bool:
    """In a worker process of the announced parent: watch it (once per process); exit if it is gone already.

    Watched are the parent's direct children on its machine (joblib's workers); a cluster job
    on another machine, or a job the parent did not start itself, is left alone. A job whose
    parent is gone already gets, before the worker exits, the metrics and row of an interrupted
    trial in ``run_dir`` (the folder its launcher made), so every started point of the sweep has
    its row.

    Returns:
        Whether a watcher runs in this process.
    """
    pid, _, host = os.environ.get(SWEEP_PARENT_ENV, "").partition("@")
    if not pid.isdigit() or host != socket.gethostname() or int(pid) == os.getpid():
        return False
    parent = int(pid)
    if not _alive(parent):  # killed before this job even started: nobody will collect its result
        sys.stderr.write(f"error: the sweep's process {parent} is gone; this worker stops\n")
        sys.stderr.flush()
        if run_dir is not None and sweep_dir is not None and not (run_dir / "metrics.json").exists():
            from bench.sweep_accounting import record_interrupted_run

            record_interrupted_run(run_dir, sweep_dir, "interrupted (the sweep's process was killed)", gather=False)
        os._exit(128 + signal.SIGTERM)
    if os.getppid() != parent:
        return False
    if _started:
        return True
    _started.append(parent)
    threading.Thread(target=_watch, args=(parent,), name="bench-parent-watch", daemon=True).start()
    return True


def _watch(parent: int) -> None:
    while True:
        time.sleep(CHECK_PERIOD_S)
        if os.getppid() != parent or not _alive(parent):
            break
    _gone.append(True)
    os.kill(os.getpid(), signal.SIGTERM)  # a running trial stops safely and writes its outputs and row
    time.sleep(GRACE_S)
    os._exit(128 + signal.SIGTERM)  # an idle worker (or one whose pool swallowed the signal) ends here


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
