"""One registry per config group: each choice's settings dataclass and the function that builds it.

A choice's *settings* are a frozen dataclass whose fields are the group's keys (types; no values:
``conf/<group>/<choice>.yaml`` holds them) and whose ``__post_init__`` checks its own ranges,
raising `ConfigError` with the key as the dataclass names it (``samples``, not
``method.samples``). The group's prefix is added once, here, when a registry parses a group.
The same dataclass, made mutable, is the group's schema in Hydra's ConfigStore (`schema_of`),
so a key of the wrong type or a key the choice does not have fails at composition.
"""

from __future__ import annotations

import collections.abc
import dataclasses
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from omegaconf import MISSING

from methods.errors import ConfigError, check_choice

S = TypeVar("S")

#: Types OmegaConf can check; anything else in a settings class becomes Any in its schema.
_CHECKABLE = (int, float, bool, str)


@dataclass(frozen=True)
class NoSettings:
    """The settings of a choice that has no keys but its ``name`` (``sync=stop_and_sync``)."""


@dataclass(frozen=True)
class Choice(Generic[S]):
    """One option of a config group.

    Attributes:
        settings: The frozen settings dataclass (the group's keys for this choice, checked).
        build: Builds the component from the settings and what the harness gives (the period,
            the robots' limits, the arm model, ...); the registry's users call it.
        check: Checks the settings against the rest of the trial (the period, the robots'
            limits) without building anything, raising `ConfigError` with the key unprefixed.
    """

    settings: type[S]
    build: Callable[..., Any]
    check: Callable[..., None] | None = None


class Registry:
    """The choices of one config group, by name.

    Args:
        group: The group's name, the prefix of its keys (``method``).
        choices: Choice name (``png``) -> `Choice`.
    """

    def __init__(self, group: str, choices: Mapping[str, Choice]) -> None:
        self.group = group
        self.choices = dict(choices)

    @property
    def names(self) -> tuple[str, ...]:
        """The choices' names, sorted."""
        return tuple(sorted(self.choices))

    def choice(self, name: str) -> Choice:
        """The choice ``name``; a `ConfigError` on the group's ``name`` key if there is none."""
        return self.choices[under(self.group, lambda: check_choice("name", name, self.names))]

    def parse(self, cfg: Mapping[str, Any], **given: Any) -> Any:
        """The checked settings of the group's mapping ``cfg`` (its ``name`` picks the choice).

        Args:
            cfg: The group's keys (``name`` and the choice's keys).
            **given: What the choice's ``check`` compares the settings with (``dt_s``, ``limits``).

        Raises:
            ConfigError: A key is unknown, missing or out of range; its key is under the group.
        """
        choice = self.choice(cfg.get("name"))

        def parse() -> Any:
            settings = settings_from_mapping(choice.settings, cfg, f"{self.group}={cfg.get('name')}")
            if choice.check is not None:
                choice.check(settings, **given)
            return settings

        return under(self.group, parse)

    def build(self, name: str, settings: Any, **given: Any) -> Any:
        """Build choice ``name``'s component from its parsed ``settings`` and what the harness gives."""
        return under(self.group, lambda: self.choice(name).build(settings, **given))


def settings_from_mapping(cls: type[S], cfg: Mapping[str, Any], where: str) -> S:
    """Construct ``cls`` from a group's mapping: every field from ``cfg``, ``name`` left out.

    Args:
        cls: The settings dataclass.
        cfg: The group's keys.
        where: How the choice is named in messages (``method=png``).

    Raises:
        ConfigError: (key unprefixed) A key ``cls`` does not have, a required key missing, a
            value out of range (from ``cls.__post_init__``).
    """
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in cfg:
        if key != "name" and key not in fields:
            raise ConfigError(str(key), f"is not a key of {where}; allowed: {', '.join(fields) or 'none'}")
    values = {}
    for name, f in fields.items():
        if name in cfg and cfg[name] != "???":
            values[name] = cfg[name]
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError(name, f"is required (conf/ sets it for {where})")
    return cls(**values)


def under(prefix: str, run: Callable[[], Any]) -> Any:
    """Run ``run`` and place any `ConfigError` it raises under the group ``prefix`` (the one boundary)."""
    try:
        return run()
    except ConfigError as exc:
        raise exc.under(prefix) from None


def schema_of(cls: type, name: str | None = None, *, with_name: bool = True) -> type:
    """The ConfigStore schema of a settings dataclass: the same fields, typed, mutable, plus ``name``.

    A field without a default is required (``MISSING``): its value comes from the YAML.
    """
    hints = typing.get_type_hints(cls)
    own_name = "name" in {f.name for f in dataclasses.fields(cls)}  # a choice's settings that carry it
    specs: list[tuple[str, Any, Any]] = [("name", str, field(default=MISSING))] if with_name and not own_name else []
    for f in dataclasses.fields(cls):
        if f.default is not dataclasses.MISSING:
            default = field(default=f.default)
        elif f.default_factory is not dataclasses.MISSING:
            default = field(default_factory=f.default_factory)
        else:
            default = field(default=MISSING)
        specs.append((f.name, checkable(hints.get(f.name, Any)), default))
    return dataclasses.make_dataclass(name or f"{cls.__name__}Schema", specs)


def checkable(hint: Any) -> Any:
    """The hint if OmegaConf can check it (a scalar or a list of scalars, optionally None), else Any."""
    if hint in _CHECKABLE:
        return hint
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    sequences = (list, tuple, collections.abc.Sequence)
    if origin in sequences and args and args[0] in _CHECKABLE and (origin is not tuple or args[1:] in ((), (...,))):
        return list[args[0]]
    if args and type(None) in args:
        rest = [a for a in args if a is not type(None)]
        if len(rest) == 1 and rest[0] in _CHECKABLE:
            return rest[0] | None
    return Any
