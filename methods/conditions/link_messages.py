"""What the two robots tell each other each period, and how the follower looks ahead in an old message.

The leader sends (`LeaderMessage`) where its base and end effector will be at the end of the
period (the paper's r̂_L, for which the follower solves its load-length constraint), its base
command, and the sync decision it acts on. The follower sends back (`FollowerStatus`) its base
position (Stop-and-Sync's input), the sequence number of the newest leader message it has (an
acknowledgement) and whether it is holding.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from methods.robot_state import Pose2D
from methods.sync.sync_policy import SyncDecision
from methods.unicycle import integrate_unicycle


class LeaderMessage(NamedTuple):
    """The leader's word for one period.

    Attributes:
        step: The control period it was computed in.
        leader: Index of the sending robot (0 = robot1).
        base_pose_next: The leader's base pose predicted for the end of the period [m, m, rad].
        ee_world: (3,) the leader's end effector predicted for the end of the period, r̂_L, in [m].
        v: The leader's base command for the period in [m/s].
        omega: Its angular command in [rad/s].
        decision: The sync decision of the period (targets, stops, speed scales of both robots).
    """

    step: int
    leader: int
    base_pose_next: Pose2D
    ee_world: np.ndarray
    v: float
    omega: float
    decision: SyncDecision


class FollowerStatus(NamedTuple):
    """The follower's word back, after a period.

    Attributes:
        step: The period it reports on.
        base_xy: (x, y) its base position as it senses it in [m].
        acknowledged_step: ``step`` of the newest leader message it had, or -1.
        holding: Whether it is holding because its newest leader message is too old.
    """

    step: int
    base_xy: tuple[float, float]
    acknowledged_step: int
    holding: bool


def leader_ee_ahead(message: LeaderMessage, periods: int, dt_s: float) -> np.ndarray:
    """The leader's end effector ``periods`` periods after the message's own period [m].

    The leader's base is carried on with the command it sent (none if it was stopped) along the
    exact arc, and the arm is taken as held: the end effector keeps its place in the base frame.
    With ``periods = 0`` the message's own r̂_L comes back unchanged (the ideal link's case).
    """
    if periods <= 0:
        return message.ee_world
    stopped = message.decision.stopped[message.leader]
    v, omega = (0.0, 0.0) if stopped else (message.v, message.omega)
    pose = integrate_unicycle(message.base_pose_next, v, omega, periods * dt_s)
    return pose.to_world(message.base_pose_next.to_base(np.asarray(message.ee_world, dtype=float)))
