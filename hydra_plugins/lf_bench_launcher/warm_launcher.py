"""``hydra/launcher=warm``: a Hydra launcher keeping one process per core, each running many jobs.

Hydra's basic launcher runs a sweep's jobs one after another in the sweep's process; joblib's
runs each job in a worker that imports and composes again. Here each worker is forked from the
sweep's process once (imports and the config loader's merged defaults lists inherited, Linux), or
spawned once and then warm, and runs job after job (`worker_pool.WorkerPool`: each idle worker
takes the next job, so trials of different lengths keep both busy). Each job is run as Hydra's
``run_job`` runs it (`job_runner.run_warm_job`, with fewer copies of the config), so run folders,
``.hydra/`` files, callbacks, sweep accounting and the results table are the same; `launch`
returns Hydra `JobReturn` s.
"""

from __future__ import annotations

import atexit
import logging
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, configure_log, filter_overrides, setup_globals
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig

# Modules, not their classes: Hydra's plugin scan executes every module of hydra_plugins again,
# so a class bound here at import could differ from the one the module raises later.
from hydra_plugins.lf_bench_launcher import worker, worker_pool

log = logging.getLogger(__name__)

#: The start methods a worker may be created with (``auto``: fork where the platform has it).
START_METHODS = ("auto", "fork", "forkserver", "spawn")


class WarmLauncher(Launcher):
    """Runs a sweep's jobs on warm worker processes (settings: `config.WarmLauncherConf`).

    With ``fork``, a task function that has a ``before_workers`` attribute (a callable: the
    imports and caches every job needs) has it called once before the workers start, so that
    they inherit what it loaded. A ``while_workers`` attribute (a callable: what this process
    alone needs, such as the sweep's end's imports) is called in a thread once the workers run.

    Raises:
        ValueError: A setting out of range, its key named (``hydra.launcher.n_jobs: ...``).
    """

    def __init__(self, n_jobs: int = -1, start_method: str = "auto", stop_grace_s: float = 15.0) -> None:
        check_settings(n_jobs=n_jobs, start_method=start_method, stop_grace_s=stop_grace_s)
        self.n_jobs = n_jobs
        self.start_method = resolve_start_method(start_method)
        self.stop_grace_s = float(stop_grace_s)
        self.config: DictConfig | None = None
        self.task_function: TaskFunction | None = None
        self.hydra_context: HydraContext | None = None
        self._pool: worker_pool.WorkerPool | None = None

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        """Keep what every job needs (Hydra calls this once per sweep)."""
        self.config = config
        self.hydra_context = hydra_context
        self.task_function = task_function

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        """Run one batch of jobs on the workers; their `JobReturn` s in the batch's order."""
        if self.config is None or self.hydra_context is None or self.task_function is None:
            raise RuntimeError("WarmLauncher.launch before setup")
        setup_globals()
        configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        jobs = [(initial_job_idx + i, list(o)) for i, o in enumerate(job_overrides)]
        log.info(f"Launching {len(jobs)} jobs on {self._workers(len(jobs))} warm workers ({self.start_method})")
        for idx, overrides in jobs:
            log.info(f"\t#{idx} : {' '.join(filter_overrides(overrides))}")
        if not jobs:
            return []
        pool = self._pool_for(len(jobs))
        try:
            packed = pool.run(jobs)
        except worker_pool.StoppedError as exc:
            if exc.code in (130, 143):  # a stop signal reached a worker: the sweep stops as on Ctrl-C
                from bench.stop_signals import note_stop_signal

                note_stop_signal(exc.code - 128)
                raise KeyboardInterrupt from None
            raise SystemExit(exc.code) from None
        return [worker.unpack_return(p) for p in packed]

    def _workers(self, jobs: int) -> int:
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
        return max(1, min(jobs, cores if self.n_jobs == -1 else self.n_jobs))

    def _pool_for(self, jobs: int) -> worker_pool.WorkerPool:
        """The pool, started at the first batch and kept for the sweeper's next ones (closed at exit)."""
        if self._pool is None:
            state = None
            if self.start_method == "fork":
                before_workers = getattr(self.task_function, "before_workers", None)
                if callable(before_workers):  # what every job loads, loaded once here and inherited
                    before_workers()
                worker.INHERITED[:] = [self.hydra_context, self.config, self.task_function]
            else:
                import cloudpickle

                state = cloudpickle.dumps((self.hydra_context, self.config, self.task_function, Singleton.get_state()))
            meanwhile = getattr(self.task_function, "while_workers", None)
            self._pool = worker_pool.WorkerPool(self._workers(jobs), self.start_method, state, self.stop_grace_s,
                                                meanwhile if callable(meanwhile) else None)
            atexit.register(self._pool.close)  # before multiprocessing's own handler, which would wait for them
        else:
            self._pool.n_workers = max(self._pool.n_workers, self._workers(jobs))
        return self._pool


def resolve_start_method(start_method: str) -> str:
    """``auto`` as ``fork`` where the platform offers it (Linux), else ``spawn``."""
    import multiprocessing

    if start_method != "auto":
        return start_method
    return "fork" if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods() else "spawn"


def check_settings(*, n_jobs: Any, start_method: Any, stop_grace_s: Any) -> None:
    """Raise `ValueError` naming the first setting out of range and what is allowed."""
    import multiprocessing

    if not isinstance(n_jobs, int) or isinstance(n_jobs, bool) or (n_jobs < 1 and n_jobs != -1):
        raise ValueError(f"hydra.launcher.n_jobs: {n_jobs!r} is not allowed; give a number of workers >= 1, "
                         "or -1 for one per core")
    if start_method not in START_METHODS:
        raise ValueError(f"hydra.launcher.start_method: {start_method!r} is not allowed; "
                         f"one of {', '.join(START_METHODS)}")
    if start_method not in ("auto", *multiprocessing.get_all_start_methods()):
        raise ValueError(f"hydra.launcher.start_method: {start_method} is not offered on this platform; "
                         f"one of auto, {', '.join(multiprocessing.get_all_start_methods())}")
    if isinstance(stop_grace_s, bool) or not isinstance(stop_grace_s, int | float) or not 0 <= stop_grace_s <= 600:
        raise ValueError(f"hydra.launcher.stop_grace_s: {stop_grace_s!r} is not allowed; give seconds in [0, 600]")
