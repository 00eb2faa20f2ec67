"""Compose configs exactly as ``python -m bench`` will: the primary conf, the user's folders, Hydra's overrides.

One `ConfigComposer` serves every point of a sweep (Hydra is initialised once, each defaults list
merged once: `bench.config_loader`); ``python -m bench`` lends it its own Hydra, so that the run
reuses what the check composed. Hydra's errors become one-line `ConfigError`s naming the key
(`bench.hydra_errors`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import yaml
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import HydraException
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException

from bench.command_line import CommandLine
from bench.config_loader import ComposeOnceConfigLoader
from bench.hydra_errors import key_of, locate_key, one_line
from methods.errors import ConfigError


class ConfigComposer:
    """A context manager composing the command line's configs (Hydra initialised while it is open).

    Args:
        command_line: The parsed command line (its folders and Hydra overrides); None for
            the project's ``conf/`` alone.
    """

    def __init__(self, command_line: CommandLine | None = None, *, reuse_hydra: bool = False) -> None:
        self.command_line = command_line or CommandLine.parse([])
        self.reuse_hydra = reuse_hydra
        self._context = None

    def __enter__(self) -> ConfigComposer:
        from bench.config_schema import register_schemas

        register_schemas()
        if self.reuse_hydra and GlobalHydra.instance().is_initialized():
            return self  # `python -m bench`'s own Hydra: its search path has --config-dir already
        self.reuse_hydra = False
        GlobalHydra.instance().clear()
        self._context = initialize_config_dir(config_dir=str(self.command_line.primary_dir), version_base="1.3")
        self._context.__enter__()
        hydra = GlobalHydra.instance().hydra
        hydra.config_loader = ComposeOnceConfigLoader(config_search_path=hydra.config_loader.get_search_path())
        return self

    def __exit__(self, *exc: object) -> None:
        if self._context is not None:
            self._context.__exit__(None, None, None)
            GlobalHydra.instance().clear()

    def compose(self, overrides: Sequence[str], *, with_hydra: bool = False) -> DictConfig:
        """The config of one trial: the command line's Hydra overrides, then ``overrides`` (one value each).

        Args:
            overrides: The trial's overrides (``key=value``, no sweeps).
            with_hydra: Keep Hydra's own node (``cfg.hydra``: the sweep's params, the run folders).

        Raises:
            ConfigError: Hydra or OmegaConf refused the composition (the key and the problem, one line).
        """
        cl = self.command_line
        everything = [*cl.search_path_override(with_config_dir=not self.reuse_hydra), *cl.hydra_overrides, *overrides]
        try:
            return compose(config_name=cl.config_name, overrides=everything, return_hydra_config=with_hydra)
        except (HydraException, OmegaConfBaseException, yaml.YAMLError) as exc:
            raise ConfigError(locate_key(key_of(exc), exc, self.search_dirs()), one_line(exc)) from None

    def compose_point(self, overrides: Sequence[str]) -> DictConfig:
        """As `compose`: the loader merges the defaults list once per set of group choices (`bench.config_loader`)."""
        return self.compose(overrides)

    def compose_choices(self, overrides: Sequence[str]) -> DictConfig:
        """The config of the group choices among ``overrides`` with Hydra's node (``cfg.hydra``).

        The value overrides are left out: they cannot change Hydra's own node (its overrides are
        the command line's ``hydra.*``).
        """
        groups, _ = self._split(overrides)
        return self.compose(groups, with_hydra=True)

    def checked_sweep(self, points: Sequence[Sequence[str]]) -> None:
        """Tell the run's loader that every point of its basic sweep was composed and checked.

        Each point's keys other than the seed were composed together, and its seed value with
        other keys (`bench.sweep_points.points_to_check`); the seed's node is the trial schema's
        integer whatever the choices, so its value composes alike with every one of them. The
        loader then skips Hydra's validation of these jobs (`ComposeOnceConfigLoader.check_sweep_jobs`).
        Only the Hydra that runs next (``reuse_hydra``) is told.
        """
        if not self.reuse_hydra:
            return
        loader = GlobalHydra.instance().hydra.config_loader
        if isinstance(loader, ComposeOnceConfigLoader):
            loader.check_sweep_jobs([list(point) for point in points])

    def _split(self, overrides: Sequence[str]) -> tuple[list[str], list[str]]:
        """(group choices, value overrides), as Hydra tells them apart: a key that names a config group."""
        groups, values = [], []
        for text in overrides:
            key = text.lstrip("+~").split("=", 1)[0].split("@", 1)[0]
            (groups if self.is_group(key) else values).append(text)
        return groups, values

    def search_dirs(self) -> list[Path]:
        """The config folders in Hydra's search order (the primary folder first)."""
        cl = self.command_line
        dirs = [cl.primary_dir]
        if cl.config_dir is not None:
            dirs.append(cl.config_dir)
        for entry in cl.search_path_override()[:1]:
            for item in entry.split("=", 1)[1].strip("[]").split(","):
                text = item.strip().strip("'\"")
                if text.startswith("file://"):
                    path = Path(text[len("file://"):])
                    if path not in dirs:
                        dirs.append(path)
        return dirs

    def group_options(self, group: str) -> list[str]:
        """The options of config group ``group`` (``method`` -> mpc, png, rrt) in every search folder."""
        names = set()
        for folder in self.search_dirs():
            if (folder / group).is_dir():
                names.update(p.stem for p in (folder / group).glob("*.yaml"))
        return sorted(names)

    def is_group(self, name: str) -> bool:
        """Whether ``name`` is a config group (a folder of options) in some search folder."""
        return any((folder / name).is_dir() for folder in self.search_dirs())


def compose_config(overrides: Sequence[str], command_line: CommandLine | None = None) -> DictConfig:
    """Compose the primary config with ``overrides``; Hydra's errors become one-line `ConfigError`s."""
    with ConfigComposer(command_line) as composer:
        return composer.compose(overrides)
