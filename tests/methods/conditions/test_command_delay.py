import numpy as np
import pytest

from methods.conditions import CommandDelay
from methods.errors import ConfigError
from methods.robot_state import RobotCommand


def _cmd(v):
    return (RobotCommand(v, 0.0, np.zeros(4)), RobotCommand(-v, 0.0, np.zeros(4)))


def test_zero_delay_passes_through():
    d = CommandDelay(0)
    d.reset(_cmd(0.0))
    c = _cmd(1.0)
    assert d.push(c) == c


def test_commands_act_after_the_delay_and_the_idle_command_first():
    d = CommandDelay(2)
    d.reset(_cmd(0.0))
    out = [d.push(_cmd(float(k)))[0].v for k in range(1, 6)]
    assert out == [0.0, 0.0, 1.0, 2.0, 3.0]
    assert [c[0].v for c in d.pending] == [4.0, 5.0]


def test_a_negative_delay_is_refused():
    with pytest.raises(ConfigError, match="command_delay_steps"):
        CommandDelay(-1)


def test_delay_compensation_carries_the_reading_through_the_pending_commands():
    from methods.conditions import DelayCompensation
    from methods.drive_model import DriveModel
    from methods.robot_state import Pose2D, RobotState, StepResult
    from methods.unicycle import integrate_unicycle, unicycle_arc

    for v, w in ((0.2, 0.0), (0.2, 1.3), (-0.1, -0.7), (0.0, 1.0)):
        ref = integrate_unicycle(Pose2D(0.3, -0.2, 2.9), v, w, 0.08)
        x, y, th = unicycle_arc(0.3, -0.2, 2.9, v, w, 0.08)
        assert abs(x - ref.x) < 1e-15 and abs(y - ref.y) < 1e-15
    comp = DelayCompensation(2, 0.08, (1.0, 4.0), np.full(4, 0.32))
    comp.reset(_cmd(0.0))
    comp.sent(_cmd(0.2))
    pose = Pose2D(0.0, 0.0, 0.0)
    state = RobotState(pose, pose, np.zeros(4), np.zeros(3), 0.0, 0.0)
    ahead = comp.ahead(StepResult(1.0, (state, state)))
    drive = DriveModel(1e9, 1e9, 1.0, 4.0, 0.033, 0.287)  # only the acceleration limits act here
    first = drive.predict(pose, (0.0, 0.0), (0.0, 0.0), 0.08, True)
    expected = drive.predict(first, (0.0, 0.0), (0.2, 0.0), 0.08, True)
    assert ahead.time_s == 1.0 + 0.16
    assert abs(ahead.robots[0].pose.x - expected.x) < 1e-12 and ahead.robots[0].v == 0.08  # ramped 1 m/s^2


@pytest.mark.parametrize("accel", [None, (1.0, 4.0)])
@pytest.mark.parametrize("steps", [0, 1, 3])
def test_the_observation_handed_to_the_controllers_is_the_carried_reading(steps, accel):
    from methods.conditions import DelayCompensation
    from methods.control.trial_controller import Observation
    from methods.robot_state import Pose2D, RobotState, StepResult

    rng = np.random.default_rng(steps)
    comp = DelayCompensation(steps, 0.08, accel, np.full(4, 0.05))
    comp.reset(_cmd(0.0))
    for _ in range(steps + 1):
        comp.sent(tuple(RobotCommand(*rng.normal(size=2), rng.normal(size=4)) for _ in range(2)))
    states = tuple(
        RobotState(Pose2D(*rng.normal(size=2), 3.1), Pose2D(0.0, 0.0, 0.0), rng.normal(size=4), np.zeros(3), 0.1, -0.2)
        for _ in range(2)
    )
    reading = StepResult(2.0, states)
    want, got = Observation.of(comp.ahead(reading)), comp.observation(reading)
    assert got.time_s == want.time_s
    for g, w in zip(got.robots, want.robots, strict=True):
        assert (g.pose, g.v, g.omega) == (w.pose, w.v, w.omega) and np.array_equal(g.joints, w.joints)
    if steps:
        assert got.robots[0].pose != states[0].pose  # carried: the test compares something that moved
