"""Algorithm 2 across two bases: the rod length holds in the world frame."""

import math

import numpy as np
import pytest

from methods.ik.arm_model import ArmModel
from methods.ik.leader_follower_ik import LeaderFollowerIK
from methods.ik.proxsuite_sqp import ProxsuiteSQP
from methods.ik.slsqp_ik import SlsqpIK
from methods.robot_state import Pose2D
from sims.assets import urdf_path

LOAD_M = 0.65
DT_S = 0.08


@pytest.fixture(scope="module")
def arm():
    return ArmModel.from_urdf(urdf_path())


def _horizontal(rng, arm):
    while True:
        q = rng.uniform(arm.lower, arm.upper)
        q[0] = rng.uniform(-0.6, 0.6)
        q[3] = -(q[1] + q[2])
        if arm.within_limits(q) and arm.fk(q)[0] > 0.1:
            return q


def _scene(rng, arm):
    """Two bases whose arms, at known joints, hold a rod of LOAD_M between their end effectors."""
    q_l, q_f = _horizontal(rng, arm), _horizontal(rng, arm)
    leader_pose = Pose2D(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi))
    p_l = arm.ee_world(leader_pose, q_l)
    p_f_local = arm.fk(q_f)
    dz = p_f_local[2] - p_l[2]
    if abs(dz) >= LOAD_M:
        return None
    heading = rng.uniform(-math.pi, math.pi)
    horizontal = math.sqrt(LOAD_M**2 - dz**2)
    p_f = p_l + np.array([horizontal * math.cos(heading), horizontal * math.sin(heading), dz])
    theta = rng.uniform(-math.pi, math.pi)
    c, s = math.cos(theta), math.sin(theta)
    xy = p_f[:2] - np.array([c * p_f_local[0] - s * p_f_local[1], s * p_f_local[0] + c * p_f_local[1]])
    follower_pose = Pose2D(float(xy[0]), float(xy[1]), theta)
    np.testing.assert_allclose(arm.ee_world(follower_pose, q_f), p_f, atol=1e-12)
    return leader_pose, follower_pose, q_l, q_f, p_l, p_f


@pytest.mark.parametrize("solver_cls", [ProxsuiteSQP, SlsqpIK])
def test_rod_length_holds_in_the_world(arm, solver_cls):
    lf = LeaderFollowerIK(solver_cls(arm))
    rng = np.random.default_rng(21)
    done = followers_solved = 0
    while done < 40:
        scene = _scene(rng, arm)
        if scene is None:
            continue
        leader_pose, follower_pose, q_l, q_f, p_l, p_f = scene
        step = arm.velocity_limit * DT_S
        q_l_prev = np.clip(q_l + rng.uniform(-0.5, 0.5, 4) * step, arm.lower, arm.upper)
        q_f_prev = np.clip(q_f + rng.uniform(-0.5, 0.5, 4) * step, arm.lower, arm.upper)
        follower_target = p_f + rng.normal(scale=0.003, size=3)
        res = lf.solve(leader_pose, follower_pose, p_l, follower_target, q_l_prev, q_f_prev, DT_S, LOAD_M)
        done += 1
        assert res.leader.feasible, res.leader
        np.testing.assert_allclose(res.leader_ee_world, arm.ee_world(leader_pose, res.leader.q), atol=1e-14)
        np.testing.assert_allclose(res.leader_ee_world, p_l, atol=1e-6)
        if not res.follower.feasible:
            continue
        followers_solved += 1
        assert res.feasible
        follower_ee = arm.ee_world(follower_pose, res.follower.q)
        assert abs(np.linalg.norm(follower_ee - res.leader_ee_world) - LOAD_M) <= 1e-6
        # the follower's target residual is in its own base frame, equal to the world distance
        assert np.linalg.norm(follower_ee - follower_target) == pytest.approx(res.follower.target_residual_m, abs=1e-12)
    assert followers_solved >= 38


