import numpy as np
import pytest

from methods.errors import ConfigError
from methods.mpc.relaxed_barrier import RelaxedBarrier


def test_log_branch_and_quadratic_extension():
    b = RelaxedBarrier(mu=0.5, delta=0.2)
    assert b(np.array([0.7])).value == pytest.approx(-0.5 * np.log(0.7))
    h = 0.05
    expected = 0.5 * (0.5 * (((h - 0.4) / 0.2) ** 2 - 1.0) - np.log(0.2))
    assert b(np.array([h])).value == pytest.approx(expected)
    # Finite, growing penalty for violated constraints.
    assert np.isfinite(b(np.array([-1.0])).value)
    assert b(np.array([-1.0])).value > b(np.array([-0.5])).value > b(np.array([0.0])).value


def test_c2_continuity_at_delta():
    b = RelaxedBarrier(mu=0.3, delta=0.1)
    lo, hi = b(np.array([0.1 - 1e-9])), b(np.array([0.1 + 1e-9]))
    assert lo.value == pytest.approx(hi.value, abs=1e-7)
    assert lo.gradient[0] == pytest.approx(hi.gradient[0], rel=1e-6)
    assert lo.hessian[0] == pytest.approx(hi.hessian[0], rel=1e-6)


def test_derivatives_match_finite_differences():
    b = RelaxedBarrier(mu=0.7, delta=0.15)
    h = np.array([-0.4, 0.01, 0.1, 0.149, 0.151, 0.3, 2.0])
    eps = 1e-6
    terms = b(h)
    for i, hi in enumerate(h):
        fd1 = (b(np.array([hi + eps])).value - b(np.array([hi - eps])).value) / (2 * eps)
        fd2 = (b(np.array([hi + eps])).gradient[0] - b(np.array([hi - eps])).gradient[0]) / (2 * eps)
        assert terms.gradient[i] == pytest.approx(fd1, rel=1e-5, abs=1e-7)
        assert terms.hessian[i] == pytest.approx(fd2, rel=1e-4, abs=1e-6)
    assert terms.value == pytest.approx(b.value(h))


def test_box_is_two_sided():
    b = RelaxedBarrier(mu=1.0, delta=0.1)
    z = np.array([-0.9, 0.0, 0.95, 1.5])
    box = b.box(z, -1.0, 1.0)
    assert box.value == pytest.approx(b(z + 1.0).value + b(1.0 - z).value)
    assert box.value == pytest.approx(b.box_value(z, -1.0, 1.0))
    assert box.gradient[1] == pytest.approx(0.0)  # symmetric box: no push at the centre
    assert box.gradient[2] > 0 and box.gradient[0] < 0  # pushes back toward the inside
    assert np.all(box.hessian > 0)


@pytest.mark.parametrize("mu, delta, key", [(0.0, 0.1, "barrier_mu"), (1.0, -0.1, "barrier_delta")])
def test_bad_parameters(mu, delta, key):
    with pytest.raises(ConfigError) as err:
        RelaxedBarrier(mu, delta)
    assert err.value.key == key
