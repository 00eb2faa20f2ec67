"""The build of the compiled kernels and of the wheel's data files (all else: pyproject.toml).

The kernels: ``methods.ik._sqp_kernel`` (the IK's SQP loop), ``methods.planning._footprint_kernel``
(the planner's motion check) and ``methods.mpc._slq_kernel`` (SLQ MPC's iterations, Eigen only).

The kernel is compiled against the headers the ProxSuite and Eigen wheels ship under
``cmeel.prefix/include`` (it computes the arm's kinematics itself: Pinocchio's headers took two
thirds of the compile); it uses them header-only, so it links to no library of those wheels and
does not depend on their versions at run time. It is optional
(``build_support/kernel_build.py``: ``LF_BUILD_KERNEL``): without it ``ik=proxsuite`` runs
the same loop in Python.

A non-editable install (a wheel) also gets the Hydra configs (``conf/``) and the Foxglove
layout as ``bench/conf`` and ``bench/foxglove/layout.json`` (`bench.project_files` finds them
there or, in a checkout, at the top of the repository, where they are kept).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import time
from importlib import metadata
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py
from setuptools.errors import CompileError, ExecError, LinkError

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "build_support"))

import kernel_build  # noqa: E402  (build_support/, put on the path above)

SOURCE = "methods/ik/sqp_kernel.cpp"
#: The wheels whose headers the kernel includes (kernel_build.KERNEL_BUILD_REQUIRES).
HEADER_DISTRIBUTIONS = ("proxsuite", "cmeel-eigen")
#: The digest of the source, compiled in: `ProxsuiteSQP` refuses a module built from another.
SOURCE_SHA256 = hashlib.sha256((HERE / SOURCE).read_bytes()).hexdigest()
SLQ_SOURCE = "methods/mpc/slq_kernel.cpp"
#: The same for SLQ MPC's kernel (`methods.mpc.slq_kernel_path` refuses a stale module).
SLQ_SOURCE_SHA256 = hashlib.sha256((HERE / SLQ_SOURCE).read_bytes()).hexdigest()
#: The compile's usual length, said before it starts (measured: see the README's install section).
USUAL_COMPILE = {
    "methods.ik._sqp_kernel": "usually about 50 s of one core",
    "methods.planning._footprint_kernel": "usually about 15 s of one core",
    "methods.mpc._slq_kernel": "usually about 25 s of one core",
}
#: Each compiled module: its source, what it is, and what runs without it.
EXTENSIONS = {
    "methods.ik._sqp_kernel": (
        SOURCE,
        "the compiled SQP loop of ik=proxsuite",
        "ik=proxsuite runs its Python loop, ~4x slower per solve",
    ),
    "methods.planning._footprint_kernel": (
        "methods/planning/footprint_kernel.cpp",
        "the planner's compiled motion check",
        "the planner checks motions with NumPy, the same answers, slower",
    ),
    "methods.mpc._slq_kernel": (
        SLQ_SOURCE,
        "the compiled SLQ iterations of method=mpc",
        "method=mpc runs its Python loop, the same iterates, ~20x slower per period",
    ),
}
#: The data files a wheel carries inside the `bench` package: (source in the checkout, target under bench/).
DATA_TREES = (("conf", "conf"), ("foxglove/layout.json", "foxglove/layout.json"))


def include_dirs() -> list[str]:
    """pybind11's include directory and the ``cmeel.prefix/include`` directories of `HEADER_DISTRIBUTIONS`."""
    import pybind11

    dirs: list[str] = [pybind11.get_include()]
    for name in HEADER_DISTRIBUTIONS:
        try:
            root = Path(str(metadata.distribution(name).locate_file("cmeel.prefix/include")))
        except metadata.PackageNotFoundError as exc:
            raise CompileError(f"building methods.ik._sqp_kernel needs the {name} wheel's headers") from exc
        for path in (root, root / "eigen3"):
            if path.is_dir() and str(path) not in dirs:
                dirs.append(str(path))
    return dirs


