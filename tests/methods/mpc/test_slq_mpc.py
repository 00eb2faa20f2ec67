import math

import numpy as np
import pytest

from methods.errors import ConfigError
from methods.ik.arm_model import ArmModel
from methods.mpc.omx_kinematics import OmxKinematics
from methods.mpc.slq_mpc import SlqMpc
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle
from sims.assets import urdf_path

#: Arm configuration with the end effector 0.15 m ahead of the base centre at z = 0.2 m.
Q0 = np.array([0.0, 0.08599610, 0.89377138, -0.97976748])
DT = 0.08


@pytest.fixture(scope="module")
def kin():
    return OmxKinematics.from_arm_model(ArmModel.from_urdf(urdf_path()))


def paper_path(r, n_line=5, n_arc=20, z=0.2):
    pts = [(r, -1 + i / n_line) for i in range(n_line)]
    pts += [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi, n_arc + 1)]
    pts += [(-r, -i / n_line) for i in range(1, n_line + 1)]
    return np.array([(x, y, z) for x, y in pts])


def random_problem(mpc, seed):
    rng = np.random.default_rng(seed)
    x0 = np.concatenate([rng.uniform(-1, 1, 2), [rng.uniform(-3, 3)], Q0 + rng.normal(0, 0.3, 4)])
    us = rng.uniform(-1.1, 1.1, (mpc.horizon, 6)) * mpc.input_upper  # some beyond the limits
    xs = mpc.rollout(x0, us)
    ref = mpc.model.end_effector(xs[1:], jacobian=False)[0] + rng.normal(0, 0.05, (mpc.horizon, 3))
    return x0, xs, us, ref


def test_q0_is_a_reachable_start(kin):
    np.testing.assert_allclose(kin.fk(Q0), [0.15, 0.0, 0.2], atol=1e-6)


@pytest.mark.parametrize("pitch_weight", [0.0, 3.0])
def test_cost_gradients_match_finite_differences(kin, pitch_weight):
    mpc = SlqMpc(paper_path(1.0), kin, horizon=6, terminal_scale=2.0, barrier_mu=0.05, pitch_weight=pitch_weight)
    _, xs, us, ref = random_problem(mpc, 1)
    terms = mpc.quadratise(xs, us, ref)
    eps = 1e-6
    for t in range(1, mpc.horizon + 1):
        for i in range(7):
            xp, xm = xs.copy(), xs.copy()
            xp[t, i] += eps
            xm[t, i] -= eps
            fd = (mpc.cost(xp, us, ref) - mpc.cost(xm, us, ref)) / (2 * eps)
            assert terms["lx"][t, i] == pytest.approx(fd, rel=1e-5, abs=1e-6)
    for t in range(mpc.horizon):
        for i in range(6):
            up, um = us.copy(), us.copy()
            up[t, i] += eps
            um[t, i] -= eps
            fd = (mpc.cost(xs, up, ref) - mpc.cost(xs, um, ref)) / (2 * eps)
            # The input Hessian is diagonal and exact: compare with differences of the gradient.
            fd2 = (mpc.quadratise(xs, up, ref)["lu"][t, i] - mpc.quadratise(xs, um, ref)["lu"][t, i]) / (2 * eps)
            assert terms["lu"][t, i] == pytest.approx(fd, rel=1e-5, abs=1e-6)
            assert terms["luu"][t, i] == pytest.approx(fd2, rel=1e-5, abs=1e-6)
    np.testing.assert_array_equal(terms["lx"][0], 0.0)


def test_gauss_newton_hessian_is_exact_at_zero_residual(kin):
    mpc = SlqMpc(paper_path(1.0), kin, horizon=4, barrier_mu=0.05, pitch_weight=1.0)
    _, xs, us, _ = random_problem(mpc, 2)
    ref = mpc.model.end_effector(xs[1:], jacobian=False)[0]  # zero tracking residual
    terms = mpc.quadratise(xs, us, ref)
    eps = 1e-4
    t = 2
    for i in range(7):
        for j in range(7):

            def c(di, dj, i=i, j=j):
                x = xs.copy()
                x[t, i] += di
                x[t, j] += dj
                return mpc.cost(x, us, ref)

            fd = (c(eps, eps) - c(eps, -eps) - c(-eps, eps) + c(-eps, -eps)) / (4 * eps * eps)
            assert terms["lxx"][t, i, j] == pytest.approx(fd, rel=1e-3, abs=1e-3)


