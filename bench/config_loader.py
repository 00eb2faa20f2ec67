"""Hydra's config loader, composing each defaults list once per process and reusing it.

Hydra composes a config in two steps: the defaults list (which files, from the group choices)
merged into one config, then the value overrides (``key=value``) applied in order. The first step
is nearly all the cost (0.15-0.3 s: reading and merging every YAML file and schema) and Hydra
repeats it at every request: the project's pre-check, ``get_mode``, ``run``, and in a sweep the
sweeper's ``validate_batch_is_legal`` and the launcher once per job. `ComposeOnceConfigLoader`
keeps the merged config of each set of group choices and does only the second step per request,
on a copy, with Hydra's own functions. From the second merge on, each config file is read once (every
merge gets its own deep copy of it, as a fresh read would give), and choices that give the same
defaults list (``method=png`` where png is the default) share one merge. Its results equal
Hydra's (``tests/bench/test_config_loader.py`` holds them equal over a corpus of command lines,
errors included).

Where Hydra's internals are not the ones this was written against (another minor version), the
loader composes in full as Hydra does.
"""

from __future__ import annotations

import copy
import dataclasses
import os
from dataclasses import dataclass
from typing import Any

from hydra import __version__ as hydra_version
from hydra import version
from hydra._internal.config_loader_impl import ConfigLoaderImpl, get_overrides_dirname
from hydra._internal.config_repository import CachingConfigRepository
from hydra._internal.defaults_list import create_defaults_list
from hydra.conf import ConfigSourceInfo
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from hydra.core.utils import JobRuntime
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf, open_dict, read_write

__all__ = ["ComposeOnceConfigLoader"]

#: The Hydra versions whose ``_load_configuration_impl`` this loader follows step by step.
SUPPORTED_HYDRA = "1.3."


@dataclass(frozen=True)
class _Merged:
    """One merged defaults list: the config before the value overrides, the choices, the search path."""

    cfg: DictConfig
    known_choices: dict[str, Any]
    sources: list[Any]
    ready: DictConfig  #: ``cfg`` with ``hydra.runtime``'s choices and config sources set as Hydra sets them

    @staticmethod
    def of(cfg: DictConfig, known_choices: dict[str, Any], sources: list[Any]) -> _Merged:
        """The merge ``cfg`` and its `ready` copy."""
        ready = copy.deepcopy(cfg)
        with read_write(ready.hydra), open_dict(ready.hydra):
            ready.hydra.runtime.choices.update(known_choices)
            ready.hydra.runtime.config_sources = _config_sources(sources)
        return _Merged(cfg, known_choices, sources, ready)


def _config_sources(sources: list[Any]) -> list[ConfigSourceInfo]:
    return [ConfigSourceInfo(path=s.path, schema=s.scheme(), provider=s.provider) for s in sources]


