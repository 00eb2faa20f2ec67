"""Which path SLQ MPC's iterations take: the compiled ``methods.mpc._slq_kernel`` or the Python loop.

``LF_SLQ_KERNEL=auto`` (the default) takes the kernel where it is built from the
``slq_kernel.cpp`` beside this file, else the Python loop (`SlqPythonSolver`, the same
iterates); ``compiled`` insists on the kernel; ``python`` takes the loop even where the kernel is
built. The first `SlqMpc` of a process prints one line saying which path runs.
"""

from __future__ import annotations

import functools
from pathlib import Path
from types import ModuleType

from methods.errors import ConfigError
from methods.kernel_choice import build_problem, path_choice
from methods.stdout_line import print_line

#: The environment variable that chooses the path, and its values.
PATH_VARIABLE = "LF_SLQ_KERNEL"
#: The kernel's source, beside this file in a source checkout (not in an installed wheel).
_KERNEL_SOURCE = Path(__file__).with_name("slq_kernel.cpp")
#: What each path costs per control period, both robots, N = 20: medians of
#: `tests/benchmarks/test_bench_slq_kernel.py` (0.16 and 16 ms side by side at load 11 on 2 cores;
#: the Python loop's 6 ms is the issue's quiet-machine figure, 3 ms per robot).
_COST = {
    "compiled": "about 0.15 ms per period for both robots",
    "python": "about 6-16 ms per period for both robots, 40-100x the compiled kernel's",
}


def slq_path() -> tuple[str, str]:
    """The path SLQ MPC takes, ``compiled`` or ``python``, and why (a few words).

    Raises:
        ConfigError: ``LF_SLQ_KERNEL`` holds another value, or (key ``LF_SLQ_KERNEL``) the
            kernel is asked for and not built, or built from another ``slq_kernel.cpp``.
    """
    choice = path_choice(PATH_VARIABLE)
    if choice == "python":
        return "python", f"{PATH_VARIABLE}=python"
    problem = kernel_problem()
    if problem is None:
        return "compiled", f"{PATH_VARIABLE}={choice}"
    if choice == "auto":
        return "python", f"the compiled kernel is {problem}"
    fix = "rebuild it" if problem.startswith("stale") else "build it (a C++17 compiler)"
    raise ConfigError(
        PATH_VARIABLE,
        f"is 'compiled' but methods.mpc._slq_kernel is {problem}; {fix} with `pip install -e .`, "
        "or use LF_SLQ_KERNEL=python (the same iterates, slower)",
    )


@functools.cache
def kernel_problem() -> str | None:
    """What keeps the compiled kernel from running here, in a few words (None: nothing)."""
    return build_problem("methods.mpc._slq_kernel", _KERNEL_SOURCE)


def kernel_module() -> ModuleType:
    """The compiled ``methods.mpc._slq_kernel`` (call after `slq_path` said ``compiled``)."""
    from methods.mpc import _slq_kernel

    return _slq_kernel


@functools.cache
def announce_path(path: str, why: str) -> str:
    """Print, once per process, which path SLQ MPC runs, why and what it costs (one line, stdout); return it."""
    if path == "compiled":
        line = f"method=mpc: compiled SLQ kernel (methods.mpc._slq_kernel), {_COST['compiled']}"
    elif why == f"{PATH_VARIABLE}=python":
        line = f"method=mpc: SLQ iterations in Python ({why}; same iterates), {_COST['python']}"
    else:
        fix = "rebuilds" if why.startswith("the compiled kernel is stale") else "with a C++17 compiler builds"
        line = (
            f"method=mpc: SLQ iterations in Python ({why}; same iterates), {_COST['python']}; "
            f"`pip install -e .` {fix} the kernel"
        )
    print_line(line)
    return line
