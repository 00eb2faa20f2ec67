"""Check the command line's config before Hydra runs anything, so bad input is one line and exit 2.

Hydra reports composition errors (an unknown choice, a value of the wrong type) as several
lines and exit 1; a harness user wants the key and what is allowed. The configs are composed
as Hydra will compose them (the user's ``--config-dir`` and ``hydra.searchpath``, Hydra's own
overrides), and every combination of a sweep's values is composed and checked, so a sweep whose
values are only wrong together fails before its first trial starts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hydra.core.override_parser.types import Override
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from bench.command_line import CommandLine, is_multirun_flag
from bench.config_composer import ConfigComposer, compose_config
from bench.hydra_errors import key_of, one_line
from bench.physical_ranges import check_physical_ranges
from bench.sweep_accounting import BASIC_SWEEPER
from bench.sweep_points import (
    check_no_swept_key_overridden,
    parse_overrides,
    points_to_check,
    sweep_points,
)
from methods.errors import ConfigError

__all__ = ["check_command_line", "compose_config", "multirun_flags"]

#: Subtrees whose keys are optional and checked by their own builder (`hardware.hardware_config`
#: rejects a misspelt per-robot key), so a ``+key`` or ``~key`` there is not refused here.
OPEN_SUBTREES = ("hardware.",)
#: Groups whose ``name`` selects the code that runs: it is chosen with the group, never alone.
IMPLEMENTATION_GROUPS = ("method", "sim", "sync", "ik", "planner")
#: Groups that may be left out (``~experiment``): the primary config's defaults make them optional.
OPTIONAL_GROUPS = ("experiment", "local")
#: Groups whose schema's every key must be set by the chosen file (others are filled by the harness).
REQUIRED_KEYS_GROUPS = ("scenario", "robot")
#: The project's warm-worker launcher (``hydra/launcher=warm``), whose settings are checked here.
WARM_LAUNCHER = "hydra_plugins.lf_bench_launcher."
#: Hydra's settings whose empty value would write into the working directory.
_FOLDER_KEYS = ("hydra.run.dir", "hydra.sweep.dir")
_ABSENT = object()  # what OmegaConf.select returns for a key the config lacks


def multirun_flags(argv: Sequence[str]) -> list[str]:
    """The arguments of ``argv`` that ask Hydra for a multirun: ``-m``, ``--multirun`` or an abbreviation."""
    return [a for a in argv if is_multirun_flag(a)]


def check_command_line(argv: Sequence[str], *, reuse_hydra: bool = False) -> list[str]:
    """Compose and check every point of the command line's sweep; raise `ConfigError` on the first bad one.

    Also rejects what Hydra would accept but the harness cannot use: a sweep without ``-m``, a key
    given again after a sweep of it, a ``+key`` / ``~key`` the harness needs or never reads, and
    values outside their physical range (`bench.physical_ranges`).

    Args:
        argv: The command line's arguments.
        reuse_hydra: Compose with the Hydra that is initialised (``python -m bench``'s, which runs next).

    Returns:
        Warnings (one line each) about choices that will have no effect.
    """
    cl = CommandLine.parse(argv)
    _check_hydra_overrides(cl)
    overrides = cl.task_overrides
    parsed = parse_overrides(overrides)
    with ConfigComposer(cl, reuse_hydra=reuse_hydra) as composer:
        _check_override_kinds(composer, parsed, cl.multirun)
        fixed = [o.input_line for o in parsed if not o.is_sweep_override()]  # all of them without -m
        base = composer.compose_choices(fixed)
        _check_launcher(base)
        params = OmegaConf.to_container(base.hydra.sweeper.params) if base.hydra.sweeper.get("params") else None
        if base.hydra.sweeper.get("_target_") == BASIC_SWEEPER:
            points = sweep_points(params if cl.multirun else None, parsed, composer.group_options)
        else:  # a sweeper that picks its own values (Optuna, Nevergrad): the fixed part is checked
            points = [fixed]
        sims: set[str] = set()
        warnings: list[str] = []
        swept = {o for point in points for o in point} if len(points) > 1 else set()
        for point in points_to_check(points):
            cfg = check_point(composer, point, swept)
            sims.add(str(cfg["sim"]["name"]))
            if cfg["planner"]["name"] != "none" and cfg["scenario"].get("path") is not None:
                planner, scenario = cfg["planner"]["name"], cfg["scenario"]["name"]
                warning = f"planner={planner} has no effect: scenario {scenario} gives its path"
                if warning not in warnings:
                    warnings.append(warning)
        if cl.multirun and base.hydra.sweeper.get("_target_") == BASIC_SWEEPER:
            composer.checked_sweep(points)  # each point checked: Hydra's validation need not compose them again
    if not cl.multirun and params:
        swept = ", ".join(f"{k}={v}" for k, v in params.items())
        preset = next((o.value() for o in parsed if o.key_or_group == "experiment"), "the preset")
        warnings.append(f"experiment={preset} defines a sweep ({swept}); without -m this runs one trial of it")
    hardware = [o for o in overrides if not o.startswith("~") and _key_root(o) == "hardware"]
    if hardware and "hardware" not in sims:
        warnings.append(f"{hardware[0]} has no effect without sim=hardware (this runs sim={', '.join(sorted(sims))})")
    return warnings


def check_point(composer: ConfigComposer, point: Sequence[str], swept: set[str] = frozenset()) -> dict[str, Any]:
    """Compose one trial's config and check it as the trial will; returns it as a plain mapping.

    Args:
        composer: The open composer of the command line.
        point: The trial's overrides (one value each).
        swept: The ``key=value`` texts that vary across the sweep (named in the error line).

    Raises:
        ConfigError: The first problem, its key dotted from the config's root; in a sweep the
            line ends with the point's overrides.
    """
    try:
        cfg = composer.compose_point(point)
        container = resolved(cfg)
        check_physical_ranges(container)
        check_trial(container)
    except ConfigError as exc:
        varying = [o for o in point if o in swept and _varies(o, swept)]
        if varying:
            raise ConfigError(exc.key, f"{exc.problem} (sweep point: {' '.join(varying)})") from None
        raise
    return container


def check_trial(container: Mapping[str, Any]) -> None:
    """Check every group's settings as the trial will read them (nothing built): `ConfigError` on a bad value."""
    from bench.trial_builder import parse_config

    parse_config(container)


def resolved(cfg: DictConfig) -> dict[str, Any]:
    """The config as a plain mapping with every interpolation resolved; a missing or bad value names its key."""
    _check_untyped_groups(cfg)
    try:
        missing = sorted(k for k in OmegaConf.missing_keys(cfg) if k.split(".", 1)[0] in REQUIRED_KEYS_GROUPS)
        if missing:
            key = missing[0]
            group = key.split(".", 1)[0]
            raise ConfigError(key, f"is required: the chosen {group} file must set it (no default is assumed)")
        container = OmegaConf.to_container(cfg, resolve=True)
    except OmegaConfBaseException as exc:
        key = key_of(exc)
        raw = _unresolved(cfg, key)
        problem = one_line(exc).replace("KeyError raised while resolving interpolation: ", "").strip('"')
        where = f"{raw} gives: " if isinstance(raw, str) and "${" in raw else ""
        raise ConfigError(key, f"{where}{problem}") from None
    for group in ("scenario", "planner", "method", "sync", "ik", "sim", "robot"):
        if not isinstance(container.get(group), Mapping):
            kind = type(container.get(group)).__name__
            raise ConfigError(group, f"the chosen {group} file must hold a mapping of keys, not a {kind}")
    return container


def _required_schemas() -> dict[str, type]:
    from bench.config_schema import RobotSchema
    from methods.planning.config_schema import ScenarioSchema

    return {"scenario": ScenarioSchema, "robot": RobotSchema}


def _check_untyped_groups(cfg: DictConfig) -> None:
    """A user's scenario or robot file without ``defaults: [<group>_schema]`` is checked against the schema too."""
    for group, schema in _required_schemas().items():
        node = cfg.get(group)
        if not isinstance(node, DictConfig) or OmegaConf.get_type(node) is schema:
            continue
        try:
            checked = OmegaConf.merge(OmegaConf.structured(schema), node)
            missing = sorted(OmegaConf.missing_keys(checked))
        except OmegaConfBaseException as exc:
            problem = one_line(exc).replace("is not a top-level key", f"is not a key of {group}")
            raise ConfigError(f"{group}.{key_of(exc)}", problem) from None
        if missing:
            raise ConfigError(f"{group}.{missing[0]}", f"is required: the chosen {group} file must set it")


def _unresolved(cfg: DictConfig, key: str) -> object:
    """The value of dotted ``key`` as written (``${oc.env:HOME}``), or None."""
    node: object = OmegaConf.to_container(cfg, resolve=False)
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    return node


def _check_hydra_overrides(cl: CommandLine) -> None:
    """Hydra's own settings: one value each, and no empty output folder."""
    for override in parse_overrides(cl.hydra_overrides):
        if override.is_sweep_override():
            key = override.key_or_group
            hint = ""
            if key.startswith("hydra.sweeper.params."):
                values = override.input_line.split("=", 1)[1]
                hint = f"; sweep it as {key.removeprefix('hydra.sweeper.params.')}={values} with -m"
            raise ConfigError(key, f"Hydra's own settings take one value, not a sweep{hint}")
        if override.key_or_group in _FOLDER_KEYS and not str(override.value()).strip():
            why = "is empty: give a folder (outputs would land in the working directory)"
            raise ConfigError(override.key_or_group, why)


def _check_launcher(base: DictConfig) -> None:
    """``hydra/launcher=warm``: its settings in range (Hydra would only fail when the sweep starts, in a traceback)."""
    launcher = base.hydra.get("launcher")
    if launcher is None or not str(launcher.get("_target_", "")).startswith(WARM_LAUNCHER):
        return
    from hydra_plugins.lf_bench_launcher.warm_launcher import check_settings

    try:
        check_settings(n_jobs=launcher.n_jobs, start_method=launcher.start_method, stop_grace_s=launcher.stop_grace_s)
    except ValueError as exc:
        key, _, problem = str(exc).partition(": ")
        raise ConfigError(key, problem) from None


def _check_override_kinds(composer: ConfigComposer, parsed: Sequence[Override], multirun: bool) -> None:
    """A sweep needs ``-m``; a swept key once; ``+key``/``++key`` a key the config has; ``~key`` nothing required."""
    for ov in parsed:
        if ov.is_sweep_override() and not multirun:
            why = f"is a sweep ({ov.input_line}); run it with -m (--multirun), or give one value"
            raise ConfigError(ov.get_key_element(), why)
    check_no_swept_key_overridden(parsed)
    for ov in parsed:
        key = ov.key_or_group
        group, _, leaf = key.rpartition(".")
        if leaf == "name" and group in IMPLEMENTATION_GROUPS and not ov.is_delete():
            value = ov.input_line.split("=", 1)[1]
            options = ", ".join(composer.group_options(group))
            raise ConfigError(key, f"is set by the {group} choice with its settings: write {group}={value} ({options})")
        if ov.is_delete() and not key.startswith(OPEN_SUBTREES) and key not in OPTIONAL_GROUPS:
            why = f"is required by the trial and cannot be deleted ({ov.input_line}); give a value instead"
            raise ConfigError(key, why)
    for ov in parsed:
        key = ov.key_or_group
        if not (ov.is_add() or ov.is_force_add()) or composer.is_group(key) or key.startswith(OPEN_SUBTREES):
            continue
        others = [o.input_line for o in parsed if o is not ov and not o.is_sweep_override()]
        base = composer.compose(others)
        if OmegaConf.select(base, key, default=_ABSENT) is _ABSENT:
            why = "is not a key of the config ('+' would add it, but nothing reads it); see `python -m bench --cfg job`"
            raise ConfigError(key, why)


def _varies(override: str, swept: set[str]) -> bool:
    """Whether another value of ``override``'s key is in ``swept`` (it is a swept key, not a fixed one)."""
    key = override.split("=", 1)[0]
    return any(o != override and o.split("=", 1)[0] == key for o in swept)


def _key_root(override: str) -> str:
    """The first component of an override's key: ``hardware`` for ``+hardware.robots.robot1.port=x``."""
    return override.lstrip("+").split("=", 1)[0].split(".", 1)[0]
