"""Build of the project's one compiled module, ``methods.ik._sqp_kernel`` (all else: pyproject.toml).

The kernel is compiled against the headers the Pinocchio, ProxSuite, Boost and Eigen wheels
ship under ``cmeel.prefix/include``; it uses them header-only, so it links to no library of
those wheels and does not depend on their versions at run time.
"""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

from pybind11.setup_helpers import Pybind11Extension
from setuptools import setup

#: The wheels whose headers the kernel includes (build requirements in pyproject.toml).
HEADER_DISTRIBUTIONS = ("libpinocchio", "proxsuite", "cmeel-boost", "cmeel-eigen")
#: What Pinocchio's CMake package gives its users: its joint variant has more types than the
#: Boost.MPL defaults allow.
PINOCCHIO_DEFINES = [
    ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
    ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
    ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
    ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
    ("NDEBUG", None),
]


def include_dirs() -> list[str]:
    """The ``cmeel.prefix/include`` directories of `HEADER_DISTRIBUTIONS`, and Eigen's."""
    dirs: list[str] = []
    for name in HEADER_DISTRIBUTIONS:
        try:
            root = Path(str(metadata.distribution(name).locate_file("cmeel.prefix/include")))
        except metadata.PackageNotFoundError as exc:
            raise RuntimeError(f"building methods.ik._sqp_kernel needs the {name} wheel's headers") from exc
        for path in (root, root / "eigen3"):
            if path.is_dir() and str(path) not in dirs:
                dirs.append(str(path))
    return dirs


setup(
    ext_modules=[
        Pybind11Extension(
            "methods.ik._sqp_kernel",
            ["methods/ik/sqp_kernel.cpp"],
            include_dirs=include_dirs(),
            define_macros=PINOCCHIO_DEFINES,
            cxx_std=17,
            extra_compile_args=["-O2"],
        )
    ]
)
