"""The paper's leader-follower inverse kinematics (Algorithm 2) and its step's outcome."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from methods.ik.ik_solver import IKResult, IKSolver
from methods.quick_init import quick_init
from methods.robot_state import Pose2D

__all__ = ["LeaderFollowerIK", "LeaderFollowerResult", "LeaderLink"]


@quick_init
@dataclass(frozen=True, slots=True)
class LeaderFollowerResult:
    """Both arms' solutions of one step.

    Attributes:
        leader: The leader's result, points in the leader's base frame.
        follower: The follower's result, points in the follower's base frame.
        leader_ee_world: (3,) the leader's estimated end-effector position in the world, from
            its solved joints and base pose, in [m]; the follower's load-length anchor.
    """

    leader: IKResult
    follower: IKResult
    leader_ee_world: np.ndarray

    @property
    def feasible(self) -> bool:
        """Whether both solutions are feasible."""
        return self.leader.feasible and self.follower.feasible


#: What the follower receives of the leader's end effector (world [m]) when the leader sends it:
#: the leader-to-follower communication link (identity: an ideal link).
LeaderLink = Callable[[np.ndarray], np.ndarray]


class LeaderFollowerIK:
    """Solve the leader's arm for its target, then the follower's under the load-length equality.

    1. Leader: min ||fk(q) - target|| with the gripper horizontal, within joint and rate limits
       (paper eqs. 3-5), in the leader's base frame.
    2. The leader's end effector in the world is estimated from its solved joints and base pose.
    3. Follower: the same problem plus ||leader_ee - fk(q)|| = load length (eqs. 10-13), with the
       leader's end effector expressed in the follower's base frame.

    Both robots carry the same arm, so one solver serves both unless a follower solver is given.
    Step 3 is the one place the follower reads the leader's state: through ``link``.

    Args:
        solver: IK solver used for the leader (and the follower by default).
        follower_solver: Optional separate solver for the follower.
        link: What the follower receives of the leader's end effector; None: an ideal link.
    """

    def __init__(
        self, solver: IKSolver, follower_solver: IKSolver | None = None, link: LeaderLink | None = None
    ) -> None:
        self.solver = solver
        self.follower_solver = solver if follower_solver is None else follower_solver
        self.link = link

    def solve(
        self,
        leader_pose: Pose2D,
        follower_pose: Pose2D,
        leader_target_world: np.ndarray,
        follower_target_world: np.ndarray,
        q_leader_prev: np.ndarray,
        q_follower_prev: np.ndarray,
        dt_s: float,
        load_length_m: float,
    ) -> LeaderFollowerResult:
        """One step of Algorithm 2.

        Args:
            leader_pose: Leader base pose in the world (the pose the arm is solved for).
            follower_pose: Follower base pose in the world.
            leader_target_world: (3,) leader's desired end-effector position in the world in [m].
            follower_target_world: (3,) follower's desired end-effector position in the world in [m].
            q_leader_prev: (4,) leader joints at the previous step in [rad].
            q_follower_prev: (4,) follower joints at the previous step in [rad].
            dt_s: Control period in [s] (sets the rate box).
            load_length_m: Rod length in [m].

        Returns:
            Both results and the leader's estimated end effector in the world.
        """
        leader = self.solver.solve_leader(leader_pose.to_base(leader_target_world), q_leader_prev, dt_s)
        leader_ee_world = leader_pose.to_world(leader.position)
        follower = self.follower_solver.solve_follower(
            follower_pose.to_base(follower_target_world),
            follower_pose.to_base(leader_ee_world if self.link is None else self.link(leader_ee_world)),
            load_length_m,
            q_follower_prev,
            dt_s,
        )
        return LeaderFollowerResult(leader, follower, leader_ee_world)
