import numpy as np
import pytest

from methods.errors import ConfigError
from methods.mpc.reference_trajectory import ReferenceTrajectory

W = np.array([[0.0, 0.0, 0.2], [1.0, 0.0, 0.2], [1.0, 2.0, 0.2]])


def test_arc_length_parameterisation():
    ref = ReferenceTrajectory.at_speed(W, 0.5)
    np.testing.assert_allclose(ref.times_s, [0.0, 2.0, 6.0])
    np.testing.assert_allclose(
        ref.sample(np.array([-1.0, 1.0, 4.0, 9.0])), [[0, 0, 0.2], [0.5, 0, 0.2], [1, 1, 0.2], [1, 2, 0.2]]
    )
    assert ref.duration_s == 6.0
    np.testing.assert_allclose(ref.end, W[-1])


def test_synchronised_times_use_the_longest_segment():
    other = W * np.array([1.65, 1.65, 1.0])
    times = ReferenceTrajectory.synchronised_times(np.stack([W, other]), 0.5)
    np.testing.assert_allclose(times, [0.0, 1.65 / 0.5, 1.65 * 3 / 0.5])
    a, b = ReferenceTrajectory(W, times), ReferenceTrajectory(other, times)
    t = np.linspace(0, times[-1], 50)
    speed = np.linalg.norm(np.diff(b.sample(t), axis=0), axis=1) / np.diff(t)
    assert speed.max() == pytest.approx(0.5)
    assert np.all(np.linalg.norm(np.diff(a.sample(t), axis=0), axis=1) / np.diff(t) <= 0.5 + 1e-12)


@pytest.mark.parametrize(
    "waypoints, times",
    [(W[:1], [0.0]), (W[:, :2], [0, 1, 2]), (W, [0.0, 1.0]), (W, [0.5, 1.0, 2.0]), (W, [0.0, 2.0, 1.0])],
)
def test_bad_inputs(waypoints, times):
    with pytest.raises(ConfigError):
        ReferenceTrajectory(waypoints, times)
