"""The parts of a ``python -m bench`` command line that decide which configs are composed.

Hydra reads its own flags (``--config-dir``, ``--config-name``, ``-m``) before the overrides; the
pre-check (`bench.config_check`) must compose exactly what Hydra will, so it reads them the same
way here: a user's config folder (``--config-dir DIR``, ``hydra.searchpath=[...]``) is searched
after the project's ``conf/``, as Hydra does.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from bench.project_files import CONF_DIR
from methods.errors import ConfigError

#: Hydra's flags that take a value (long and short spelling).
_VALUE_FLAGS = {
    "--config-dir": "config_dir", "-cd": "config_dir",
    "--config-name": "config_name", "-cn": "config_name",
    "--config-path": "config_path", "-cp": "config_path",
    "--experimental-rerun": "rerun",
    "--package": "package", "-p": "package",
    "--cfg": "cfg", "-c": "cfg",
}
#: ``--info`` takes an optional value, one of these.
_INFO_VALUES = ("all", "config", "defaults", "defaults-tree", "plugins", "searchpath")
#: Hydra's flags that run something other than a trial (the pre-check stays out of their way).
INFO_FLAGS = ("--help", "-h", "--hydra-help", "--info", "-i", "--cfg", "-c", "--shell-completion", "-sc",
              "--resolve")
#: Where `bench/__main__.py` lives: Hydra resolves a relative ``--config-path`` from there.
_MAIN_DIR = Path(__file__).resolve().parent


@dataclass(frozen=True)
class CommandLine:
    """What a command line asks Hydra to compose.

    Attributes:
        overrides: Every ``key=value`` argument in order (the trial's and Hydra's own ``hydra.*``).
        primary_dir: The folder holding the primary config (``conf/`` unless ``--config-path``).
        config_name: The primary config's name (``config`` unless ``--config-name``).
        config_dir: The user's extra config folder (``--config-dir``), absolute, or None.
        multirun: Whether Hydra runs a sweep (``-m``, ``--multirun`` or ``hydra.mode=MULTIRUN``).
        info: Whether a flag asks Hydra for help or the composed config instead of a run.
        flags: Hydra's flags with their values, in order (``-m``, ``--config-dir``, ``DIR``).
    """

    overrides: tuple[str, ...]
    primary_dir: Path
    config_name: str
    config_dir: Path | None
    multirun: bool
    info: bool
    flags: tuple[str, ...] = ()

    @staticmethod
    def parse(argv: Sequence[str]) -> CommandLine:
        """Read ``argv`` as Hydra's argument parser would.

        Raises:
            ConfigError: ``--config-dir`` / ``--config-path`` names no folder, or a flag lacks its value.
        """
        values: dict[str, str] = {}
        overrides: list[str] = []
        flags: list[str] = []
        multirun = info = False
        args = list(argv)
        i = 0
        while i < len(args):
            arg = args[i]
            flag, eq, inline = arg.partition("=")
            if flag in _VALUE_FLAGS and arg.startswith("-"):
                info = info or _VALUE_FLAGS[flag] == "cfg"
                if eq:
                    values[_VALUE_FLAGS[flag]] = inline
                    flags.append(arg)
                elif i + 1 < len(args):
                    values[_VALUE_FLAGS[flag]] = args[i + 1]
                    flags += [arg, args[i + 1]]
                    i += 1
                else:
                    raise ConfigError(flag, "needs a value (a folder or a name)")
            elif is_multirun_flag(arg):
                multirun = True
                flags.append(arg)
            elif arg in INFO_FLAGS:
                info = True
                flags.append(arg)
                if arg in ("--info", "-i") and i + 1 < len(args) and args[i + 1] in _INFO_VALUES:
                    flags.append(args[i + 1])
                    i += 1
            elif arg.startswith("-") and "=" not in arg:
                flags.append(arg)  # another Hydra flag (--run); Hydra itself refuses unknown ones
            else:
                overrides.append(arg)
            i += 1
        multirun = multirun or any(o.replace(" ", "") == "hydra.mode=MULTIRUN" for o in overrides)
        return CommandLine(
            overrides=tuple(overrides),
            primary_dir=_primary_dir(values.get("config_path")),
            config_name=values.get("config_name", "config"),
            config_dir=_config_dir(values.get("config_dir")),
            multirun=multirun,
            info=info,
            flags=tuple(flags),
        )

    @property
    def task_overrides(self) -> list[str]:
        """The overrides of the trial's config (``hydra.*`` and ``hydra/...`` left out)."""
        return [o for o in self.overrides if not is_hydra_override(o)]

    @property
    def hydra_overrides(self) -> list[str]:
        """Hydra's own overrides, except ``hydra.searchpath`` (see `search_path_override`)."""
        return [o for o in self.overrides if is_hydra_override(o) and _key(o) != "hydra.searchpath"]

    def search_path_override(self, *, with_config_dir: bool = True) -> list[str]:
        """The one ``hydra.searchpath=[...]`` override that adds ``--config-dir`` and the user's search path.

        Hydra puts ``--config-dir`` before the command line's ``hydra.searchpath`` entries, all
        after the primary config's folder. ``with_config_dir=False``: for a Hydra whose search path
        has ``--config-dir`` already, the user's own override as given.
        """
        user = [o for o in self.overrides if _key(o) == "hydra.searchpath"]
        if not with_config_dir:
            return user
        entries: list[str] = []
        if self.config_dir is not None:
            entries.append(_quoted(f"file://{self.config_dir}"))
        if user:
            text = user[-1].split("=", 1)[1].strip()
            if not (text.startswith("[") and text.endswith("]")):
                raise ConfigError("hydra.searchpath", f"must be a list such as [file:///path/to/conf], got {text!r}")
            inner = text[1:-1].strip()
            if inner:
                entries.append(inner)
        return [f"hydra.searchpath=[{','.join(entries)}]"] if entries else []

    def argv_for_hydra(self) -> list[str]:
        """The flags, then the overrides: Hydra's parser takes no flag (``-m``, ``--config-dir``) after an override."""
        return [*self.flags, *self.overrides]


def is_multirun_flag(arg: str) -> bool:
    """``-m``, ``--multirun`` or an abbreviation of it (``--multi``)."""
    return arg == "-m" or (len(arg) >= 3 and "--multirun".startswith(arg))


def is_hydra_override(override: str) -> bool:
    """Whether an override sets Hydra's own config (``hydra.run.dir=...``, ``hydra/launcher=joblib``)."""
    key = _key(override)
    return key == "hydra" or key.startswith(("hydra.", "hydra/"))


def _key(override: str) -> str:
    return override.lstrip("+~").split("=", 1)[0].strip()


def _quoted(text: str) -> str:
    return "'" + text.replace("\\", "\\\\").replace("'", "\\'") + "'"


def _config_dir(value: str | None) -> Path | None:
    if value is None:
        return None
    path = Path(os.path.abspath(os.path.expanduser(value)))
    if not path.is_dir():
        why = "is not a folder" if path.exists() else "does not exist"
        raise ConfigError(
            "--config-dir", f"{path} {why}; give a folder holding your own config groups (scenario/, robot/, ...)"
        )
    return path


def _primary_dir(value: str | None) -> Path:
    if value is None:
        return CONF_DIR
    path = Path(os.path.expanduser(value))
    path = path if path.is_absolute() else (_MAIN_DIR / path)
    if not path.is_dir():
        raise ConfigError("--config-path", f"{path} does not exist; give the folder holding the primary config")
    return path.resolve()
