"""What the optional compiled kernels share: the ``LF_*_KERNEL`` choice and the built module's check.

Each kernel (``methods.ik._sqp_kernel``, ``methods.mpc._slq_kernel``) has a Python twin with
the same iterates; an environment variable chooses ``auto`` (the kernel where it is built from
the source beside it), ``compiled`` or ``python``. The module carries the SHA-256 of the source
it was built from (``SOURCE_SHA256``), so a module built from another source is refused.
"""

from __future__ import annotations

import hashlib
import importlib
import os
from pathlib import Path

from methods.errors import ConfigError

#: The values of each kernel's variable.
PATHS = ("auto", "compiled", "python")


def path_choice(variable: str) -> str:
    """``variable``'s value (``auto`` when unset or empty), lower-cased.

    Raises:
        ConfigError: (key ``variable``) Not one of `PATHS`.
    """
    choice = os.environ.get(variable, "auto").strip().lower() or "auto"
    if choice not in PATHS:
        raise ConfigError(variable, f"is {choice!r}; allowed: {', '.join(PATHS)}")
    return choice


def build_problem(module: str, source: Path) -> str | None:
    """What keeps the compiled ``module`` from running here, in a few words (None: nothing).

    ``"not built"`` when it does not import; ``"stale (...)"`` when ``source`` is there (a source
    checkout) and its SHA-256 is not the one the module was built from.
    """
    try:
        compiled = importlib.import_module(module)
    except ImportError:
        return "not built"
    if source.is_file() and hashlib.sha256(source.read_bytes()).hexdigest() != compiled.SOURCE_SHA256:
        return f"stale (built from another {source.name})"
    return None
