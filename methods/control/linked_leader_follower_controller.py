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
from methods.quick_init import new_tuple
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
        decision = self.decision
        new_leader = self.selector.leader_index(decision.targets)
        if new_leader != self.leader:
            self.role_switches += 1
            self.events.add(t, "info", f"leader role passes to robot{new_leader + 1}")
            self.leader = new_leader
        lead_i = new_leader
        follow_i = 1 - lead_i
        r, f = observation.robots[lead_i], observation.robots[follow_i]
        doubt = self._leader_doubt
        if doubt == 0:
            vel_l = self._base_velocity(lead_i, r.pose, decision)
        elif doubt <= link.hold_periods:
            vel_l = self._leader_velocity  # doubt: repeat the last command, as the follower assumes
        else:
            vel_l = (0.0, 0.0)
        pose_l = self.drive.predict(r.pose, (r.v, r.omega), vel_l, dt, self.drives_ramp)
        lead = None
        if doubt == 0:
            lead = self.lf.solver.solve_leader(pose_l.to_base(self._desired_ee(lead_i, pose_l)), r.joints, dt)
            q_l, ee_l = lead.q, pose_l.to_world(lead.position)
        else:
            q_l = self.joints_cmd[lead_i]  # the arm held where it was sent (doubt and hold)
            ee_l = self.arm.ee_world(pose_l, q_l)
        self._leader_velocity = vel_l
        v_l, w_l = vel_l
        link.leader_sends(t, new_tuple(LeaderMessage, (self._step, lead_i, pose_l, ee_l, v_l, w_l, decision)))
        got = follower_input(link.follower_view(t), lead_i, dt, link.hold_periods)
        holding, was_holding = got.holding, self._follower_said[1]
        if holding != was_holding:
            robot, other = follow_i + 1, lead_i + 1
            if holding:
                self.events.add(t, "warning", f"link: robot{robot} holds, no recent message from robot{other}")
            else:
                self.events.add(t, "info", f"link: robot{robot} hears robot{other} again")
        self._follower_said = (got.acknowledged_step, holding)
        heard = got.decision
        v_f = w_f = 0.0
        if heard is None or got.leader_ee_world is None:
            joints_f, follow = self.joints_cmd[follow_i], None  # never heard the leader: stand, arm where it was sent
        else:
            if not holding:
                v_f, w_f = self._base_velocity(follow_i, f.pose, heard)
            pose_f = self.drive.predict(f.pose, (f.v, f.omega), (v_f, w_f), dt, self.drives_ramp)
            goal_f = self._desired_ee(follow_i, pose_f, heard)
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
        t = self._now = observation.time_s  # the link's clock (the controllers' observation may be carried ahead)
        self._commanded = False
        if first:
            return
        link = self.link
        lead_i = self.leader
        ack, holding = self._follower_said
        robots = observation.robots
        pose_f = robots[1 - lead_i].pose
        link.follower_reports(t, new_tuple(FollowerStatus, (self._step, (pose_f.x, pose_f.y), ack, holding)))
        self._step += 1
        view = link.leader_view(t)
        stale = view.stale
        self._leader_doubt = view.periods
        hold_s = link.note_hold(t, stale or holding)
        if stale:
            self.decision = hold_decision(self.decision)
        elif view.periods == 0:
            pose_l = robots[lead_i].pose
            xy = [(pose_l.x, pose_l.y), view.message.base_xy]
            self.decision = self.sync.update(np.array(xy if lead_i == 0 else xy[::-1]))
        # in doubt the decision is kept: the leader repeats its command
        if hold_s > 0.0 and link.hold_exceeds_abort(hold_s):
            self.failure = (
                f"link: robot{lead_i + 1} and robot{2 - lead_i} held {hold_s:.1f} s without hearing each other "
                f"(conditions.link_abort_s = {link.levels.link_abort_s:g} s)"
            )

    def metrics(self) -> dict[str, Any]:
        """The leader-follower metrics and the link's own."""
        return super().metrics() | self.link.metrics()
