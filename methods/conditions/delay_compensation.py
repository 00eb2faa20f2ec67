"""Controllers that know their command latency: the state where the next command will begin to act.

With ``command_delay_steps = d`` the command computed now acts d periods later, after the d
commands still in the line. The controllers are therefore handed the reading carried ahead through
those commands (the same forward kinematics that predicts a base over one period, applied d times;
each arm at the last joint target in the line, reached within its rate limit), and a clock d
periods ahead. This is the classic predictor for a known dead time (Smith's); every method gets it,
so none is penalised for a latency it could have known. ``d = 0`` returns the reading unchanged.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

import numpy as np

from methods.control.trial_controller import Observation, RobotObservation
from methods.drive_model import mean_rate_limited
from methods.robot_state import Pose2D, RobotCommand, RobotState, StepResult, wrap_angle
from methods.unicycle import unicycle_arc


class DelayCompensation:
    """Carries readings ahead through the commands sent but not yet acting.

    Args:
        steps: The command latency in periods (>= 0).
        dt_s: Control period in [s].
        drive_accel: (linear [m/s^2], angular [rad/s^2]) ramp of the drives, or None when a base
            takes its command at once.
        joint_step_rad: (4,) largest joint motion per period [rad] (rate limit times period).
    """

    def __init__(
        self, steps: int, dt_s: float, drive_accel: tuple[float, float] | None, joint_step_rad: np.ndarray
    ) -> None:
        self.steps = int(steps)
        self.dt_s = float(dt_s)
        self.drive_accel = drive_accel
        self.joint_step_rad = np.asarray(joint_step_rad, dtype=float)
        self._joint_step_low = (-self.joint_step_rad).tolist()
        self._joint_step_high = self.joint_step_rad.tolist()
        self._ahead_s = self.steps * self.dt_s  # the controllers' clock runs this far ahead [s]
        self._line: deque[Sequence[RobotCommand]] = deque()

    def reset(self, idle: Sequence[RobotCommand]) -> None:
        """Start with the line full of ``idle`` (what the delay line starts with)."""
        self._line = deque([tuple(idle)] * self.steps)

    def sent(self, commands: Sequence[RobotCommand]) -> None:
        """Record this period's commands (they enter the line)."""
        if self.steps:
            self._line.append(tuple(commands))
            self._line.popleft()

    def ahead(self, reading: StepResult) -> StepResult:
        """``reading`` carried through the pending commands (unchanged without latency)."""
        if not self.steps:
            return reading
        robots = []
        for a, state in enumerate(reading.robots):
            pose, v, w, q = self._carried(a, state)
            robots.append(RobotState(pose, state.pose_true, q, state.ee_position, v, w))
        return StepResult(reading.time_s + self._ahead_s, (robots[0], robots[1]), reading.signals, reading.failure)

    def observation(self, reading: StepResult) -> Observation:
        """What the controllers are handed: `Observation.of` ``ahead(reading)``, without the reading between."""
        if not self.steps:
            return Observation.of(reading)
        state0, state1 = reading.robots
        robots = (RobotObservation(*self._carried(0, state0)), RobotObservation(*self._carried(1, state1)))
        return Observation(reading.time_s + self._ahead_s, robots)

    def _carried(self, a: int, state: RobotState) -> tuple[Pose2D, float, float, np.ndarray]:
        """Robot ``a``'s pose, (v, omega) and joints carried through its pending commands."""
        dt, accel = self.dt_s, self.drive_accel
        low, high = self._joint_step_low, self._joint_step_high
        pose = state.pose
        x, y, theta = pose.x, pose.y, pose.theta
        v, w = state.v, state.omega
        q = state.joints.tolist()
        for commands in self._line:
            command = commands[a]
            v_cmd, w_cmd = command.v, command.omega
            if accel is None:  # the base takes its command at once
                x, y, theta = unicycle_arc(x, y, theta, v_cmd, w_cmd, dt)
                v, w = v_cmd, w_cmd
            else:  # the mean of the ramp over the period, as DriveModel.predict takes it
                v_mean = mean_rate_limited(v, v_cmd, accel[0], dt)
                w_mean = mean_rate_limited(w, w_cmd, accel[1], dt)
                x, y, theta = unicycle_arc(x, y, theta, v_mean, w_mean, dt)
                v, w = _velocity_after((v, w), (v_cmd, w_cmd), dt, accel)
            # each joint toward its target within its rate limit (np.minimum/np.maximum, in scalars)
            q0, q1, q2, q3 = q
            t0, t1, t2, t3 = command.joints.tolist()
            q = [
                q0 + min(max(t0 - q0, low[0]), high[0]), q1 + min(max(t1 - q1, low[1]), high[1]),
                q2 + min(max(t2 - q2, low[2]), high[2]), q3 + min(max(t3 - q3, low[3]), high[3]),
            ]
        return Pose2D(x, y, wrap_angle(theta)), v, w, np.array(q)


def _velocity_after(
    measured: tuple[float, float], command: tuple[float, float], dt_s: float, accel: tuple[float, float] | None
) -> tuple[float, float]:
    """(v, omega) at the end of a period that ramps from ``measured`` toward ``command``."""
    if accel is None:
        return command
    (v, w), (v_cmd, w_cmd), (a_v, a_w) = measured, command, accel
    # np.clip's bounds in scalars (the same values: a clip is exact)
    return min(max(v_cmd, v - a_v * dt_s), v + a_v * dt_s), min(max(w_cmd, w - a_w * dt_s), w + a_w * dt_s)
