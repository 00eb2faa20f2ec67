"""`run_warm_job` gives what Hydra's ``run_job`` gives: the same files, `JobReturn`, HydraConfig and callbacks."""

import shutil
from pathlib import Path

import pytest
from hydra._internal.callbacks import Callbacks
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra._internal.hydra import Hydra
from hydra._internal.utils import create_config_search_path
from hydra.core.global_hydra import GlobalHydra
from hydra.core.hydra_config import HydraConfig
from hydra.core.utils import run_job
from hydra.types import HydraContext, RunMode
from omegaconf import OmegaConf

from bench.config_schema import register_schemas
from bench.project_files import CONF_DIR
from hydra_plugins.lf_bench_launcher.job_runner import config_yaml, run_warm_job
from hydra_plugins.lf_bench_launcher.worker import job_config


class _Recorder:
    """A callback noting what each hook saw."""

    def __init__(self):
        self.seen = []

    def on_job_start(self, config, **kwargs):
        self.seen.append(("start", OmegaConf.to_yaml(config)))

    def on_job_end(self, config, job_return, **kwargs):
        self.seen.append(("end", OmegaConf.to_yaml(config), job_return.status.name))


def _task(cfg):
    """Seed 1 fails; else what the task sees of its config and of HydraConfig."""
    if cfg.seed == 1:
        raise ValueError("seed one fails")
    return OmegaConf.to_yaml(cfg), OmegaConf.to_yaml(HydraConfig.get()), OmegaConf.is_readonly(HydraConfig.get())


@pytest.fixture(scope="module")
def loader():
    register_schemas()
    loader = ConfigLoaderImpl(create_config_search_path(str(CONF_DIR)))
    GlobalHydra.instance().clear()
    Hydra(task_name="bench", config_loader=loader)
    yield loader
    GlobalHydra.instance().clear()


def _outcome(runner, loader, master, overrides):
    """Run job 3 of ``master`` with ``runner``; what it left: files, JobReturn, callbacks' view (folder removed)."""
    recorder = _Recorder()
    callbacks = Callbacks()
    callbacks.callbacks.append(recorder)
    context = HydraContext(config_loader=loader, callbacks=callbacks)
    before = HydraConfig.instance().cfg
    ret = runner(context, _task, job_config(3, overrides, context, master))
    run_dir = ret.hydra_cfg.hydra.runtime.output_dir
    files = {p.name: p.read_text() for p in sorted(Path(run_dir).rglob("*")) if p.is_file()}
    shutil.rmtree(run_dir)
    value = ret._return_value if ret.status.name == "COMPLETED" else repr(ret._return_value)
    returned = (OmegaConf.to_yaml(ret.cfg), OmegaConf.to_yaml(ret.hydra_cfg), ret.overrides, ret.working_dir,
                ret.status, value, ret.task_name)
    return files, returned, recorder.seen, HydraConfig.instance().cfg is before


def _hydra(context, task, config):
    return run_job(hydra_context=context, task_function=task, config=config, job_dir_key="hydra.sweep.dir",
                   job_subdir_key="hydra.sweep.subdir")


@pytest.mark.parametrize("extra", [[], ["hydra.job.chdir=true"], ["hydra.output_subdir=null"],
                                   ["hydra/job_logging=default"], ["+hydra.job.env_set.LF_TEST_ENV=1"]])
@pytest.mark.parametrize("seed", [0, 1])
def test_a_job_leaves_what_hydras_run_job_leaves(loader, tmp_path, extra, seed):
    master = loader.load_configuration(
        "config", ["sim=kinematic", "seed=0,1", f"hydra.sweep.dir={tmp_path / 'sweep'}", *extra], RunMode.MULTIRUN)
    overrides = ["sim=kinematic", f"seed={seed}"]  # the hydra overrides come from the master config
    ours = _outcome(run_warm_job, loader, master, overrides)
    theirs = _outcome(_hydra, loader, master, overrides)
    assert ours == theirs
    assert ("config.yaml" in ours[0]) == ("hydra.output_subdir=null" not in extra)


@pytest.mark.parametrize("choices", [[], ["method=mpc", "conditions=field"], ["sim=pybullet", "method=rrt"],
                                     ["experiment=robustness"], ["scenario=doorway", "planner=prm", "ik=slsqp"],
                                     ["hydra/launcher=warm", "+x='yes'", "+y='1e3'", "+z='é: a, b'"]])
def test_the_yaml_text_is_omegaconfs(loader, choices):
    cfg = loader.load_configuration("config", choices, RunMode.RUN)
    for node in (cfg, cfg.hydra, cfg.hydra.overrides.task, cfg.sim):
        assert config_yaml(node) == OmegaConf.to_yaml(node)
