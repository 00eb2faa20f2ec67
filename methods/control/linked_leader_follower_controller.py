"""Algorithm 2 split over a leader-to-follower link (the ``conditions``): each robot decides on what reached it.

The leader solves its arm and sends its predicted base pose, end effector r̂_L, base command and
the sync decision (`methods.conditions.LeaderMessage`); the follower solves under the load-length
equality to the r̂_L it has, or holds when its news is too old; the follower reports its position
back and the leader's sync policy decides from what reached it (`methods.conditions.LeaderFollowerLink`).
With an ideal link this reduces to `LeaderFollowerController`, which the trial then uses instead.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from methods.conditions import FollowerStatus, LeaderMessage, follower_input, hold_decision
from methods.control.leader_follower_controller import LeaderFollowerController
from methods.control.trial_controller import Observation
from methods.robot_state import RobotCommand


class LinkedLeaderFollowerController(LeaderFollowerController):
    """`LeaderFollowerController` whose follower hears the leader only over ``link``.

    Args:
        *args: As `LeaderFollowerController` (``predict_roles`` must be False: both IK solves on
            one computer need no link).
        link: The leader-follower link of the conditions.
        arm: The arm model (where a held arm's end effector is).
        **kwargs: As `LeaderFollowerController`.
    """

    def __init__(self, *args: Any, link: Any, arm: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.link = link
        self.arm = arm
        self._step = 0
        self._now = 0.0
        self._follower_said = (-1, False)  # (acknowledged leader step, holding) of the follower's last period
        self._leader_doubt = 0  # periods the leader has gone without current news of the follower
        self._leader_velocity = (0.0, 0.0)  # the leader's last base command, repeated in doubt

    def commands(self, observation: Observation) -> list[RobotCommand]:
        """The leader solves and sends; the follower uses what it has."""
        link, dt, t = self.link, self.dt_s, self._now
        new_leader = self.selector.leader_index(self.decision.targets)
        if new_leader != self.leader:
            self.role_switches += 1
            self.events.add(t, "info", f"leader role passes to robot{new_leader + 1}")
            self.leader = new_leader
        lead_i, follow_i = self.leader, 1 - self.leader
        robots = observation.robots
        vel: list[tuple[float, float]] = [(0.0, 0.0), (0.0, 0.0)]
        lead = None
        if self._leader_doubt == 0:
            vel[lead_i] = self._base_velocity(lead_i, observation, self.decision)
        elif self._leader_doubt <= link.hold_periods:
            vel[lead_i] = self._leader_velocity  # doubt: repeat the last command, as the follower assumes
        r = robots[lead_i]
        pose_l = self.drive.predict(r.pose, (r.v, r.omega), vel[lead_i], dt, self.drives_ramp)
        if self._leader_doubt == 0:
            lead = self.lf.solver.solve_leader(pose_l.to_base(self._desired_ee(lead_i, pose_l)), r.joints, dt)
            q_l, ee_l = lead.q, pose_l.to_world(lead.position)
        else:
            q_l = self.joints_cmd[lead_i]  # the arm held where it was sent (doubt and hold)
            ee_l = self.arm.ee_world(pose_l, q_l)
        self._leader_velocity = vel[lead_i]
        link.leader_sends(t, LeaderMessage(self._step, lead_i, pose_l, ee_l, *vel[lead_i], self.decision))
        got = follower_input(link.follower_view(t), lead_i, dt, link.hold_periods)
        if got.holding and not self._follower_said[1]:
            self.events.add(t, "warning", f"link: robot{follow_i + 1} holds, no recent message from robot{lead_i + 1}")
        elif self._follower_said[1] and not got.holding:
            self.events.add(t, "info", f"link: robot{follow_i + 1} hears robot{lead_i + 1} again")
        self._follower_said = (got.acknowledged_step, got.holding)
        f = robots[follow_i]
        if got.decision is None or got.leader_ee_world is None:
            joints_f, follow = self.joints_cmd[follow_i], None  # never heard the leader: stand, arm where it was sent
        else:
            vel[follow_i] = (0.0, 0.0) if got.holding else self._base_velocity(follow_i, observation, got.decision)
            pose_f = self.drive.predict(f.pose, (f.v, f.omega), vel[follow_i], dt, self.drives_ramp)
            goal_f = self._desired_ee(follow_i, pose_f, got.decision)
            follow = self.lf.follower_solver.solve_follower(
                pose_f.to_base(goal_f), pose_f.to_base(got.leader_ee_world), self.load_length_m, f.joints, dt
            )
            joints_f = follow.q
        if lead is not None and not lead.feasible:
            self._infeasible(t, lead_i, "leader", lead.status)
        if follow is not None and not follow.feasible:
            self._infeasible(t, follow_i, "follower", follow.status)
        time_l = lead.solve_time_s if lead is not None else math.nan
        time_f = follow.solve_time_s if follow is not None else math.nan
        self._commanded = True
        (v_l, w_l), (v_f, w_f) = vel[lead_i], vel[follow_i]
        if lead_i == 0:
            self.ik_time, self.joints_cmd = (time_l, time_f), (q_l, joints_f)
            return [RobotCommand(v_l, w_l, q_l), RobotCommand(v_f, w_f, joints_f)]
        self.ik_time, self.joints_cmd = (time_f, time_l), (joints_f, q_l)
        return [RobotCommand(v_f, w_f, joints_f), RobotCommand(v_l, w_l, q_l)]

    def _infeasible(self, t: float, a: int, role: str, status: str) -> None:
        """Count and report robot ``a``'s infeasible IK step at ``t`` [s]."""
        self.ik_failures += 1
        self.events.add(t, "warning", f"robot{a + 1} {role} IK infeasible: {status}")

    def observe(self, observation: Observation, first: bool = False) -> None:
        """The follower reports; the leader decides from what reached it, or waits (a hold)."""
        self._now = observation.time_s  # the link's clock (the controllers' observation may be carried ahead)
        self._commanded = False
        if first:
            return
        link, t = self.link, observation.time_s
        lead_i, follow_i = self.leader, 1 - self.leader
        ack, holding = self._follower_said
        pose_f = observation.robots[follow_i].pose
        link.follower_reports(t, FollowerStatus(self._step, (pose_f.x, pose_f.y), ack, holding))
        self._step += 1
        view = link.leader_view(t)
        self._leader_doubt = view.periods
        hold_s = link.note_hold(t, view.stale or holding)
        if view.stale:
            self.decision = hold_decision(self.decision)
        elif view.periods == 0:
            pose_l = observation.robots[lead_i].pose
            xy = [(pose_l.x, pose_l.y), view.message.base_xy]
            self.decision = self.sync.update(np.array(xy if lead_i == 0 else xy[::-1]))
        # in doubt the decision is kept: the leader repeats its command
        if hold_s > 0.0 and link.hold_exceeds_abort(hold_s):
            self.failure = (
                f"link: robot{lead_i + 1} and robot{follow_i + 1} held {hold_s:.1f} s without hearing each other "
                f"(conditions.link_abort_s = {link.levels.link_abort_s:g} s)"
            )

    def metrics(self) -> dict[str, Any]:
        """The leader-follower metrics and the link's own."""
        return super().metrics() | self.link.metrics()

    def _base_velocity(self, a: int, observation: Observation, decision) -> tuple[float, float]:
        """Robot ``a``'s base command under ``decision`` (its target, stop and speed scale)."""
        if decision.stopped[a]:
            return 0.0, 0.0
        p = decision.targets[a]
        v, omega = self.bases[a].command(observation.robots[a].pose, self.targets[a, p], p)
        scale = decision.speed_scale[a]
        v, omega = v * scale, (omega * scale if self.bases[a].turn_rate_scales_with_speed else omega)
        return self.drive.limit(v, omega)
