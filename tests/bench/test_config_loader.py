"""`ComposeOnceConfigLoader` composes what Hydra's own loader composes, merging each defaults list once."""

import pytest
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra._internal.hydra import Hydra
from hydra._internal.utils import create_config_search_path
from hydra.core.global_hydra import GlobalHydra
from hydra.types import RunMode
from omegaconf import OmegaConf

from bench.config_loader import ComposeOnceConfigLoader
from bench.config_schema import register_schemas
from bench.project_files import CONF_DIR

#: Command lines of every kind: group choices, values, Hydra's own keys, appends, deletions, presets, errors.
CASES = [
    [], ["sim=kinematic"], ["sim=kinematic", "seed=3"], ["seed=3", "method=mpc", "sim=kinematic"],
    ["method=mpc", "sim=kinematic", "seed=3"], ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
    ["hydra/launcher=warm", "hydra.launcher.n_jobs=2"], ["experiment=paper"], ["~experiment"],
    ["+hardware.robots.robot1.port=x"], ["hydra.mode=RUN"], ["sim=kinematic", "hydra.mode=MULTIRUN"],
    ["hydra.searchpath=[file:///nonexistent]"], ["method.speed_mps=0.2"], ["scenario=doorway", "planner=prm"],
    ["method=png,rrt", "seed=1"], ["seed=range(3)"], ["method=nope"], ["nokey=1"], ["method.speed_mps=abc"],
    ["sim=kinematic", "sim=pybullet"], ["hydra.run.dir=/tmp/x", "reference=exact"],
    # the default's choice named (the same defaults list as none) and a choice that only some files differ by
    ["sim=kinematic", "method=png"], ["sim=kinematic", "method=rrt", "seed=2"], ["conditions=lab", "sim=kinematic"],
    ["sim=kinematic", "hydra.searchpath=[file:///nonexistent]", "method=mpc"],
    # Hydra's runtime bookkeeping given on the command line: Hydra sets it after the overrides
    ["hydra.runtime.choices.method=x", "method=rrt"], ["~hydra.runtime.choices.sim"], ["hydra.runtime.cwd=/x"],
    ["hydra.runtime.config_sources=[]"],
]


def _compose(loader, overrides, mode):
    try:
        cfg = loader.load_configuration("config", list(overrides), mode)
    except Exception as exc:  # noqa: BLE001 - the error must be Hydra's own, the same type and text
        return f"{type(exc).__name__}: {exc}"
    flags = (OmegaConf.is_struct(cfg), OmegaConf.is_readonly(cfg.hydra), OmegaConf.get_type(cfg).__name__)
    return OmegaConf.to_yaml(cfg), flags


@pytest.fixture(scope="module")
def loaders():
    register_schemas()
    path = create_config_search_path(str(CONF_DIR))
    reference, ours = ConfigLoaderImpl(path), ComposeOnceConfigLoader(path)
    GlobalHydra.instance().clear()
    Hydra(task_name="test", config_loader=reference)
    yield reference, ours
    GlobalHydra.instance().clear()


@pytest.mark.parametrize("mode", [RunMode.RUN, RunMode.MULTIRUN])
def test_every_case_composes_as_hydra_composes_it(loaders, mode):
    reference, ours = loaders
    for overrides in CASES:
        assert _compose(ours, overrides, mode) == _compose(reference, overrides, mode), overrides


def test_one_merge_serves_the_check_get_mode_and_run():
    register_schemas()
    loader = ComposeOnceConfigLoader(create_config_search_path(str(CONF_DIR)))
    loader.load_configuration("config", ["sim=kinematic"], RunMode.RUN)  # the pre-check
    loader.load_configuration("config", ["sim=kinematic"], RunMode.MULTIRUN, validate_sweep_overrides=False)
    cfg = loader.load_configuration("config", ["sim=kinematic", "hydra.mode=RUN"], RunMode.RUN)  # Hydra's run
    assert loader.merges == 1 and cfg.sim.name == "kinematic" and cfg.hydra.overrides.hydra == ["hydra.mode=RUN"]
    loader.load_configuration("config", ["seed=4", "sim=kinematic"], RunMode.RUN)  # another seed: no new merge
    assert loader.merges == 1
    loader.load_configuration("config", ["sim=kinematic", "method=rrt"], RunMode.RUN)
    assert loader.merges == 2
    cfg = loader.load_configuration("config", ["sim=kinematic", "method=png"], RunMode.RUN)  # png is the default
    assert loader.merges == 2 and cfg.hydra.runtime.choices.method == "png"


