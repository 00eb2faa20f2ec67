"""One warm worker: runs a sweep's jobs one after another in one process, each as Hydra's launchers run it.

The worker receives ``(job number, overrides)`` over its pipe, composes the job's config with the
sweep's config loader (each defaults list merged once per process, `bench.config_loader`), runs
it as Hydra's ``run_job`` does (`job_runner.run_warm_job`: run folder, ``.hydra/`` files,
callbacks, the task) and sends back the job's result as plain data (`pack_return`): the composed
configs hold schema classes that only a forked process shares, so a `JobReturn` is rebuilt on the
launcher's side (`unpack_return`).
"""

from __future__ import annotations

import os
import pickle
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hydra.core.hydra_config import HydraConfig
from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, JobStatus, setup_globals
from omegaconf import DictConfig, OmegaConf, open_dict

from hydra_plugins.lf_bench_launcher import job_runner

if TYPE_CHECKING:
    from multiprocessing.connection import Connection

#: What a forked worker inherits from the launcher: (hydra_context, config, task_function).
INHERITED: list[Any] = []
#: The message a worker sends when its job ended the process (Ctrl-C, SIGTERM, ``sys.exit``).
STOPPED = "stopped"


class WorkerDiedError(RuntimeError):
    """A worker process ended while it ran a job (a crash of the interpreter, ``kill -9``)."""


def serve(conn: Connection, others: Sequence[Connection], state: bytes | None) -> None:
    """The worker's main loop: run each job received on ``conn`` until ``None``, EOF or a stop.

    Args:
        conn: This worker's end of its pipe to the launcher.
        others: Pipe ends a forked worker inherited and must not hold (so that EOF reaches their owners).
        state: For ``spawn`` / ``forkserver``: the pickled (hydra_context, config, task_function,
            Hydra's singletons); None for ``fork`` (inherited in `INHERITED`).
    """
    for other in others:
        other.close()
    if state is not None:
        import cloudpickle

        hydra_context, config, task_function, singletons = cloudpickle.loads(state)
        Singleton.set_state(singletons)
    else:
        hydra_context, config, task_function = INHERITED
    setup_globals()
    launcher_pid = os.getppid()
    _watch_launcher()
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError, KeyboardInterrupt):  # the launcher is gone, or a stop while idle
            return
        if job is None or os.getppid() != launcher_pid:  # no job starts once nobody waits for its result
            return
        idx, overrides = job
        sweep_config = None
        try:
            sweep_config = job_config(idx, overrides, hydra_context, config)
            ret = job_runner.run_warm_job(hydra_context, task_function, sweep_config)
        except BaseException as exc:  # noqa: BLE001 - SystemExit / KeyboardInterrupt: the job stopped the worker
            code = exc.code if isinstance(exc, SystemExit) else 128 + _last_stop_signal()
            code = code if isinstance(code, int) else 1
            _record_if_unrecorded(sweep_config)
            _send(conn, {"idx": idx, STOPPED: code})
            raise SystemExit(code) from None
        _send(conn, pack_return(idx, ret))


def job_config(idx: int, overrides: Sequence[str], hydra_context: Any, config: DictConfig) -> DictConfig:
    """Job ``idx``'s config, composed from the sweep's as Hydra's basic launcher composes it."""
    sweep_config = hydra_context.config_loader.load_sweep_config(config, list(overrides))
    with open_dict(sweep_config):
        sweep_config.hydra.job.id = idx
        sweep_config.hydra.job.num = idx
    HydraConfig.instance().set_config(sweep_config)
    return sweep_config


def _watch_launcher() -> None:
    """From the start, not from the first trial: a ``kill -9`` of the sweep stops this worker's job safely.

    The harness's watcher (`bench.parent_watch`) sends this process SIGTERM when the sweep's
    process is gone: the running job stops as on Ctrl-C (its outputs, or `_record_if_unrecorded`).
    """
    try:
        from bench.parent_watch import stop_when_parent_dies
    except ImportError:  # pragma: no cover - the launcher outside the harness
        return
    stop_when_parent_dies()


def _last_stop_signal() -> int:
    from bench.stop_signals import last_stop_signal

    return int(last_stop_signal())


