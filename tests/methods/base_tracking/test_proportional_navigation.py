import math

import numpy as np
import pytest

from methods.base_tracking.proportional_navigation import ProportionalNavigation
from methods.errors import ConfigError
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle


def _home(png: ProportionalNavigation, pose: Pose2D, target: np.ndarray, steps: int = 400) -> tuple[Pose2D, float]:
    png.reset(pose)
    best = math.inf
    for _ in range(steps):
        v, omega = png.command(pose, target, 1)
        pose = integrate_unicycle(pose, v, omega, png.dt_s)
        best = min(best, float(np.hypot(*(target - pose.xy))))
    return pose, best


def test_speed_is_constant_and_first_rate_is_zero():
    png = ProportionalNavigation(0.2, 6.0, 0.08, 1.82)
    v, omega = png.command(Pose2D(0, 0, 0), np.array([1.0, 1.0]), 1)
    assert v == 0.2 and omega == 0.0


def test_homes_on_an_offset_stationary_target():
    png = ProportionalNavigation(0.2, 6.0, 0.08, 1.82)
    _, miss = _home(png, Pose2D(0.0, 0.0, 0.0), np.array([1.0, 0.4]))
    assert miss < 0.01


def test_turns_toward_the_side_of_the_target():
    png = ProportionalNavigation(0.2, 6.0, 0.08, 1.82)
    pose = Pose2D(0.0, 0.0, 0.0)
    png.command(pose, np.array([1.0, 0.5]), 1)
    _, omega = png.command(integrate_unicycle(pose, 0.2, 0.0, 0.08), np.array([1.0, 0.5]), 1)
    assert omega > 0  # target on the left: the line of sight rotates counter-clockwise


def test_target_switch_is_not_read_as_a_line_of_sight_rotation():
    # Moving straight at a target dead ahead: the LOS to the new target does not rotate either.
    png = ProportionalNavigation(0.2, 6.0, 0.08, 1.82)
    png.command(Pose2D(0, 0, 0), np.array([1.0, 0.0]), 1)
    _, omega = png.command(Pose2D(0.016, 0, 0), np.array([2.0, 0.0]), 2)
    assert omega == 0.0


def test_rate_is_that_of_the_new_target_after_a_switch():
    png = ProportionalNavigation(0.2, 1.0, 0.08, 10.0)
    png.command(Pose2D(0, 0, 0), np.array([1.0, 0.0]), 1)
    target = np.array([1.0, 1.0])
    _, omega = png.command(Pose2D(0.016, 0, 0), target, 2)
    expected = (math.atan2(1.0, 1.0 - 0.016) - math.atan2(1.0, 1.0)) / 0.08
    assert omega == pytest.approx(expected)


def test_omega_is_clipped():
    png = ProportionalNavigation(0.2, 6.0, 0.08, 0.5)
    png.command(Pose2D(0, 0, 0), np.array([0.05, 0.05]), 1)
    _, omega = png.command(Pose2D(0.016, 0, 0), np.array([0.05, 0.05]), 1)
    assert omega == pytest.approx(0.5)


@pytest.mark.parametrize("kwargs", [{"speed_mps": 0}, {"navigation_constant": -1}, {"dt_s": 0}])
def test_bad_parameters_name_their_key(kwargs):
    args = {"speed_mps": 0.2, "navigation_constant": 6.0, "dt_s": 0.08, "max_angular_radps": 1.82} | kwargs
    with pytest.raises(ConfigError, match=next(iter(kwargs))):
        ProportionalNavigation(**args)
