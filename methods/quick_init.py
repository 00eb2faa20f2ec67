"""A faster ``__init__`` for the frozen dataclasses the trial loop builds every period.

A frozen dataclass's generated ``__init__`` stores each field through ``object.__setattr__`` (it
must get past the class's own ``__setattr__``, which refuses); the trial loop builds some twenty
such records a period. `quick_init` replaces that ``__init__`` with one that stores each field
through its slot's own descriptor
(``member_descriptor.__set__``, bound once when the class is decorated): the same parameters,
defaults and default factories, the same attributes, and the class stays frozen (assignment after
construction still raises ``FrozenInstanceError``).

The class must have ``slots=True``. Without slots, the faster route was writing ``self.__dict__``,
and that costs every later read: CPython 3.11 specialises an attribute read on the instance's
inline values, which asking for ``__dict__`` gives up (the README's Architecture section gives the
measured reads), and the loop reads these records far more often than it builds them. Only for plain
frozen slotted dataclasses: no ``__post_init__``, no ``InitVar``, no ``init=False`` or ``kw_only`` fields.
"""

from __future__ import annotations

import dataclasses
from typing import TypeVar

__all__ = ["new_tuple", "quick_init"]

T = TypeVar("T")

#: Stands for "not given" in a parameter whose field has a default factory.
_NOT_GIVEN = object()


def quick_init(cls: type[T]) -> type[T]:
    """Give the frozen slotted dataclass ``cls`` an ``__init__`` that fills its slots directly; return ``cls``.

    Raises:
        TypeError: ``cls`` is not a frozen dataclass with slots, or has what this ``__init__``
            does not do (``__post_init__``, ``InitVar``, ``init=False`` or ``kw_only`` fields).
    """
    params = getattr(cls, "__dataclass_params__", None)
    if params is None or not params.frozen or "__slots__" not in cls.__dict__:
        raise TypeError(f"quick_init needs a frozen dataclass with slots=True, got {cls.__name__}")
    if hasattr(cls, "__post_init__"):
        raise TypeError(f"quick_init does not run __post_init__ ({cls.__name__} has one)")
    fields = dataclasses.fields(cls)
    if any(f.name == "self" for f in fields):
        raise TypeError(f"quick_init needs no field named self ({cls.__name__} has one)")
    if len(fields) != len(cls.__dataclass_fields__) or not all(f.init and not f.kw_only for f in fields):
        raise TypeError(
            f"quick_init needs every field of {cls.__name__} positional in __init__ (no InitVar, init=False, kw_only)"
        )
    # the helper names start with two underscores: a field's cannot (the class body mangles it)
    names: dict[str, object] = {"__quick_not_given": _NOT_GIVEN}
    args, body = [], []
    for f in fields:
        names[f"__quick_set_{f.name}"] = cls.__dict__[f.name].__set__  # the slot's descriptor
        if f.default_factory is not dataclasses.MISSING:
            names[f"__quick_factory_{f.name}"] = f.default_factory
            args.append(f"{f.name}=__quick_not_given")
            body.append(
                f"    __quick_set_{f.name}(self, "
                f"__quick_factory_{f.name}() if {f.name} is __quick_not_given else {f.name})"
            )
            continue
        if f.default is not dataclasses.MISSING:
            names[f"__quick_default_{f.name}"] = f.default
            args.append(f"{f.name}=__quick_default_{f.name}")
        else:
            args.append(f.name)
        body.append(f"    __quick_set_{f.name}(self, {f.name})")
    source = f"def __init__(self, {', '.join(args)}):\n" + "\n".join(body or ["    pass"]) + "\n"
    exec(source, names)  # noqa: S102 - the source is built above from the field names only
    init = names["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__module__ = cls.__module__
    init.__doc__ = cls.__init__.__doc__
    cls.__init__ = init
    return cls


#: Builds a NamedTuple from a tuple of its fields in one C call, without the NamedTuple's Python
#: ``__new__`` (``new_tuple(LinkView, (a, b))``): for the link's messages and views, built every period.
new_tuple = tuple.__new__