def _record_if_unrecorded(sweep_config: DictConfig | None) -> None:
    """A job stopped before its trial wrote anything (in Hydra's ``run_job``, the imports): its metrics and row.

    The sweep's own process does the same after a stop (`bench.sweep_accounting`), but after
    ``kill -9`` of that process nobody else would.
    """
    run_dir = None if sweep_config is None else OmegaConf.select(sweep_config, "hydra.runtime.output_dir")
    if not run_dir or not Path(run_dir).is_dir() or (Path(run_dir) / "metrics.json").exists():
        return
    from bench.deferred_interrupt import deferred_interrupt
    from bench.stop_signals import signal_name
    from bench.sweep_accounting import record_interrupted_run

    reason = f"interrupted ({signal_name(_last_stop_signal())}) before the trial wrote its outputs"
    try:
        with deferred_interrupt():
            record_interrupted_run(Path(run_dir), Path(str(sweep_config.hydra.sweep.dir)), reason, gather=False)
    except Exception:  # noqa: BLE001 - the sweep's process may still account for it
        pass


def pack_return(idx: int, ret: JobReturn) -> dict[str, Any]:
    """A job's `JobReturn` as plain data: configs as containers, a failure as a picklable exception."""
    value = ret._return_value
    if ret.status == JobStatus.FAILED:
        value = _picklable_exception(value)
    elif not _picklable(value):
        value = repr(value)
    return {
        "idx": idx,
        "overrides": list(ret.overrides or []),
        "cfg": _plain(ret.cfg),
        "hydra_cfg": _plain(ret.hydra_cfg),
        "working_dir": ret.working_dir,
        "task_name": ret.task_name,
        "status": ret.status.name,
        "value": value,
    }


def unpack_return(packed: dict[str, Any]) -> JobReturn:
    """The `JobReturn` that `pack_return` packed (its configs built when first read: `PackedJobReturn`)."""
    ret = PackedJobReturn(
        packed.get("cfg"), packed.get("hydra_cfg"),
        overrides=packed["overrides"],
        working_dir=packed.get("working_dir"),
        task_name=packed.get("task_name"),
        status=JobStatus[packed["status"]],
    )
    ret.return_value = packed["value"]
    return ret


class PackedJobReturn(JobReturn):
    """A `JobReturn` whose ``cfg`` and ``hydra_cfg`` are built from their plain containers when first read.

    A sweeper reads a job's status and value; building both configs of every job (milliseconds a
    job) took CPU in the launcher's process that its workers share on a small machine.
    """

    def __init__(self, cfg: Any, hydra_cfg: Any, **fields: Any) -> None:
        self._packed: dict[str, Any] = {}
        self._built: dict[str, Any] = {}
        super().__init__(**fields)  # sets cfg and hydra_cfg to None through the setters
        self._built.clear()
        self._packed.update(cfg=cfg, hydra_cfg=hydra_cfg)

    def _config(self, name: str) -> Any:
        if name not in self._built:
            packed = self._packed.pop(name, None)
            self._built[name] = None if packed is None else OmegaConf.create(packed)
        return self._built[name]

    def _set(self, name: str, value: Any) -> None:
        self._packed.pop(name, None)
        self._built[name] = value

    cfg = property(lambda self: self._config("cfg"), lambda self, value: self._set("cfg", value))
    hydra_cfg = property(lambda self: self._config("hydra_cfg"), lambda self, value: self._set("hydra_cfg", value))


def died_return(idx: int, overrides: Sequence[str], exitcode: int | None) -> dict[str, Any]:
    """The packed result of a job whose worker ended while running it."""
    error = WorkerDiedError(f"the worker running job #{idx} ({' '.join(overrides)}) ended (exit status {exitcode})")
    return {"idx": idx, "overrides": list(overrides), "cfg": None, "hydra_cfg": None, "working_dir": None,
            "task_name": None, "status": JobStatus.FAILED.name, "value": error}


def _send(conn: Connection, message: dict[str, Any]) -> None:
    try:
        conn.send(message)
    except (BrokenPipeError, EOFError, OSError):  # the launcher is gone: nobody waits for this result
        pass


def _plain(cfg: DictConfig | None) -> Any:
    return None if cfg is None else OmegaConf.to_container(cfg, resolve=False)


def _picklable(value: Any) -> bool:
    try:
        pickle.dumps(value)
    except Exception:  # noqa: BLE001 - any pickling failure means "send its text instead"
        return False
    return True


def _picklable_exception(exc: Any) -> BaseException:
    if isinstance(exc, BaseException) and _picklable(exc):
        return exc
    return RuntimeError(f"{type(exc).__name__}: {exc}")
