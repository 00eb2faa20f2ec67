"""The paper's method (Algorithms 1 and 2): base tracking, a sync policy, leader-follower IK on predicted poses.

Each period: the sync policy's decision (targets, stops, speed scales) → each base's (v, omega)
toward its target, limited to what the drive can do → where each base will be after the period
(the drive model's prediction) → the leader's IK for its desired point, then the follower's with
||r̂_L − f(β_F)|| = l → one command per robot. After the period the sync policy decides again
from the bases' positions. The desired end-effector point is the projection of the arm's nominal
point (ahead of the base) onto T_a (paper Sec. III-B).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.base_tracking.base_controller import BaseController
from methods.control.trial_controller import ControllerEvent, ControllerStep, EventLog, Observation
from methods.drive_model import DriveModel
from methods.errors import IKError
from methods.ik.leader_follower_ik import LeaderFollowerIK, LeaderFollowerResult
from methods.robot_state import Pose2D, RobotCommand
from methods.sync.leader_selection import LeaderSelection
from methods.sync.sync_policy import SyncDecision, SyncPolicy

#: The IK solve times of a period without IK [s].
_NO_IK_TIME = (float("nan"), float("nan"))
#: Period used to solve the start posture: long enough that the joint-rate box does not bind [s].
START_PERIOD_S = 1e3


class LeaderFollowerController:
    """PNG or RRT-sampling bases, a sync policy and leader-follower IK on the predicted base poses.

    Args:
        waypoints: (2, n_d, 3) both robots' desired end-effector waypoints [m].
        curves: The two desired trajectories T_a through them (a `Polyline`, or the path's exact
            curve with ``reference=exact``): anything with ``project(point, first, last)``.
        base_targets: (2, n_d, 2) the bases' targets P_a [m] (waypoints moved back by the arm's offset).
        bases: robot1's and robot2's base controllers.
        sync: The sync policy.
        ik: The leader-follower IK (its link is where the follower reads the leader).
        leader: Who leads (fixed, or role exchange with its criterion).
        predict_roles: Solve Algorithm 2 both ways each period and let the lower residual lead
            (``leader=auto`` with ``leader_criterion=tracking_error``).
        arm_offset_xy: (2,) the arm's nominal point in the base frame [m] (the reach disc's centre).
        reach_radius_m: rho_d, the radius within which a target counts as reached [m].
        load_length_m: The rod's length l [m].
        dt_s: Control period [s].
        limits: The robots' limits (the drive's rim-speed and turn-rate limits).
        drives_ramp: Whether the bases reach a command at the acceleration limits (the
            prediction then models the ramp from the measured velocity).
        home_joints: (4,) the posture the start posture is solved from [rad].
    """

    def __init__(
        self,
        waypoints: np.ndarray,
        curves: Sequence[Any],
        base_targets: np.ndarray,
        bases: Sequence[BaseController],
        sync: SyncPolicy,
        ik: LeaderFollowerIK,
        leader: LeaderSelection,
        *,
        predict_roles: bool,
        arm_offset_xy: np.ndarray,
        reach_radius_m: float,
        load_length_m: float,
        dt_s: float,
        limits: RobotLimits,
        drives_ramp: bool,
        home_joints: np.ndarray,
    ) -> None:
        self.waypoints = np.asarray(waypoints, dtype=float)
        self.targets = np.asarray(base_targets, dtype=float)
        self._target_rows = self.targets.tolist()  # [robot][p] -> [x, y]: the same floats, read without NumPy
        self.curves = list(curves)
        self.bases = list(bases)
        self.sync = sync
        self.lf = ik
        self.selector = leader
        self.predict_roles = predict_roles
        self.arm_offset_xy = np.asarray(arm_offset_xy, dtype=float)
        self._nominal_base = np.array([*self.arm_offset_xy, 0.0])  # the arm's nominal point, base frame [m]
        self.load_length_m = load_length_m
        self.dt_s = dt_s
        self.drive = DriveModel.of(limits)
        self.drives_ramp = drives_ramp
        self.home_joints = np.asarray(home_joints, dtype=float)
        self.decision = sync.reset(self.targets, reach_radius_m)
        self.leader = leader.initial_leader
        self.ik_failures = 0
        self.role_switches = 0
        self.ik_time = (float("nan"), float("nan"))
        self.joints_cmd = (np.zeros(4), np.zeros(4))
        self.events = EventLog()
        self._commanded = False
        #: Why the controller cannot go on (a link that stays silent), or None.
        self.failure: str | None = None

    @property
    def done(self) -> bool:
        """Both robots have passed their last waypoint (the sync policy says so)."""
        return self.decision.done

    @property
    def progress_fraction(self) -> float:
        """The slower robot's target index over the last one."""
        return min(self.decision.targets) / max(1, self.waypoints.shape[1] - 1)

    def start(self, poses: tuple[Pose2D, Pose2D]) -> list[np.ndarray]:
        """Arms holding the rod at the first waypoints, solved without rate limits from the home posture."""
        result = self._solve(poses, (self.home_joints, self.home_joints), START_PERIOD_S, self.leader)
        for pose, base in zip(poses, self.bases, strict=True):
            base.reset(pose)
        if not (result.leader.feasible and result.follower.feasible):
            raise IKError(
                "the arms cannot hold the rod at the first waypoints: "
                f"leader {result.leader.status}, follower {result.follower.status}"
            )
        q = [result.leader.q, result.follower.q] if self.leader == 0 else [result.follower.q, result.leader.q]
        self.joints_cmd = (q[0].copy(), q[1].copy())
        return q

    def commands(self, observation: Observation) -> list[RobotCommand]:
        """Algorithms 1 and 2 for one period."""
        r0, r1 = observation.robots
        decision = self.decision
        velocities = (self._base_velocity(0, r0.pose, decision), self._base_velocity(1, r1.pose, decision))
        # The paper's forward kinematics g^B predicts where each base will be after this period;
        # the arms are solved for that pose so base and arm commands leave together.
        predict, dt, ramps = self.drive.predict, self.dt_s, self.drives_ramp
        predicted = (
            predict(r0.pose, (r0.v, r0.omega), velocities[0], dt, ramps),
            predict(r1.pose, (r1.v, r1.omega), velocities[1], dt, ramps),
        )
        q_prev = (r0.joints, r1.joints)
        if self.predict_roles:
            # leader=auto by predicted tracking error: solve Algorithm 2 both ways, keep the better
            options = {lead: self._solve(predicted, q_prev, dt, lead) for lead in (0, 1)}
            costs = tuple(
                options[lead].leader.target_residual_m + options[lead].follower.target_residual_m for lead in (0, 1)
            )
            new_leader = self.selector.leader_index(decision.targets, costs)
            result = options[new_leader]
        else:
            new_leader = self.selector.leader_index(decision.targets)
            result = self._solve(predicted, q_prev, dt, new_leader)
        if new_leader != self.leader:
            self.role_switches += 1
            self.events.add(observation.time_s, "info", f"leader role passes to robot{new_leader + 1}")
            self.leader = new_leader
        lead = self.leader
        solved = (result.leader, result.follower) if lead == 0 else (result.follower, result.leader)
        for a in (lead, 1 - lead):  # the leader's word first, as the log has always had it
            res = solved[a]
            if not res.feasible:
                self.ik_failures += 1
                role = "leader" if a == lead else "follower"
                self.events.add(observation.time_s, "warning", f"robot{a + 1} {role} IK infeasible: {res.status}")
        self.ik_time = (result.leader.solve_time_s, result.follower.solve_time_s)
        q0, q1 = solved[0].q, solved[1].q
        self.joints_cmd = (q0, q1)
        self._commanded = True
        (v0, w0), (v1, w1) = velocities
        return [RobotCommand(v0, w0, q0), RobotCommand(v1, w1, q1)]

    def _base_velocity(self, a: int, pose: Pose2D, decision: SyncDecision) -> tuple[float, float]:
        """Robot ``a``'s (v [m/s], omega [rad/s]) toward its target, scaled and limited; zero when stopped."""
        if decision.stopped[a]:
            return 0.0, 0.0
        p = decision.targets[a]
        base = self.bases[a]
        v, omega = base.command(pose, self._target_rows[a][p], p)
        scale = decision.speed_scale[a]
        v, omega = v * scale, (omega * scale if base.turn_rate_scales_with_speed else omega)
        return self.drive.limit(v, omega)

    def observe(self, observation: Observation, first: bool = False) -> None:
        """The sync policy's decision for the next period, from the bases after this one (Algorithm 1)."""
        if not first:
            r0, r1 = observation.robots
            p0, p1 = r0.pose, r1.pose
            self.decision = self.sync.update(np.array(((p0.x, p0.y), (p1.x, p1.y))))
        self._commanded = False

    def step(self, time_s: float) -> ControllerStep:
        """Targets, stops and leader of the period just commanded (before `observe` moves them on)."""
        decision = self.decision
        if not self._commanded:
            return ControllerStep(self.joints_cmd, _NO_IK_TIME, decision.targets, (False, False), self.leader)
        stopped = decision.stopped
        # ControllerStep(joints_cmd, ik_time_s, targets, stopped, leader), positionally (a record a period)
        return ControllerStep(
            self.joints_cmd, self.ik_time, decision.targets, (bool(stopped[0]), bool(stopped[1])), self.leader
        )

    def take_events(self) -> list[ControllerEvent]:
        """Role switches and infeasible IK steps since the last call."""
        return self.events.take()

    def metrics(self) -> dict[str, Any]:
        """IK failures (infeasible steps of either arm) and role switches."""
        return {"ik_failures": self.ik_failures, "role_switches": self.role_switches}

    def _solve(self, poses, q_prev, dt_s: float, leader: int) -> LeaderFollowerResult:
        """Algorithm 2 with robot ``leader`` leading, both robots warm-started from their own joints."""
        lead, follow = leader, 1 - leader
        goals = (self._desired_ee(0, poses[0]), self._desired_ee(1, poses[1]))
        return self.lf.solve(
            poses[lead], poses[follow], goals[lead], goals[follow], q_prev[lead], q_prev[follow], dt_s,
            self.load_length_m,
        )

    def _desired_ee(self, a: int, pose: Pose2D, decision: SyncDecision | None = None) -> np.ndarray:
        """Projection of the arm's nominal point (ahead of the base) onto T_a (paper Sec. III-B).

        The projection is searched near robot ``a``'s target in ``decision`` (default: this period's).
        """
        nominal = pose.to_world(self._nominal_base)
        p = (decision or self.decision).targets[a]
        return self.curves[a].project(nominal, p - 2, p).point