def test_slq_iterations_reach_a_stationary_point(kin):
    mpc = SlqMpc(paper_path(1.0), kin, horizon=8, convergence_tolerance=0.0)
    x0, _, us0, ref = random_problem(mpc, 3)
    us0 = 0.3 * np.clip(us0, mpc.input_lower, mpc.input_upper)

    def total(u_flat):
        u = u_flat.reshape(us0.shape)
        return mpc.cost(mpc.rollout(x0, u), u, ref)

    def grad(u):
        eps = 1e-6
        g = np.zeros(u.size)
        for k in range(u.size):
            e = np.zeros(u.size)
            e[k] = eps
            g[k] = (total(u.ravel() + e) - total(u.ravel() - e)) / (2 * eps)
        return g

    g0 = np.linalg.norm(grad(us0))
    costs = []
    u = us0
    for _ in range(6):
        _, u, cost = mpc.solve(x0, u, ref, 5)
        costs.append(cost)
    assert all(b <= a + 1e-12 for a, b in zip(costs, costs[1:], strict=False))  # monotone
    assert costs[-1] < total(us0.ravel())
    assert np.linalg.norm(grad(u)) < 1e-3 * g0


@pytest.mark.parametrize("radius", [1.0, 1.65])
def test_tracks_the_paper_reference_within_limits(kin, radius):
    mpc = SlqMpc(paper_path(radius), kin, nominal_speed_mps=0.15, horizon=20, iterations=3)
    pose, q, t = Pose2D(radius, -1.15, math.pi / 2), Q0.copy(), 0.0
    mpc.reset(pose, q)
    errors = []
    while not mpc.finished(pose, q, t) and t < mpc.reference.duration_s + 5.0:
        assert t < mpc.reference.duration_s or errors  # never finished before the reference ends
        cmd = mpc.command(pose, q, t)
        assert abs(cmd.v) <= 0.26 and abs(cmd.omega) <= 1.82
        assert np.all(np.abs(cmd.joints - q) <= 4.0 * DT + 1e-12)
        assert np.all(cmd.joints >= mpc.joint_lower) and np.all(cmd.joints <= mpc.joint_upper)
        pose = integrate_unicycle(pose, cmd.v, cmd.omega, DT)
        q, t = cmd.joints, t + DT
        errors.append(np.linalg.norm(pose.to_world(kin.fk(q)) - mpc.reference.sample(np.array([t]))[0]))
    assert mpc.finished(pose, q, t)
    assert t >= mpc.reference.duration_s
    assert np.sqrt(np.mean(np.square(errors))) < 0.005
    assert max(errors) < 0.02


def test_recovers_from_an_offset_start(kin):
    mpc = SlqMpc(paper_path(1.0), kin)
    pose, q, t = Pose2D(1.1, -1.25, 0.5), Q0.copy(), 0.0
    errors = []
    for _ in range(100):
        cmd = mpc.command(pose, q, t)
        pose = integrate_unicycle(pose, cmd.v, cmd.omega, DT)
        q, t = cmd.joints, t + DT
        errors.append(np.linalg.norm(pose.to_world(kin.fk(q)) - mpc.reference.sample(np.array([t]))[0]))
    assert errors[0] > 0.1 and max(errors[-25:]) < 0.01


def test_warm_start_shifts_the_previous_solution(kin):
    mpc = SlqMpc(paper_path(1.0), kin, horizon=20, iterations=2, cold_start_iterations=7)
    u, its = mpc._warm_start(0.0)
    assert its == 7 and not u.any()
    pose = Pose2D(1.0, -1.15, math.pi / 2)
    mpc.command(pose, Q0, 0.0)
    assert mpc.last_iterations <= 7
    previous = mpc._u_nominal.copy()
    u, its = mpc._warm_start(DT)
    assert its == 2
    np.testing.assert_array_equal(u[:-1], previous[1:])
    np.testing.assert_array_equal(u[-1], previous[-1])
    assert mpc._warm_start(30 * DT)[1] == 7  # too long ago: cold
    mpc.reset(pose, Q0)
    assert mpc._warm_start(DT)[1] == 7