class ComposeOnceConfigLoader(ConfigLoaderImpl):
    """A `ConfigLoaderImpl` that merges each distinct defaults list once (see the module's docstring)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._merged: dict[tuple, _Merged] = {}
        self._lookups: dict[tuple, Any] = {}  # per search path: Hydra's repository, for group_exists
        self._sweep_jobs: dict[tuple, DictConfig] = {}  # composed once, handed over once (load_sweep_config)
        self._checked_jobs: set[tuple[str, ...]] = set()  # sweep jobs the pre-check composed and checked
        self._validated: set[tuple] = set()  # checked jobs whose validation request composed nothing
        self._noted_pid: int | None = None  # the process that noted the checked jobs
        self._launched: set[tuple] = set()  # checked jobs composed for their launcher: later requests compose
        self._files: dict[tuple, dict[str, Any]] = {}  # per search path: each file as loaded, never handed out
        self._composed: dict[tuple, DictConfig] = {}  # per defaults list: its merged config
        self.merges = 0  #: how many defaults lists were merged (the expensive step), for tests and benchmarks

    def check_sweep_jobs(self, points: list[list[str]]) -> None:
        """Note the sweep jobs (overrides as Hydra's basic sweeper gives them) the pre-check composed and checked.

        Hydra's basic sweeper composes every job to validate its batch before the launcher runs it
        (`load_sweep_config`): for these jobs that first request composes nothing, and the job is
        composed where its launcher runs it (a warm launcher's worker, in parallel with the others).
        """
        self._checked_jobs.update(tuple(point) for point in points)
        self._noted_pid = os.getpid()  # the sweeper's process: a forked worker's requests always compose

    def load_sweep_config(self, master_config: DictConfig, sweep_overrides: list[str]) -> DictConfig:
        """A sweep job's config; the second request for the same job gets the first one's composition.

        Hydra's sweeper composes every job once to validate the batch (and drops the result), then
        the launcher composes it again to run it: the config is handed over once instead (also to
        a forked worker, which inherits it). A third request composes afresh. For a job the
        pre-check composed and checked (`check_sweep_jobs`), the first request, the validation's, is
        answered with ``master_config`` (the basic sweeper drops it) and the launcher's composes. That
        holds only in the process that noted the jobs: a forked worker, which only launches (also the
        jobs of later batches, with ``hydra.sweeper.max_batch_size``), always composes.
        """
        key = (id(master_config), tuple(sweep_overrides))
        handed = self._sweep_jobs.pop(key, None)
        if handed is not None:
            return handed
        if os.getpid() == self._noted_pid:  # where the sweeper validates (a worker only ever launches)
            if key in self._validated:  # the launcher's request for a checked job: composed here, once
                self._validated.discard(key)
                self._launched.add(key)
                return super().load_sweep_config(master_config, sweep_overrides)
            if tuple(sweep_overrides) in self._checked_jobs and key not in self._launched:  # the validation
                self._validated.add(key)
                return master_config
        cfg = super().load_sweep_config(master_config, sweep_overrides)
        self._sweep_jobs[key] = cfg
        return cfg

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        # a pickled loader (joblib, submitit, Ray workers) starts empty: small to send
        state["_merged"], state["_lookups"], state["_sweep_jobs"] = {}, {}, {}
        state["_files"], state["_composed"] = {}, {}
        state["_checked_jobs"], state["_validated"], state["_launched"] = set(), set(), set()  # composed where run
        state["_noted_pid"] = None
        return state

    def _parse_overrides_and_create_caching_repo(
        self, config_name: str | None, overrides: list[str]
    ) -> tuple[list[Override], CachingConfigRepository]:
        """Hydra's parse and fresh repository; after the first merge, its files come from `_files`.

        The first merge reads its files as Hydra does (a single run merges once: nothing to share).
        """
        parsed = OverridesParser.create().parse_overrides(overrides=overrides)
        repo = _SharedFilesRepository(self.repository)
        self._process_config_searchpath(config_name, parsed, repo)  # the primary config: loaded as Hydra loads it
        if self.merges:
            sources = tuple((s.provider, s.path, s.scheme()) for s in repo.get_sources())
            repo.files = self._files.setdefault(sources, {})
        return parsed, repo

    def _load_configuration_impl(
        self,
        config_name: str | None,
        overrides: list[str],
        run_mode: RunMode,
        from_shell: bool = True,
        validate_sweep_overrides: bool = True,
    ) -> DictConfig:
        if not hydra_version.startswith(SUPPORTED_HYDRA):  # pragma: no cover - another Hydra: compose in full
            return super()._load_configuration_impl(config_name, overrides, run_mode, from_shell,
                                                    validate_sweep_overrides)
        self.ensure_main_config_source_available()
        parsed = OverridesParser.create().parse_overrides(overrides=overrides)
        fresh = None
        lookup = self._lookups.get((config_name, _searchpath_key(parsed)))
        if lookup is None:  # the first request with this search path: Hydra's repository, kept for lookups
            parsed, lookup = self._parse_overrides_and_create_caching_repo(config_name, overrides)
            self._lookups[(config_name, _searchpath_key(parsed))] = fresh = lookup
        if validate_sweep_overrides:
            self.validate_sweep_overrides_legal(overrides=parsed, run_mode=run_mode, from_shell=from_shell)
        skip_missing = run_mode == RunMode.MULTIRUN
        groups, values = _split(parsed, lookup)
        key = (config_name, _searchpath_key(parsed), _choices_key(groups))
        # A composition that skipped no missing choice equals the one that may skip them.
        merged = self._merged.get((*key, skip_missing)) or (self._merged.get((*key, False)) if skip_missing else None)
        if merged is None:  # choosing what a merge has chosen already (method=png, png the default): that merge
            merged = self._merged_with_same_choices(key, groups, skip_missing)
            if merged is not None:
                self._merged[(*key, skip_missing)] = merged
        if merged is None:  # composed in a fresh repository, as Hydra does (its cache holds nodes the merge takes)
            repo = fresh or self._parse_overrides_and_create_caching_repo(config_name, overrides)[1]
            defaults = create_defaults_list(repo=repo, config_name=config_name, overrides_list=parsed,
                                            prepend_hydra=True, skip_missing=skip_missing)
            # other choices giving the same defaults list (a choice of the default itself): the same merge
            same = (config_name, _searchpath_key(parsed), tuple(dataclasses.astuple(d) for d in defaults.defaults))
            cfg = self._composed.get(same)
            if cfg is None:
                cfg = self._composed[same] = self._compose_config_from_defaults_list(defaults=defaults.defaults,
                                                                                     repo=repo)
                self.merges += 1
            merged = _Merged.of(cfg, dict(defaults.overrides.known_choices), list(repo.get_sources()))
            self._merged[(*key, skip_missing)] = merged
        # Hydra sets the choices and config sources after the value overrides: where an override may
        # touch them, from the merge as it is (an override of them fails, or is overwritten, as in Hydra)
        again = any(o.key_or_group in ("hydra", "hydra.runtime") or o.key_or_group.startswith("hydra.runtime.")
                    for o in values)
        return self._finish(copy.deepcopy(merged.cfg if again else merged.ready), merged, parsed, values,
                            config_name, again)

    def _merged_with_same_choices(self, key: tuple, groups: list[Override], skip_missing: bool) -> _Merged | None:
        """A merge whose choices ``groups`` only repeat: the same defaults list, without building it again.

        ``groups`` must hold the other merge's choices, deletions and appends, plus plain choices
        (``group=option``) that name the option that merge chose already (its known choices).
        """
        config_name, searchpath, (chosen, deleted, appended) = key
        lines = {o.get_key_element(): o for o in groups}
        for (name, path, (their_chosen, their_deleted, their_appended), skipped), merged in self._merged.items():
            if (name, path, their_deleted, their_appended) != (config_name, searchpath, deleted, appended):
                continue
            if skipped and not skip_missing:  # a merge that skipped missing choices serves only its like
                continue
            ours, theirs = dict(chosen), dict(their_chosen)
            if any(ours.get(group) != line for group, line in theirs.items()):  # each of their choices is ours too
                continue
            extra = [group for group in ours if group not in theirs]
            if all(_repeats(lines[group], merged.known_choices) for group in extra):
                return merged
        return None

    def _finish(self, cfg: DictConfig, merged: _Merged, parsed: list[Override], values: list[Override],
                config_name: str | None, again: bool) -> DictConfig:
        """The second step, as Hydra 1.3 does it: struct mode, the value overrides, the ``hydra`` bookkeeping.

        ``again``: ``cfg`` is the merge as it is, not its `_Merged.ready` copy (set choices and sources here).
        """
        OmegaConf.set_struct(cfg, True)
        OmegaConf.set_readonly(cfg.hydra, False)
        ConfigLoaderImpl._apply_overrides_to_config(values, cfg)
        task = []
        for override in parsed:
            if override.is_hydra_override():
                cfg.hydra.overrides.hydra.append(override.input_line)
            else:
                cfg.hydra.overrides.task.append(override.input_line)
                task.append(override)
        with open_dict(cfg.hydra):
            if again:
                cfg.hydra.runtime.choices.update(merged.known_choices)
            for name in cfg.hydra.job.env_copy:
                cfg.hydra.job.env_set[name] = os.environ[name]
        cfg.hydra.runtime.version = hydra_version
        cfg.hydra.runtime.version_base = version.getbase()
        cfg.hydra.runtime.cwd = os.getcwd()
        if again:
            cfg.hydra.runtime.config_sources = _config_sources(merged.sources)
        if "name" not in cfg.hydra.job:
            cfg.hydra.job.name = JobRuntime().get("name")
        dirname = cfg.hydra.job.config.override_dirname
        cfg.hydra.job.override_dirname = get_overrides_dirname(
            overrides=task, kv_sep=dirname.kv_sep, item_sep=dirname.item_sep, exclude_keys=dirname.exclude_keys)
        cfg.hydra.job.config_name = config_name
        return cfg


class _SharedFilesRepository(CachingConfigRepository):
    """Hydra's caching repository for one composition, taking each file from a store shared by compositions.

    Once `files` is set (after the search path is known), a file is loaded once per process and
    search path; each composition gets its own deep copy of it, which is what loading it again
    would give (the composition alters what it loads: defaults' parents, package headers).
    """

    def __init__(self, delegate: Any) -> None:
        super().__init__(delegate)
        self.files: dict[str, Any] | None = None

    def load_config(self, config_path: str) -> Any:
        key = f"config_path={config_path}"
        if self.files is None or key in self.cache:
            return super().load_config(config_path)
        if key not in self.files:
            self.files[key] = self.delegate.load_config(config_path=config_path)
        self.cache[key] = copy.deepcopy(self.files[key])
        return self.cache[key]


def _split(parsed: list[Override], repo: Any) -> tuple[list[Override], list[Override]]:
    """(group choices, value overrides) as Hydra's defaults list tells them apart; sweeps are in neither."""
    groups, values = [], []
    for override in parsed:
        if override.is_sweep_override():
            continue
        is_value = isinstance(override.value(), dict) or not repo.group_exists(override.key_or_group)
        (values if is_value else groups).append(override)
    return groups, values


def _repeats(override: Override, known_choices: dict[str, Any]) -> bool:
    """Whether ``override`` is a plain ``group=option`` choosing what ``known_choices`` holds for its group."""
    if override.is_delete() or override.is_add() or override.is_force_add() or override.package:
        return False
    value = override.value()
    return isinstance(value, str) and known_choices.get(override.get_key_element()) == value


def _choices_key(groups: list[Override]) -> tuple:
    """What decides the defaults list: the last choice per group, the deletions, the appends in order."""
    chosen: dict[str, str] = {}
    deleted: dict[str, str] = {}
    appended: list[str] = []
    for override in groups:
        line = str(override.input_line)
        if override.is_delete():
            deleted[override.get_key_element()] = line
        elif override.is_add() or override.is_force_add():
            appended.append(line)
        else:
            chosen[override.get_key_element()] = line
    return tuple(sorted(chosen.items())), tuple(sorted(deleted.items())), tuple(appended)


def _searchpath_key(parsed: list[Override]) -> str | None:
    """The command line's ``hydra.searchpath`` (the first one, as Hydra reads it): it changes which files exist."""
    return next((str(o.input_line) for o in parsed if o.get_key_element() == "hydra.searchpath"), None)
