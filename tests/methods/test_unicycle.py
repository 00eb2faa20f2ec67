import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle, integrate_unicycle_batch


def test_straight_line_moves_along_heading():
    end = integrate_unicycle(Pose2D(1.0, 2.0, math.pi / 2), 0.2, 0.0, 0.5)
    assert end.x == 1.0 and math.isclose(end.y, 2.1) and math.isclose(end.theta, math.pi / 2)


def test_quarter_circle_lands_on_the_circle():
    # v = R * omega: a quarter turn of radius 1 from the origin heading +x ends at (1, 1) heading +y.
    end = integrate_unicycle(Pose2D(0.0, 0.0, 0.0), math.pi / 2, math.pi / 2, 1.0)
    assert math.isclose(end.x, 1.0, abs_tol=1e-12)
    assert math.isclose(end.y, 1.0, abs_tol=1e-12)
    assert math.isclose(end.theta, math.pi / 2)


@given(v=st.floats(-0.3, 0.3), omega=st.floats(-2.0, 2.0), theta=st.floats(-math.pi, math.pi), dt=st.floats(0.01, 0.5))
def test_arc_agrees_with_fine_euler_integration(v, omega, theta, dt):
    exact = integrate_unicycle(Pose2D(0.0, 0.0, theta), v, omega, dt)
    x, y, th = 0.0, 0.0, theta
    n = 4000
    h = dt / n
    for _ in range(n):
        x += v * math.cos(th + 0.5 * omega * h) * h
        y += v * math.sin(th + 0.5 * omega * h) * h
        th += omega * h
    assert math.isclose(exact.x, x, abs_tol=1e-9)
    assert math.isclose(exact.y, y, abs_tol=1e-9)


def test_batch_is_continuous_as_omega_goes_to_zero():
    omegas = np.array([0.0, 1e-12, 1e-8, 1e-6])
    x, y, _ = integrate_unicycle_batch(np.zeros(4), np.zeros(4), np.zeros(4), np.full(4, 0.2), omegas, 0.08)
    assert np.allclose(x, 0.016, atol=1e-12)
    assert np.allclose(y, 0.5 * 0.2 * omegas * 0.08**2, atol=1e-15)


def test_one_pose_is_the_batch_form_to_the_bit():
    """The float form of `integrate_unicycle` gives `integrate_unicycle_batch`'s numbers (wrapped)."""
    from methods.robot_state import wrap_angle

    rng = np.random.default_rng(0)
    for k in range(2000):
        pose = Pose2D(*rng.normal(size=2), float(rng.uniform(-3.2, 3.2)))
        v, omega = float(rng.normal() * 0.2), float(rng.normal()) * (1e-10 if k % 5 == 0 else 1.0)
        dt = (0.08, 0.01, 1e3)[k % 3]
        x, y, theta = integrate_unicycle_batch(
            np.array([pose.x]), np.array([pose.y]), np.array([pose.theta]), np.array([v]), np.array([omega]), dt
        )
        assert integrate_unicycle(pose, v, omega, dt) == Pose2D(float(x[0]), float(y[0]), wrap_angle(float(theta[0])))
