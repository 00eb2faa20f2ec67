"""The warm launcher on a tiny Hydra app: results in order, a failing job a result, a dead worker replaced."""

import os
import threading
import time

import pytest
from hydra import compose, initialize_config_dir
from hydra._internal.callbacks import Callbacks
from hydra.core.utils import JobStatus
from hydra.types import HydraContext, RunMode
from omegaconf import open_dict

from hydra_plugins.lf_bench_launcher import worker
from hydra_plugins.lf_bench_launcher.warm_launcher import WarmLauncher, check_settings

#: What `_before_workers` loaded, in the launcher's process (and, forked, in its workers).
LOADED = []
#: Where `_while_workers` ran: (process, thread), in the launcher's process only.
MEANWHILE = []


def _task(cfg):
    """x=2: the worker process dies; x=3: the task raises; else returns 10 x, the worker's pid, what it inherited."""
    if cfg.x == 2:
        os._exit(3)
    if cfg.x == 3:
        raise ValueError("job three fails")
    return cfg.x * 10, os.getpid(), list(LOADED), list(MEANWHILE)


def _before_workers():
    LOADED.append(os.getpid())


def _while_workers():
    time.sleep(0.3)  # longer than the jobs: the launcher waits for it before it returns
    MEANWHILE.append((os.getpid(), threading.current_thread().name))


_task.before_workers = _before_workers
_task.while_workers = _while_workers


@pytest.fixture(params=["fork"])
def launcher(tmp_path, request):
    MEANWHILE.clear()
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "config.yaml").write_text("x: 0\n")
    with initialize_config_dir(config_dir=str(tmp_path / "conf"), version_base="1.3"):
        from hydra.core.global_hydra import GlobalHydra

        cfg = compose("config", overrides=[f"hydra.sweep.dir={tmp_path / 'sweep'}"], return_hydra_config=True)
        with open_dict(cfg):
            cfg.hydra.mode = RunMode.MULTIRUN
            cfg.hydra.job.config_name = "config"
        launcher = WarmLauncher(n_jobs=2, start_method=request.param, stop_grace_s=5)
        context = HydraContext(config_loader=GlobalHydra.instance().config_loader(), callbacks=Callbacks(cfg))
        launcher.setup(hydra_context=context, task_function=_task, config=cfg)
        yield launcher
        if launcher._pool is not None:
            launcher._pool.close()


@pytest.mark.parametrize("launcher", ["fork", "spawn"], indirect=True)
def test_jobs_run_on_two_warm_workers_and_return_in_order(launcher, tmp_path):
    rets = launcher.launch([["x=1"], ["x=4"], ["x=5"], ["x=6"], ["x=7"]], initial_job_idx=0)
    assert [r.return_value[0] for r in rets] == [10, 40, 50, 60, 70]
    pids = {r.return_value[1] for r in rets}
    assert len(pids) == 2 and os.getpid() not in pids  # two workers, each ran several jobs
    assert [r.overrides for r in rets] == [["x=1"], ["x=4"], ["x=5"], ["x=6"], ["x=7"]]
    assert [r.cfg.x for r in rets] == [1, 4, 5, 6, 7] and "hydra" not in rets[0].cfg  # built when read
    assert [r.hydra_cfg.hydra.job.num for r in rets] == [0, 1, 2, 3, 4]
    assert rets[2].hydra_cfg.hydra.runtime.output_dir == str(tmp_path / "sweep" / "2")
    assert all((tmp_path / "sweep" / str(i) / ".hydra" / "config.yaml").is_file() for i in range(5))
    again = launcher.launch([["x=8"]], initial_job_idx=5)  # a sweeper's next batch: the same warm workers
    assert again[0].return_value[1] in pids
    if launcher.start_method == "fork":  # loaded once, before the workers started, and inherited by each
        assert LOADED == [os.getpid()] and all(r.return_value[2] == LOADED for r in [*rets, *again])
    else:  # spawned workers inherit nothing: the task loads what it needs itself
        assert not LOADED and all(r.return_value[2] == [] for r in rets)
    # the launcher's own work, once, in a thread of its process while the workers ran (they never see it)
    assert MEANWHILE == [(os.getpid(), "warm-launcher-meanwhile")]
    assert all(r.return_value[3] == [] for r in [*rets, *again])
    LOADED.clear()
    MEANWHILE.clear()


def test_a_failing_job_and_a_dead_worker_are_results_and_the_rest_runs(launcher):
    rets = launcher.launch([["x=1"], ["x=2"], ["x=3"], ["x=4"], ["x=5"]], initial_job_idx=0)
    assert rets[0].return_value[0] == 10 and rets[3].return_value[0] == 40 and rets[4].return_value[0] == 50
    assert rets[1].status == JobStatus.FAILED and isinstance(rets[1]._return_value, worker.WorkerDiedError)
    assert "exit status 3" in str(rets[1]._return_value)
    assert rets[2].status == JobStatus.FAILED and isinstance(rets[2]._return_value, ValueError)
    with pytest.raises(ValueError, match="job three fails"):
        rets[2].return_value  # noqa: B018 - Hydra's sweepers read it so; a failed job raises its error


@pytest.mark.parametrize(("settings", "key"), [
    ({"n_jobs": 0}, "hydra.launcher.n_jobs"),
    ({"n_jobs": -2}, "hydra.launcher.n_jobs"),
    ({"start_method": "threads"}, "hydra.launcher.start_method"),
    ({"stop_grace_s": -1.0}, "hydra.launcher.stop_grace_s"),
])
def test_a_bad_setting_names_its_key(settings, key):
    with pytest.raises(ValueError, match=f"^{key}: .* allowed"):
        check_settings(**({"n_jobs": -1, "start_method": "auto", "stop_grace_s": 1.0} | settings))
