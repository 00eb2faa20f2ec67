"""Both paths of SlqMpc against the recording of the Python SLQ loop (``data/slq_reference.npz``).

Each test runs on both paths (``LF_SLQ_KERNEL=compiled``: ``methods.mpc._slq_kernel``, skipped
where it is not built; ``LF_SLQ_KERNEL=python``: `SlqPythonSolver`), with both robots' periods in
one `SlqMpcGroup` call and with each robot's own ``command``. record_slq_reference.py says how the
recording was made.

Every solve of the three closed-loop scenarios is compared: its inputs (the warm start, the
reference, the LM term), each iteration's iterate (states, inputs, cost), the iterations run,
the steps accepted and the command sent. The closed loop feeds each command into the next
period, so a difference anywhere shows in everything after it.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from methods.ik.arm_model import ArmModel
from methods.mpc.slq_kernel_path import PATH_VARIABLE, kernel_problem
from sims.assets import urdf_path

_SPEC = importlib.util.spec_from_file_location(
    "record_slq_reference", Path(__file__).with_name("record_slq_reference.py")
)
recorder = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(recorder)

REFERENCE = np.load(recorder.PATH)
#: Float fields, each compared relative to its own largest magnitude in the scenario.
FLOATS = ("x0", "u_init", "ref", "lambda_in", "lambda_out", "command", "xs", "us", "cost")
#: Integer fields, compared exactly.
COUNTS = ("budget", "done", "accepted", "solve_of_iterate")
#: Round-off only. The Python path runs the recorded operations (measured: bit-equal). The kernel
#: sums in another order (F = [A B] applied by its sparsity), solves Q_uu with its own Cholesky
#: instead of LAPACK's and takes glibc's sin and cos instead of NumPy's: ~1e-16 relative per
#: operation, amplified over 8 closed-loop periods and up to 15 iterations to at most 1e-11 of each
#: field's scale (measured: 6.4e-12, the barrier scenario; 1.2e-14 on the paper's). A changed step,
#: a flipped line-search decision or a missed term shows as 1e-4 or more.
RELATIVE = 1e-9


@pytest.fixture(scope="module")
def arm():
    return ArmModel.from_urdf(urdf_path())


@pytest.fixture(params=["compiled", "python"])
def path(request, monkeypatch):
    if request.param == "compiled" and kernel_problem() is not None:
        pytest.skip(f"methods.mpc._slq_kernel is {kernel_problem()}")
    monkeypatch.setenv(PATH_VARIABLE, request.param)
    return request.param


@pytest.mark.parametrize("together", [True, False], ids=["group", "each"])
@pytest.mark.parametrize("name", recorder.SCENARIOS)
def test_each_path_reproduces_the_recording(arm, path, name, together):
    got = recorder.run(name, arm, together=together)
    for field in COUNTS:
        key = f"{name}__{field}"
        np.testing.assert_array_equal(got[key], REFERENCE[key], err_msg=key)
    for field in FLOATS:
        key = f"{name}__{field}"
        want = REFERENCE[key]
        scale = max(1.0, float(np.max(np.abs(want))))
        np.testing.assert_allclose(got[key], want, rtol=0.0, atol=RELATIVE * scale, err_msg=key)


def test_the_group_runs_on_the_chosen_path(arm, path):
    mpcs, *_ = recorder.scenario("paper", arm)
    assert [m.path for m in mpcs] == [path, path]