class BuildKernel(build_ext):
    """`build_ext` that says what it compiles and for how long, and (``LF_BUILD_KERNEL=auto``) goes on without it."""

    def initialize_options(self) -> None:  # noqa: D102
        super().initialize_options()
        self._skipped: list[str] = []  # appended from the compile threads (list.append is atomic)

    def finalize_options(self) -> None:  # noqa: D102
        super().finalize_options()
        # The kernels compile side by side, one g++ each, up to the cores there are. setup()'s
        # options={"build_ext": {"parallel": ...}} did not reach the editable build (measured: the
        # two compiles ran one after the other), so it is set here, for every kind of build.
        if not self.parallel:
            self.parallel = max(1, min(len(self.extensions or ()), os.cpu_count() or 1))

    def build_extension(self, ext) -> None:  # noqa: D102
        source, what, fallback = EXTENSIONS[ext.name]
        kernel_build.say(
            f"compiling {ext.name} ({what}) from {source}, {USUAL_COMPILE[ext.name]}; "
            f"{kernel_build.VARIABLE}=0 installs without it ({fallback})"
        )
        start = time.perf_counter()
        try:
            ext.include_dirs = [*include_dirs(), *ext.include_dirs]
            super().build_extension(ext)
        except (CompileError, ExecError, LinkError, OSError) as exc:
            problem = (
                f"building {ext.name} from {source} failed ({exc}); it needs a C++17 compiler (g++ >= 9 or "
                "clang) and the Python headers (Debian/Ubuntu: apt install g++ python3-dev)"
            )
            if kernel_build.choice() == "1":
                raise SystemExit(f"{problem}; {kernel_build.VARIABLE}=1 asks for it") from exc
            kernel_build.say(f"{problem}; installing without it: {fallback}")
            self._skipped.append(ext.name)
            return
        kernel_build.say(f"compiled {ext.name} in {time.perf_counter() - start:.0f} s")

    def get_outputs(self) -> list[str]:  # noqa: D102
        skipped = {self.get_ext_fullpath(name) for name in self._skipped}
        return [out for out in super().get_outputs() if out not in skipped]

    def copy_extensions_to_source(self) -> None:  # noqa: D102
        skipped = self._skipped
        built = self.extensions
        self.extensions = [ext for ext in built if ext.name not in skipped]
        try:
            super().copy_extensions_to_source()
        finally:
            self.extensions = built


class BuildWithData(build_py):
    """`build_py` that copies `DATA_TREES` into the built ``bench`` package (not for an editable install)."""

    def run(self) -> None:  # noqa: D102
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads them where they are
        for source, target in DATA_TREES:
            src, dst = HERE / source, Path(self.build_lib) / "bench" / target
            if src.is_dir():
                shutil.copytree(src, dst, dirs_exist_ok=True, ignore=_local_files)
            else:
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dst)


def _local_files(directory: str, names: list[str]) -> list[str]:
    """conf/local/ holds a lab's own ports and IDs (git-ignored): a wheel carries only its README."""
    if Path(directory).name == "local":
        return [n for n in names if n != "README.md"]
    return [n for n in names if n == "__pycache__"]


def ext_modules() -> list[Extension]:
    """The compiled modules, if `kernel_build.plan` builds them (said in the build's log either way)."""
    build, why = kernel_build.plan()
    if not build:
        for name, (_, _, fallback) in EXTENSIONS.items():
            kernel_build.say(f"not building {name} ({why}): {fallback}")
        return []
    return [
        Extension(
            "methods.ik._sqp_kernel",
            [SOURCE],
            language="c++",
            define_macros=[("NDEBUG", None), ("SQP_KERNEL_SOURCE_SHA256", f'"{SOURCE_SHA256}"')],
            # -O1 after Python's -O3 (the last wins): 12 % less compile than -O2 (51 against 58 s of CPU)
            # at the same run time (interleaved kernel calls, O1/O2 median 0.99-1.00)
            extra_compile_args=["-std=c++17", "-fvisibility=hidden", "-g0", "-O1"],
        ),
        # plan18: the planner's motion check (methods.planning.dubins_motion_checker falls back to NumPy without it)
        Extension(
            "methods.planning._footprint_kernel",
            [EXTENSIONS["methods.planning._footprint_kernel"][0]],
            language="c++",
            extra_compile_args=["-std=c++17", "-fvisibility=hidden", "-g0", "-O3", "-ffp-contract=off"],
        ),
        # mpc19: SLQ MPC's iterations (methods.mpc.slq_kernel_path falls back to the Python loop without it)
        Extension(
            "methods.mpc._slq_kernel",
            [SLQ_SOURCE],
            language="c++",
            define_macros=[("NDEBUG", None), ("SLQ_KERNEL_SOURCE_SHA256", f'"{SLQ_SOURCE_SHA256}"')],
            extra_compile_args=["-std=c++17", "-fvisibility=hidden", "-g0", "-O2", "-ffp-contract=off"],
        ),
    ]


setup(
    cmdclass={"build_ext": BuildKernel, "build_py": BuildWithData},
    ext_modules=ext_modules(),
)
