"""Each package's ``__all__`` is what the code and the tests import from the package: no more, no less.

An export nobody imports through the package is decoration (callers reach into the modules);
a name imported from a package that does not list it is a hidden API. Both fail here.
"""

from __future__ import annotations

import ast
import functools
import importlib
import pathlib
import types

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
#: Where the project's code and tests live (``conf/`` holds no Python).
SOURCES = ("bench", "methods", "sims", "hardware", "tests", "build_support")


def _packages() -> list[str]:
    found = []
    for init in sorted(ROOT.glob("*/**/__init__.py")):
        parts = init.parent.relative_to(ROOT).parts
        if parts[0] in SOURCES and parts[0] != "tests" and "__all__" in init.read_text():
            found.append(".".join(parts))
    return found


@functools.cache
def _imported_names() -> dict[str, set[str]]:
    """Package -> the names imported from it (``from pkg import X``; ``pkg.X`` after ``import pkg as p``)."""
    names: dict[str, set[str]] = {}
    for folder in SOURCES:
        for path in (ROOT / folder).rglob("*.py"):
            tree = ast.parse(path.read_text(), str(path))
            own = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            aliases: dict[str, str] = {}
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                    if own in (node.module, f"{node.module}.__init__"):
                        continue  # a package's own __init__ gathering its modules
                    names.setdefault(node.module, set()).update(a.name for a in node.names)
                elif isinstance(node, ast.Import):
                    for a in node.names:
                        if a.asname:
                            aliases[a.asname] = a.name
            for node in ast.walk(tree):
                if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases:
                    if node.attr != "__all__":
                        names.setdefault(aliases[node.value.id], set()).add(node.attr)
    return names


def _is_submodule(package: str, name: str) -> bool:
    """``from methods import ik`` imports a module, not a name of the package's API."""
    value = getattr(importlib.import_module(package), name, None)
    if value is not None:
        return isinstance(value, types.ModuleType)
    base = ROOT.joinpath(*package.split("."))
    return (base / f"{name}.py").exists() or (base / name / "__init__.py").exists() or any(base.glob(f"{name}.*.so"))


@pytest.mark.parametrize("package", _packages())
def test_all_is_what_the_code_imports_from_the_package(package):
    exported = set(importlib.import_module(package).__all__)
    imported = {n for n in _imported_names().get(package, set()) if not _is_submodule(package, n)}
    unused, hidden = sorted(exported - imported), sorted(imported - exported)
    assert not unused, f"{package}.__all__ lists names nothing imports from it: {unused}"
    assert not hidden, f"imported from {package} but not in its __all__: {hidden}"


def test_the_check_sees_a_package_import():
    """The scan finds this file's own kind of import (else every package would pass vacuously)."""
    assert "ConfigError" in _imported_names()["methods.errors"]
    assert _packages() and "methods.ik" in _packages()
