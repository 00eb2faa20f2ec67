"""SlqMpc against the recording of the Python SLQ loop (``data/slq_reference.npz``, see record_slq_reference.py).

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
#: Round-off only: the same operations in the same order give bit-equal results; a reordered sum
#: or another libm's sin differ by ~1e-16 relative, amplified over 8 closed-loop periods and up to
#: 15 iterations to well below 1e-9. A changed step, a flipped line-search decision or a missed
#: term shows as 1e-4 or more.
RELATIVE = 1e-9


@pytest.fixture(scope="module")
def arm():
    return ArmModel.from_urdf(urdf_path())


@pytest.mark.parametrize("name", recorder.SCENARIOS)
def test_python_loop_reproduces_the_recording(arm, name):
    got = recorder.run(name, arm)
    for field in COUNTS:
        key = f"{name}__{field}"
        np.testing.assert_array_equal(got[key], REFERENCE[key], err_msg=key)
    for field in FLOATS:
        key = f"{name}__{field}"
        want = REFERENCE[key]
        scale = max(1.0, float(np.max(np.abs(want))))
        np.testing.assert_allclose(got[key], want, rtol=0.0, atol=RELATIVE * scale, err_msg=key)
