"""The paper's second baseline as a trial controller: SLQ MPC per robot, no sync, no leader and follower."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from methods.control.leader_follower_controller import START_PERIOD_S
from methods.control.trial_controller import ControllerEvent, ControllerStep, Observation
from methods.errors import IKError
from methods.ik.leader_follower_ik import LeaderFollowerIK
from methods.mpc.whole_body_controller import WholeBodyController
from methods.robot_state import Pose2D, RobotCommand


class WholeBodyMpcController:
    """Each robot tracks its own time-parameterised end-effector reference with base and arm together.

    Args:
        waypoints: (2, n_d, 3) both robots' desired end-effector trajectories [m].
        robots: robot1's and robot2's whole-body controllers (`methods.mpc.slq_mpc.SlqMpc`).
        ik: The leader-follower IK, used once: the arms' start posture holding the rod.
        load_length_m: The rod's length l [m].
        home_joints: (4,) the posture the start posture is solved from [rad].
    """

    def __init__(
        self,
        waypoints: np.ndarray,
        robots: Sequence[WholeBodyController],
        ik: LeaderFollowerIK,
        *,
        load_length_m: float,
        home_joints: np.ndarray,
    ) -> None:
        self.waypoints = np.asarray(waypoints, dtype=float)
        self.controllers = list(robots)
        from methods.mpc.slq_mpc_group import SlqMpcGroup  # SlqMpc imported only where method=mpc runs

        # SLQ MPCs: both robots' periods in one call (one kernel call on the compiled path)
        self._group = SlqMpcGroup.of(self.controllers)
        self.lf = ik
        self.load_length_m = load_length_m
        self.home_joints = np.asarray(home_joints, dtype=float)
        self.joints_cmd = (np.zeros(4), np.zeros(4))
        self._done = False
        self._progress = 0.0
        #: SLQ MPC never stops a trial itself.
        self.failure: str | None = None

    @property
    def done(self) -> bool:
        """Both robots have reached the end of their references."""
        return self._done

    @property
    def progress_fraction(self) -> float:
        """The share of the references' duration elapsed at the last observation."""
        return self._progress

    def start(self, poses: tuple[Pose2D, Pose2D]) -> list[np.ndarray]:
        """Arms holding the rod at the first waypoints (robot1 solved first), the MPCs reset there."""
        home = self.home_joints
        goals = [self.waypoints[a, 0] for a in range(2)]
        res = self.lf.solve(poses[0], poses[1], goals[0], goals[1], home, home, START_PERIOD_S, self.load_length_m)
        if not res.feasible:
            raise IKError(
                "the arms cannot hold the rod at the first waypoints: "
                f"robot1 {res.leader.status}, robot2 {res.follower.status}"
            )
        q = [res.leader.q, res.follower.q]
        for a in range(2):
            self.controllers[a].reset(poses[a], q[a])
        self.joints_cmd = (q[0].copy(), q[1].copy())
        return q

    def commands(self, observation: Observation) -> list[RobotCommand]:
        """Each robot's MPC from its own observed pose and joints."""
        if self._group is not None:
            robots = observation.robots
            cmds = self._group.commands([r.pose for r in robots], [r.joints for r in robots], observation.time_s)
            self.joints_cmd = (cmds[0].joints, cmds[1].joints)
            return cmds
        cmds = [
            self.controllers[a].command(observation.robots[a].pose, observation.robots[a].joints, observation.time_s)
            for a in range(2)
        ]
        self.joints_cmd = (cmds[0].joints, cmds[1].joints)
        return cmds

    def observe(self, observation: Observation, first: bool = False) -> None:
        """Whether both robots have reached the end of their references."""
        self._done = all(
            self.controllers[a].finished(observation.robots[a].pose, observation.robots[a].joints, observation.time_s)
            for a in range(2)
        )
        duration = max(c.reference.duration_s for c in self.controllers)
        self._progress = min(1.0, observation.time_s / duration) if duration > 0 else 1.0

    def step(self, time_s: float) -> ControllerStep:
        """The joint targets and each robot's r(t) at ``time_s`` [s]."""
        now = np.array([time_s])
        refs = [self.controllers[a].reference.sample(now)[0] for a in range(2)]
        return ControllerStep(joints_cmd=self.joints_cmd, references=(refs[0], refs[1]))

    def take_events(self) -> list[ControllerEvent]:
        """SLQ MPC reports no events."""
        return []

    def metrics(self) -> dict[str, Any]:
        """No IK steps, no role switches."""
        return {"ik_failures": 0, "role_switches": 0}
