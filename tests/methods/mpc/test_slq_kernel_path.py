"""LF_SLQ_KERNEL's choice of SLQ MPC's path, and the one line that says it."""

import pytest

from methods.errors import ConfigError
from methods.mpc import slq_kernel_path
from methods.mpc.mpc_settings import MpcSettings
from methods.mpc.slq_kernel_path import PATH_VARIABLE, announce_path, slq_path

SETTINGS = dict(horizon=20, q_weight=[200.0] * 3, r_weight=[1.0] * 6, terminal_scale=1.0, barrier_mu=1e-3,
                barrier_delta=0.1, iterations=3, cold_start_iterations=15, convergence_tolerance=1e-4,
                nominal_speed_mps=0.15, synchronised_reference=True, pitch_weight=0.0, finish_tolerance_m=0.05)


@pytest.fixture
def not_built(monkeypatch):
    monkeypatch.setattr(slq_kernel_path, "kernel_problem", lambda: "not built")


def test_python_is_taken_when_asked(monkeypatch):
    monkeypatch.setenv(PATH_VARIABLE, "python")
    assert slq_path() == ("python", "LF_SLQ_KERNEL=python")


def test_auto_falls_back_to_python_without_the_kernel(monkeypatch, not_built):
    monkeypatch.delenv(PATH_VARIABLE, raising=False)
    assert slq_path() == ("python", "the compiled kernel is not built")


def test_compiled_without_the_kernel_is_refused_naming_the_variable(monkeypatch, not_built):
    monkeypatch.setenv(PATH_VARIABLE, "compiled")
    with pytest.raises(ConfigError, match=r"LF_SLQ_KERNEL: is 'compiled' but methods.mpc._slq_kernel is not built"):
        slq_path()


def test_a_bad_value_fails_with_the_settings_keys(monkeypatch):
    monkeypatch.setenv(PATH_VARIABLE, "fast")
    with pytest.raises(ConfigError, match=r"^LF_SLQ_KERNEL: is 'fast'; allowed: auto, compiled, python$"):
        MpcSettings(**SETTINGS)


def test_one_line_says_the_path(capsys):
    line = announce_path("python", "the compiled kernel is not built")
    assert capsys.readouterr().out == line + "\n"
    assert line.startswith("method=mpc: SLQ iterations in Python (the compiled kernel is not built; same iterates)")
    assert "`pip install -e .` with a C++17 compiler builds the kernel" in line
    assert announce_path("compiled", "LF_SLQ_KERNEL=auto").startswith("method=mpc: compiled SLQ kernel")