def test_each_file_is_read_once_and_each_composition_gets_its_own_copy():
    register_schemas()
    path = create_config_search_path(str(CONF_DIR))
    loader = ComposeOnceConfigLoader(path)
    first = loader._parse_overrides_and_create_caching_repo("config", ["sim=kinematic"])[1]
    assert first.files is None and not loader._files  # before the first merge: Hydra's own reads
    loader.load_configuration("config", ["sim=kinematic"], RunMode.RUN)
    repos = [loader._parse_overrides_and_create_caching_repo("config", ["sim=kinematic"])[1] for _ in range(2)]
    a, b = (repo.load_config("sim/kinematic") for repo in repos)
    (files,) = loader._files.values()
    assert list(files) == ["config_path=sim/kinematic"]  # read once, kept apart from what is handed out
    stored = files["config_path=sim/kinematic"]
    assert len({id(a), id(b), id(stored)}) == 3 and len({id(a.config), id(b.config), id(stored.config)}) == 3
    assert a.defaults_list[0] is not b.defaults_list[0]  # the composition sets their parents and packages
    hydra = ConfigLoaderImpl(path)._parse_overrides_and_create_caching_repo("config", ["sim=kinematic"])[1]
    theirs = hydra.load_config("sim/kinematic")
    assert (a.defaults_list, a.header, OmegaConf.to_yaml(a.config)) == (
        theirs.defaults_list, theirs.header, OmegaConf.to_yaml(theirs.config))


def test_a_sweep_job_composed_to_validate_is_handed_to_its_launcher_once():
    register_schemas()
    loader = ComposeOnceConfigLoader(create_config_search_path(str(CONF_DIR)))
    master = loader.load_configuration("config", ["sim=kinematic", "seed=0,1"], RunMode.MULTIRUN)
    first = loader.load_sweep_config(master, ["seed=1"])  # the sweeper's validation
    second = loader.load_sweep_config(master, ["seed=1"])  # the launcher's job
    third = loader.load_sweep_config(master, ["seed=1"])
    assert second is first and third is not first and third.seed == 1 == first.seed


def test_a_job_the_pre_check_checked_is_composed_by_its_launcher_only():
    register_schemas()
    loader = ComposeOnceConfigLoader(create_config_search_path(str(CONF_DIR)))
    master = loader.load_configuration("config", ["sim=kinematic", "seed=0,1,2"], RunMode.MULTIRUN)
    loader.check_sweep_jobs([["seed=1"], ["seed=2"]])
    assert loader.load_sweep_config(master, ["seed=1"]) is master  # the sweeper's validation: nothing composed
    job = loader.load_sweep_config(master, ["seed=1"])  # the launcher's (or its forked worker's) request
    again = loader.load_sweep_config(master, ["seed=1"])
    assert job is not master and job.seed == 1 and again is not job and again.seed == 1
    reference = ConfigLoaderImpl(create_config_search_path(str(CONF_DIR)))
    theirs = reference.load_sweep_config(
        reference.load_configuration("config", ["sim=kinematic", "seed=0,1,2"], RunMode.MULTIRUN), ["seed=1"])
    job.hydra.runtime.cwd = theirs.hydra.runtime.cwd
    assert OmegaConf.to_yaml(job) == OmegaConf.to_yaml(theirs)
    unchecked = loader.load_sweep_config(master, ["seed=0"])  # not checked: validated by composing, as before
    assert unchecked is not master and loader.load_sweep_config(master, ["seed=0"]) is unchecked
    sent = loader.__getstate__()  # what joblib's, submitit's, Ray's workers get: they compose every request
    assert not sent["_checked_jobs"] and not sent["_validated"] and not sent["_launched"]


def test_the_pre_check_tells_the_runs_loader_which_jobs_it_checked():
    from bench.command_line import CommandLine
    from bench.config_check import check_command_line
    from bench.config_composer import ConfigComposer

    argv = ["-m", "method=png,rrt", "seed=range(3)", "sim=kinematic"]
    with ConfigComposer(CommandLine.parse([])):  # a Hydra with the compose-once loader, as `python -m bench` has
        loader = GlobalHydra.instance().hydra.config_loader
        check_command_line(argv, reuse_hydra=True)
        points = {(f"method={m}", f"seed={s}", "sim=kinematic") for m in ("png", "rrt") for s in range(3)}
        assert loader._checked_jobs == points
        loader._checked_jobs.clear()
        check_command_line(["sim=kinematic", "seed=3"], reuse_hydra=True)  # not a sweep: nothing to skip
        assert not loader._checked_jobs


def test_choosing_what_a_merge_chose_already_builds_no_defaults_list(monkeypatch):
    import bench.config_loader as config_loader

    built = []
    real = config_loader.create_defaults_list
    monkeypatch.setattr(config_loader, "create_defaults_list", lambda **kw: built.append(kw) or real(**kw))
    register_schemas()
    loader = ComposeOnceConfigLoader(create_config_search_path(str(CONF_DIR)))
    loader.load_configuration("config", ["sim=kinematic"], RunMode.RUN)
    cfg = loader.load_configuration("config", ["method=png", "seed=2", "sim=kinematic"], RunMode.RUN)
    assert len(built) == 1 and cfg.hydra.runtime.choices.method == "png" and cfg.seed == 2
    loader.load_configuration("config", ["method=rrt", "sim=kinematic"], RunMode.RUN)  # another choice: its own
    loader.load_configuration("config", ["method=png"], RunMode.RUN)  # sim=pybullet, the default: not chosen
    assert len(built) == 3