def test_follower_solver_can_differ(arm):
    lead, follow = ProxsuiteSQP(arm), SlsqpIK(arm)
    lf = LeaderFollowerIK(lead, follow)
    assert lf.solver is lead and lf.follower_solver is follow
    rng = np.random.default_rng(2)
    scene = None
    while scene is None:
        scene = _scene(rng, arm)
    leader_pose, follower_pose, q_l, q_f, p_l, p_f = scene
    res = lf.solve(leader_pose, follower_pose, p_l, p_f, q_l, q_f, DT_S, LOAD_M)
    assert res.feasible
    assert res.follower.target_residual_m < 1e-6  # the known joints satisfy the rod exactly


def test_leader_residual_moves_the_anchor(arm):
    """An unreachable leader target: the follower anchors to where the leader really is."""
    lf = LeaderFollowerIK(ProxsuiteSQP(arm))
    q = np.array([0.0, 0.2, 0.3, -0.5])
    leader_pose = Pose2D(0.0, 0.0, 0.0)
    follower_pose = Pose2D(0.0, -0.65, 0.0)
    far = np.array([2.0, 0.0, 0.2])
    res = lf.solve(leader_pose, follower_pose, far, np.array([0.2, -0.65, 0.2]), q, q, DT_S, LOAD_M)
    assert not res.leader.feasible
    assert not res.feasible
    np.testing.assert_allclose(res.leader_ee_world, arm.ee_world(leader_pose, res.leader.q), atol=1e-14)
    if res.follower.feasible:
        follower_ee = arm.ee_world(follower_pose, res.follower.q)
        assert abs(np.linalg.norm(follower_ee - res.leader_ee_world) - LOAD_M) <= 1e-6


def _at_box_bound(arm, q, q_prev, tol_rad=1e-7):
    """Whether a joint of ``q`` sits on its limit or on the rate box around ``q_prev``."""
    reach = arm.velocity_limit * DT_S
    lower, upper = np.maximum(arm.lower, q_prev - reach), np.minimum(arm.upper, q_prev + reach)
    return bool((q - lower < tol_rad).any() or (upper - q < tol_rad).any())


@pytest.mark.parametrize("solver_cls", [ProxsuiteSQP, SlsqpIK])
def test_follower_miss_is_the_same_whichever_robot_leads(arm, solver_cls):
    """Why role exchange cannot lower the follower's error while both arms reach their points.

    A leader that reaches its desired point d_L puts the rod's anchor there; the follower's best
    point is then d_F projected onto the sphere of radius l around d_L, whose distance to d_F is
    | ||d_L - d_F|| - l |: symmetric in the two robots. Swapping the roles swaps nothing else.
    It changes the outcome only where an arm cannot get there: a leader short of its point, or a
    follower stopped by a joint limit or its rate box (about 2% of these scenes).
    """
    lf = LeaderFollowerIK(solver_cls(arm))
    rng = np.random.default_rng(5)
    compared = 0
    for _ in range(60):
        scene = _scene(rng, arm)
        if scene is None:
            continue
        pose_1, pose_2, q_1, q_2, p_1, p_2 = scene
        d_1, d_2 = p_1 + rng.normal(scale=0.003, size=3), p_2 + rng.normal(scale=0.003, size=3)
        expected = abs(np.linalg.norm(d_1 - d_2) - LOAD_M)
        one_leads = lf.solve(pose_1, pose_2, d_1, d_2, q_1, q_2, DT_S, LOAD_M)
        two_leads = lf.solve(pose_2, pose_1, d_2, d_1, q_2, q_1, DT_S, LOAD_M)
        if not (one_leads.feasible and two_leads.feasible):
            continue  # a point out of reach: there the role can matter
        if _at_box_bound(arm, one_leads.follower.q, q_2) or _at_box_bound(arm, two_leads.follower.q, q_1):
            continue  # so it can where a follower's bound is active
        compared += 1
        assert one_leads.leader.target_residual_m <= 1e-6 and two_leads.leader.target_residual_m <= 1e-6
        assert one_leads.follower.target_residual_m == pytest.approx(expected, abs=2e-6)
        assert two_leads.follower.target_residual_m == pytest.approx(expected, abs=2e-6)
    assert compared >= 30
