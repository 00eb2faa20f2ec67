"""The trial controllers run without Hydra, a simulator or the harness: a fake backend steps them here."""

from __future__ import annotations

import math

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.base_tracking.proportional_navigation import ProportionalNavigation
from methods.control import LeaderFollowerController, Observation, RobotObservation, WholeBodyMpcController
from methods.control.trial_controller import home_joints
from methods.ik.arm_model import ArmModel
from methods.ik.leader_follower_ik import LeaderFollowerIK
from methods.ik.reach_disc import reach_disc
from methods.ik.slsqp_ik import SlsqpIK
from methods.mpc.slq_mpc import SlqMpc
from methods.planning.polyline import Polyline
from methods.robot_state import Pose2D
from methods.sync.leader_selection import LeaderSelection
from methods.sync.stop_and_sync import StopAndSync
from methods.unicycle import integrate_unicycle
from sims.assets import urdf_path

DT_S = 0.08
ROD_M = 0.65
HEIGHT_M = 0.2


def _arm_and_limits():
    arm = ArmModel.from_urdf(urdf_path())
    limits = RobotLimits(0.26, 1.82, 1.0, 4.0, 0.033, 0.287, arm.lower, arm.upper, np.full(4, 4.0))
    return arm, limits


def _straight_line(n: int = 9):
    """Both robots' end-effector waypoints along +x, ROD_M apart in y, 0.25 m spacing."""
    x = np.arange(n) * 0.25
    return np.stack([np.column_stack([x, np.full(n, y), np.full(n, HEIGHT_M)]) for y in (0.0, ROD_M)])


class _FakeWorld:
    """Ideal kinematics: each base drives its (v, omega) arc, each arm reaches its joint targets."""

    def __init__(self, arm, poses, joints):
        self.arm, self.poses, self.joints, self.vel, self.time_s = arm, list(poses), list(joints), [(0.0, 0.0)] * 2, 0.0

    def observation(self) -> Observation:
        robots = tuple(RobotObservation(p, v[0], v[1], q.copy()) for p, v, q in zip(self.poses, self.vel, self.joints,
                                                                                       strict=True))
        return Observation(self.time_s, robots)

    def step(self, commands):
        for a, cmd in enumerate(commands):
            self.poses[a] = integrate_unicycle(self.poses[a], cmd.v, cmd.omega, DT_S)
            self.vel[a], self.joints[a] = (cmd.v, cmd.omega), np.asarray(cmd.joints, dtype=float)
        self.time_s += DT_S

    def rod_length_m(self) -> float:
        ee = [self.arm.ee_world(p, q) for p, q in zip(self.poses, self.joints, strict=True)]
        return float(np.linalg.norm(ee[0] - ee[1]))


def _run(controller, world, steps: int = 600):
    controller.observe(world.observation(), first=True)
    lengths = []
    for _ in range(steps):
        if controller.done:
            break
        world.step(controller.commands(world.observation()))
        lengths.append(world.rod_length_m())
        controller.observe(world.observation())
    return lengths


def _leader_follower(link=None):
    arm, limits = _arm_and_limits()
    disc = reach_disc(arm, HEIGHT_M, 0.005)
    waypoints = _straight_line()
    targets = waypoints[:, :, :2] - np.array([disc.center_base_xy[0], 0.0])
    curves = [Polyline(waypoints[a]) for a in range(2)]
    controller = LeaderFollowerController(
        waypoints, curves, targets, [ProportionalNavigation(0.2, 6.0, DT_S, 1.82) for _ in range(2)], StopAndSync(),
        LeaderFollowerIK(SlsqpIK(arm), link=link), LeaderSelection("robot1", waypoints),
        predict_roles=False, arm_offset_xy=disc.center_base_xy, reach_radius_m=0.4 * disc.radius_m,
        load_length_m=ROD_M, dt_s=DT_S, limits=limits, drives_ramp=False, home_joints=home_joints(arm.lower, arm.upper),
    )
    poses = tuple(Pose2D(float(targets[a, 0, 0]), float(targets[a, 0, 1]), 0.0) for a in range(2))
    return arm, controller, _FakeWorld(arm, poses, controller.start(poses))


def test_the_leader_follower_controller_keeps_the_rod_length_to_the_goal():
    arm, controller, world = _leader_follower()
    lengths = _run(controller, world)
    assert controller.done and controller.progress_fraction == 1.0
    assert max(abs(length - ROD_M) for length in lengths) < 1e-6
    assert controller.metrics() == {"ik_failures": 0, "role_switches": 0}
    step = controller.step(world.time_s)
    assert step.leader == 0 and step.targets is not None


def test_the_follower_reads_the_leader_only_through_the_link():
    """A link that reports the leader's end effector 5 mm off in y: the rod is 5 mm off by as much."""
    arm, controller, world = _leader_follower(link=lambda ee: ee + np.array([0.0, 0.005, 0.0]))
    lengths = _run(controller, world, steps=30)
    assert abs(np.median(lengths) - (ROD_M + 0.005)) < 1e-3


def test_the_whole_body_controller_tracks_its_references_to_the_goal():
    arm, limits = _arm_and_limits()
    waypoints = _straight_line(5)
    mpcs = [SlqMpc(waypoints[a], arm=arm, limits=limits, dt_s=DT_S, group_waypoints=waypoints) for a in range(2)]
    controller = WholeBodyMpcController(waypoints, mpcs, LeaderFollowerIK(SlsqpIK(arm)), load_length_m=ROD_M,
                                        home_joints=home_joints(arm.lower, arm.upper))
    disc = reach_disc(arm, HEIGHT_M, 0.005)
    poses = tuple(Pose2D(float(waypoints[a, 0, 0] - disc.center_base_xy[0]), float(waypoints[a, 0, 1]), 0.0)
                  for a in range(2))
    world = _FakeWorld(arm, poses, controller.start(poses))
    lengths = _run(controller, world)
    assert controller.done
    assert max(abs(length - ROD_M) for length in lengths) < 0.01
    assert math.isfinite(controller.step(world.time_s).references[0][0])
