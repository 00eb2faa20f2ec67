"""One sweep job in a warm worker, as Hydra 1.3's ``run_job`` runs it, with fewer copies of the config.

Hydra's ``run_job`` hands the job's config to `HydraConfig` twice (a masked copy of its ``hydra``
node each time), copies that node once more for the `JobReturn`, and writes the ``.hydra/`` files
with PyYAML's pure-Python emitter. In a warm worker the job's config is its own (composed for
it, handed over once), so `run_warm_job` makes the masked copy once, sets the run folder in it and
in the config, lets the `JobReturn` share it, and writes the same YAML text with libyaml's emitter
(OmegaConf's representers, the same options; ``tests/hydra_plugins/test_job_runner.py`` holds the
files and the `JobReturn` equal to Hydra's). Everything else is Hydra's own sequence: the run folder,
``chdir``, logging, ``env_set``, the callbacks, the task's status. Under another Hydra version the
job goes through Hydra's ``run_job`` unchanged.
"""

from __future__ import annotations

import copy
import functools
import os
from pathlib import Path
from typing import Any

import yaml
from hydra import __version__ as hydra_version
from hydra import version
from hydra.core.hydra_config import HydraConfig
from hydra.core.utils import (
    JobReturn,
    JobRuntime,
    JobStatus,
    _flush_loggers,
    configure_log,
    env_override,
    run_job,
)
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf, open_dict, read_write

#: The Hydra versions whose ``run_job`` `run_warm_job` follows step by step.
SUPPORTED_HYDRA = "1.3."


def run_warm_job(hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> JobReturn:
    """Run one sweep job whose ``config`` nobody else holds; its `JobReturn`, as Hydra's ``run_job`` gives it."""
    if not hydra_version.startswith(SUPPORTED_HYDRA) or hydra_context is None:  # pragma: no cover
        return run_job(hydra_context=hydra_context, task_function=task_function, config=config,
                       job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir")
    callbacks = hydra_context.callbacks
    old_cwd = os.getcwd()
    orig_hydra_cfg = HydraConfig.instance().cfg
    HydraConfig.instance().set_config(config)  # the run folder's interpolations may read it
    output_dir = os.path.join(str(OmegaConf.select(config, "hydra.sweep.dir")),
                              str(OmegaConf.select(config, "hydra.sweep.subdir")))
    hydra_cfg = HydraConfig.instance().cfg
    for node in (config.hydra.runtime, hydra_cfg.hydra.runtime):  # what Hydra's second set_config would give
        with read_write(node), open_dict(node):
            node.output_dir = os.path.abspath(output_dir)
    chdir = None
    try:
        ret = JobReturn()
        task_cfg = copy.deepcopy(config)
        with read_write(task_cfg), open_dict(task_cfg):
            del task_cfg["hydra"]
        ret.cfg = task_cfg
        ret.hydra_cfg = hydra_cfg  # HydraConfig's own copy: read-only, and replaced (not changed) after the job
        overrides = OmegaConf.to_container(config.hydra.overrides.task)
        assert isinstance(overrides, list)
        ret.overrides = overrides
        Path(output_dir).mkdir(parents=True, exist_ok=True)
        chdir = hydra_cfg.hydra.job.chdir
        if chdir is None and version.base_at_least("1.2"):
            chdir = False
        if chdir is None:  # version_base below 1.2: Hydra warns and changes directory
            from hydra._internal.deprecation_warning import deprecation_warning

            deprecation_warning(message="Future Hydra versions will no longer change working directory at job "
                                "runtime by default.", stacklevel=2)
            chdir = True
        if chdir:
            os.chdir(output_dir)
            ret.working_dir = output_dir
        else:
            ret.working_dir = os.getcwd()
        configure_log(config.hydra.job_logging, config.hydra.verbose)
        if config.hydra.output_subdir is not None:
            folder = Path(config.hydra.runtime.output_dir) / Path(config.hydra.output_subdir)
            folder.mkdir(parents=True, exist_ok=True)
            for name, node in (("config.yaml", task_cfg), ("hydra.yaml", hydra_cfg),
                               ("overrides.yaml", config.hydra.overrides.task)):
                (folder / name).write_text(config_yaml(node), encoding="utf-8")
        with env_override(hydra_cfg.hydra.job.env_set):
            callbacks.on_job_start(config=config, task_function=task_function)
            try:
                ret.return_value = task_function(task_cfg)
                ret.status = JobStatus.COMPLETED
            except Exception as exc:  # noqa: BLE001 - Hydra's rule: the job failed, the sweep goes on
                ret.return_value = exc
                ret.status = JobStatus.FAILED
        ret.task_name = JobRuntime.instance().get("name")
        _flush_loggers()
        callbacks.on_job_end(config=config, job_return=ret)
        return ret
    finally:
        HydraConfig.instance().cfg = orig_hydra_cfg
        if chdir:
            os.chdir(old_cwd)


def config_yaml(cfg: Any) -> str:
    """``OmegaConf.to_yaml(cfg)``'s text, emitted by libyaml where PyYAML has it (else by OmegaConf itself)."""
    dumper = _c_dumper()
    if dumper is None:  # pragma: no cover - PyYAML built without libyaml
        return OmegaConf.to_yaml(cfg)
    container = OmegaConf.to_container(cfg, resolve=False, enum_to_str=True)
    return yaml.dump(container, default_flow_style=False, allow_unicode=True, sort_keys=False, Dumper=dumper)


@functools.cache
def _c_dumper() -> Any:
    """The libyaml dumper with OmegaConf's representers (strings that read as bools or numbers are quoted)."""
    from omegaconf._utils import get_omega_conf_dumper

    base = getattr(yaml, "CDumper", None)
    if base is None:
        return None
    omega = get_omega_conf_dumper()
    dumper = type("OmegaConfCDumper", (base,), {})
    for kind, represent in omega.yaml_representers.items():
        dumper.add_representer(kind, represent)
    for kind, represent in omega.yaml_multi_representers.items():
        dumper.add_multi_representer(kind, represent)
    return dumper
