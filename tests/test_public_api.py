"""Every name a package exports in ``__all__`` resolves (mink once exported names that did not exist)."""

import importlib

import pytest

PACKAGES = [
    "bench", "methods", "methods.base_tracking", "methods.mpc", "methods.control", "methods.sync", "methods.ik",
    "methods.planning", "methods.conditions", "sims",
    "hardware",
    "hardware.protocol", "hardware.emulation", "hardware.drivers", "hardware.safety",
]


@pytest.mark.parametrize("name", PACKAGES)
def test_all_names_resolve(name):
    module = importlib.import_module(name)
    assert isinstance(module.__all__, list), f"{name} has no __all__ list"  # [] when nothing imports through it
    for symbol in module.__all__:
        assert getattr(module, symbol, None) is not None, f"{name}.{symbol}"


def test_methods_never_imports_the_layers_above():
    import pathlib
    import re

    root = pathlib.Path(__file__).resolve().parent.parent / "methods"
    pattern = re.compile(r"^\s*(from|import)\s+(bench|sims|hardware|pybullet|dynamixel_sdk|can|canopen)\b", re.M)
    offenders = [str(p) for p in root.rglob("*.py") if pattern.search(p.read_text())]
    assert not offenders


def test_sims_and_hardware_never_import_each_other():
    import pathlib
    import re

    root = pathlib.Path(__file__).resolve().parent.parent
    for package, other in (("sims", "hardware"), ("hardware", "sims")):
        pattern = re.compile(rf"^\s*(from|import)\s+{other}\b", re.M)
        assert not [str(p) for p in (root / package).rglob("*.py") if pattern.search(p.read_text())]
