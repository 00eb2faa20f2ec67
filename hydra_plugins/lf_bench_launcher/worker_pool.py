"""A pool of warm worker processes that stay alive between jobs and between a sweeper's batches.

Jobs go to whichever worker is idle (trials differ in length). A worker that dies while running
a job gives that job a failed result (`worker.WorkerDiedError`) and is replaced; the other jobs
run on. On Ctrl-C or SIGTERM of the sweep's process the workers get the same signal, have
``grace_s`` to stop their trials and write their outputs, and are then killed.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from hydra_plugins.lf_bench_launcher import worker

if TYPE_CHECKING:  # multiprocessing is imported when a pool starts: Hydra's plugin scan imports this module
    from multiprocessing.connection import Connection


class StoppedError(Exception):
    """A worker's job ended its process (``sys.exit`` in the task, a stop signal): the sweep stops too."""

    def __init__(self, code: int) -> None:
        super().__init__(f"a job ended its worker with exit status {code}")
        self.code = code


class _Worker:
    """One worker process and the launcher's end of its pipe."""

    def __init__(self, process: Any, conn: Connection) -> None:
        self.process = process
        self.conn = conn
        self.job: tuple[int, list[str]] | None = None


class WorkerPool:
    """Worker processes running ``(job number, overrides)`` jobs with `worker.serve`.

    Args:
        n_workers: Most workers alive at once (at least 1).
        start_method: ``fork``, ``forkserver`` or ``spawn``.
        state: For ``forkserver`` / ``spawn``: the pickled state each worker loads (`worker.serve`).
        grace_s: How long stopped workers may take to end before they are killed [s].
        meanwhile: Work of this process that no worker needs (the sweep's end: its imports), run
            in a thread once the first workers run, so that it overlaps their jobs; None for none.
    """

    def __init__(self, n_workers: int, start_method: str, state: bytes | None, grace_s: float,
                 meanwhile: Callable[[], object] | None = None) -> None:
        import multiprocessing
        import multiprocessing.util  # noqa: F401 - registers its exit handler (joins children) before ours

        self.n_workers = max(1, n_workers)
        self.context = multiprocessing.get_context(start_method)
        self.state = state
        self.grace_s = grace_s
        self.workers: list[_Worker] = []
        self._meanwhile = meanwhile
        self._thread: threading.Thread | None = None

    def run(self, jobs: Sequence[tuple[int, list[str]]]) -> list[dict[str, Any]]:
        """Run every job; returns their packed results (`worker.pack_return`) in the order of ``jobs``.

        Raises:
            KeyboardInterrupt: Ctrl-C / SIGTERM of this process (the workers were stopped first).
            StoppedError: A job ended its worker (after the other workers were stopped).
        """
        from multiprocessing.connection import wait

        queue = deque(jobs)
        results: dict[int, dict[str, Any]] = {}
        while len(self.workers) < min(self.n_workers, len(jobs)):
            self.workers.append(self._start())
        try:
            for w in self.workers:
                self._dispatch(w, queue)
            self._start_meanwhile()
            while any(w.job is not None for w in self.workers):
                busy = {w.conn: w for w in self.workers if w.job is not None}
                for conn in wait(list(busy)):
                    self._collect(busy[conn], queue, results)
        except KeyboardInterrupt:
            from bench.stop_signals import last_stop_signal

            self.stop(last_stop_signal())
            raise
        except StoppedError:
            self.stop(signal.SIGTERM)
            raise
        finally:
            self.settle()
        return [results[idx] for idx, _ in jobs]

    def _start_meanwhile(self) -> None:
        """Start `meanwhile` in a thread, once (after the first fork: no import runs while a worker forks)."""
        if self._meanwhile is not None and self._thread is None:
            self._thread = threading.Thread(target=self._meanwhile, name="warm-launcher-meanwhile", daemon=True)
            self._thread.start()

    def settle(self) -> None:
        """Wait for `meanwhile` to end: before a fork, and before this process goes on (its imports done)."""
        if self._thread is not None and self._thread.is_alive():
            self._thread.join()

    def _collect(self, w: _Worker, queue: deque, results: dict[int, dict[str, Any]]) -> None:
        """Take ``w``'s message (a result, a stop, or EOF: it died) and give it its next job."""
        assert w.job is not None
        idx, overrides = w.job
        try:
            message = w.conn.recv()
        except (EOFError, OSError):
            w.process.join(timeout=5)
            results[idx] = worker.died_return(idx, overrides, w.process.exitcode)
            print(f"[sweep] {results[idx]['value']}; a new worker takes its place", file=sys.stderr, flush=True)
            self.workers[self.workers.index(w)] = w = self._start()
        else:
            if worker.STOPPED in message:
                w.job = None
                raise StoppedError(int(message[worker.STOPPED]))
            results[idx] = message
        w.job = None
        self._dispatch(w, queue)

    def _dispatch(self, w: _Worker, queue: deque) -> None:
        if queue and w.job is None:
            w.job = queue.popleft()
            w.conn.send(w.job)

    def _start(self) -> _Worker:
        self.settle()  # a fork while another thread imports could leave the child an import lock held
        mine, theirs = self.context.Pipe(duplex=True)
        # a forked worker holds copies of every pipe end open here, its own launcher's end too:
        # it closes them, so that each end's EOF reaches the other side when its owner is gone
        others = [mine, *(w.conn for w in self.workers)] if self.context.get_start_method() == "fork" else []
        process = self.context.Process(target=worker.serve, args=(theirs, others, self.state),
                                       name="warm-worker", daemon=False)
        process.start()
        theirs.close()
        return _Worker(process, mine)

    def stop(self, signum: int) -> None:
        """Send ``signum`` to every live worker, wait up to ``grace_s`` for them to end, kill the rest."""
        for w in self.workers:
            if w.process.is_alive() and w.process.pid is not None:
                try:
                    os.kill(w.process.pid, signum)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + self.grace_s
        for w in self.workers:
            w.process.join(timeout=max(0.0, deadline - time.monotonic()))
            if w.process.is_alive():
                w.process.kill()
                w.process.join(timeout=5)
            w.conn.close()
        self.workers = []

    def close(self) -> None:
        """Tell idle workers to end and wait for them (their jobs are done)."""
        for w in self.workers:
            try:
                w.conn.send(None)
            except (BrokenPipeError, OSError):
                pass
        for w in self.workers:
            w.process.join(timeout=self.grace_s)
            if w.process.is_alive():
                w.process.kill()
                w.process.join(timeout=5)
            w.conn.close()
        self.workers = []
