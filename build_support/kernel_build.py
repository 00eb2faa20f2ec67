"""Whether the install builds the compiled kernels: shared by setup.py and the build backend.

The kernels are ``methods.ik._sqp_kernel`` (the SQP loop of ``ik=proxsuite``),
``methods.planning._footprint_kernel`` (the planner's motion check) and ``methods.mpc._slq_kernel``
(SLQ MPC's iterations); each has a Python equivalent that runs where it is not built. ``LF_BUILD_KERNEL`` chooses:

- unset or ``auto``: build them where a C++ compiler and the Python headers are found; where
  they are not, or a compile fails, install without it (``ik=proxsuite`` then runs its Python
  loop, the same iterates, about 4x slower per solve).
- ``1``: the kernels must build; a failure stops the install (CI sets this).
- ``0``: install without them, and without their build requirements (no header wheels).
"""

from __future__ import annotations

import os
import shlex
import shutil
import sys
import sysconfig
from pathlib import Path

#: The environment variable, and its values.
VARIABLE = "LF_BUILD_KERNEL"
CHOICES = ("auto", "0", "1")
#: What the kernels' compile needs beyond setuptools: pybind11 and the wheels whose headers they include.
KERNEL_BUILD_REQUIRES = [
    "pybind11>=2.12",
    "proxsuite>=0.8,<0.9",
    "cmeel-eigen>=3.4,<4",
]


def choice() -> str:
    """``LF_BUILD_KERNEL``'s value (``auto`` when unset).

    Raises:
        SystemExit: Another value (the message names the variable and its values).
    """
    value = os.environ.get(VARIABLE, "auto").strip().lower() or "auto"
    if value not in CHOICES:
        raise SystemExit(f"{VARIABLE}={value!r}: allowed: auto (the default), 0 (no kernel), 1 (the kernel must build)")
    return value


def toolchain_problem() -> str | None:
    """What keeps the kernel from compiling here, found without compiling (None: nothing found).

    Looks for the C and C++ compilers setuptools would call (``CC``, ``CXX``, else Python's
    build configuration) on ``PATH`` and for ``Python.h``. Where Python's configuration names no
    compiler (Windows) nothing is found: the compile itself decides.
    """
    for name in ("CC", "CXX"):
        command = os.environ.get(name) or sysconfig.get_config_var(name)
        if not command:
            continue
        words = shlex.split(command)
        program = words[0] if words else ""
        if not program or shutil.which(program) is None:
            return f"no compiler: {name} is {program!r}, which is not found"
    return _python_header()


def _python_header() -> str | None:
    """What is wrong with this Python's headers (None: ``Python.h`` is there)."""
    include = sysconfig.get_paths().get("include")
    if include and not (Path(include) / "Python.h").is_file():
        return f"no Python headers: {Path(include) / 'Python.h'} is missing (Debian/Ubuntu: apt install python3-dev)"
    return None


def plan() -> tuple[bool, str]:
    """Whether to build the kernel, and why (one line for the build's log)."""
    value = choice()
    if value == "0":
        return False, f"{VARIABLE}=0"
    problem = toolchain_problem()
    if problem is None or value == "1":
        return True, problem or "a compiler and the Python headers are found"
    return False, problem


def say(line: str) -> None:
    """One line of the build's log (stderr: shown by `pip install -v` and by pip on a failure)."""
    print(f"lf-transport-bench: {line}", file=sys.stderr, flush=True)