def test_joint_limits_hold_when_the_reference_is_out_of_reach(kin):
    far = np.array([[0.0, 0.0, 0.9], [0.01, 0.0, 0.9]])  # 0.9 m high: unreachable
    mpc = SlqMpc(far, kin, nominal_speed_mps=0.01, barrier_mu=1e-2)
    pose, q, t = Pose2D(0.0, 0.0, 0.0), Q0.copy(), 0.0
    for _ in range(60):
        cmd = mpc.command(pose, q, t)
        pose = integrate_unicycle(pose, cmd.v, cmd.omega, DT)
        q, t = cmd.joints, t + DT
        assert np.all(q >= mpc.joint_lower) and np.all(q <= mpc.joint_upper)
    assert not mpc.finished(pose, q, t + 10.0)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"horizon": 0}, "horizon"),
        ({"horizon": -3}, "horizon"),
        ({"horizon": 2.5}, "horizon"),
        ({"iterations": 0}, "iterations"),
        ({"q_weight": 0.0}, "q_weight"),
        ({"q_weight": [1.0, -1.0, 1.0]}, "q_weight"),
        ({"r_weight": [1.0, 1.0]}, "r_weight"),
        ({"r_weight": "big"}, "r_weight"),
        ({"terminal_scale": 0.0}, "terminal_scale"),
        ({"barrier_mu": 0.0}, "barrier_mu"),
        ({"barrier_delta": 0.0}, "barrier_delta"),
        ({"barrier_delta": 1.5}, "barrier_delta"),
        ({"nominal_speed_mps": 0.0}, "nominal_speed_mps"),
        ({"v_max_mps": -1.0}, "v_max_mps"),
        ({"joint_rate_max_radps": 0.0}, "joint_rate_max_radps"),
        ({"joint_lower": np.zeros(4), "joint_upper": np.zeros(4)}, "joint_lower"),
        ({"pitch_weight": -1.0}, "pitch_weight"),
        ({"convergence_tolerance": -1.0}, "convergence_tolerance"),
        ({"dt_s": 0.0}, "dt_s"),
        ({"waypoint_times_s": np.array([0.0, 1.0])}, "waypoint_times_s"),
    ],
)
def test_bad_arguments_name_the_key(kin, kwargs, key):
    with pytest.raises(ConfigError) as err:
        SlqMpc(paper_path(1.0), kin, **kwargs)
    assert err.value.key == key


def test_bad_waypoints(kin):
    with pytest.raises(ConfigError) as err:
        SlqMpc(np.zeros((1, 3)), kin)
    assert err.value.key == "waypoints"


def test_arm_limits_and_synchronised_reference_arguments():
    from methods.backend_protocol import RobotLimits

    arm = ArmModel.from_urdf(urdf_path())
    limits = RobotLimits(0.2, 1.5, 1.0, 4.0, 0.033, 0.287, arm.lower * 0.5, arm.upper * 0.5, np.full(4, 3.0))
    paths = np.stack([paper_path(1.0), paper_path(1.65)])
    mpcs = [
        SlqMpc(
            paths[a], arm=arm, limits=limits, nominal_speed_mps=0.15, synchronised_reference=True, group_waypoints=paths
        )
        for a in range(2)
    ]
    np.testing.assert_allclose(mpcs[0].input_upper, [0.2, 1.5, 3, 3, 3, 3])
    np.testing.assert_allclose(mpcs[0].joint_upper, arm.upper * 0.5)
    np.testing.assert_array_equal(mpcs[0].reference.times_s, mpcs[1].reference.times_s)
    assert mpcs[1].reference.duration_s == pytest.approx(mpcs[0].reference.duration_s)
    own = SlqMpc(paths[0], arm=arm, nominal_speed_mps=0.15)
    assert own.reference.duration_s < mpcs[0].reference.duration_s  # the inner path alone is shorter
    np.testing.assert_allclose(own.joint_lower, arm.lower)
    alone = SlqMpc(paths[0], arm=arm, synchronised_reference=True, nominal_speed_mps=0.15)
    np.testing.assert_allclose(alone.reference.times_s, own.reference.times_s)  # a group of one: its own speed


def test_explicit_speed_limits_take_effect_under_the_robot_limits_and_are_refused_above():
    """``method.v_max_mps=0.01`` bounds the MPC's |v| (the robot's limit used to replace it); above it, an error."""
    from methods.backend_protocol import RobotLimits
    from methods.ik.arm_model import ArmModel
    from sims.assets import urdf_path

    arm = ArmModel.from_urdf(urdf_path())
    limits = RobotLimits(0.26, 1.82, 1.0, 4.0, 0.033, 0.287, arm.lower, arm.upper, np.full(4, 4.0))
    path = paper_path(1.0)
    slow = SlqMpc(path, arm=arm, limits=limits, v_max_mps=0.01, omega_max_radps=0.5)
    np.testing.assert_allclose(slow.input_upper[:2], [0.01, 0.5])
    slow.reset(Pose2D(*path[0, :2], 0.0), np.zeros(4))
    cmd = slow.command(Pose2D(*path[0, :2], 0.0), np.zeros(4), 5.0)
    assert abs(cmd.v) <= 0.01 + 1e-12
    with pytest.raises(ConfigError) as err:
        SlqMpc(path, arm=arm, limits=limits, v_max_mps=0.3)
    assert err.value.key == "v_max_mps" and "robot.max_linear_mps = 0.26" in err.value.problem
