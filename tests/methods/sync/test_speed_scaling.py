import math

import numpy as np
import pytest

from methods.errors import ConfigError, HarnessError
from methods.planning.polyline import Polyline
from methods.robot_state import Pose2D, wrap_angle
from methods.sync.no_sync import NoSync
from methods.sync.speed_scaling import SpeedScaling
from methods.sync.stop_and_sync import StopAndSync
from methods.unicycle import integrate_unicycle

RHO, V, DT = 0.152, 0.2, 0.08


def paper_targets(n_line=5, n_arc=20):
    """The paper's semicircle between two 1 m lines, radius 1.0 (robot1) and 1.65 (robot2)."""
    out = []
    for r in (1.0, 1.65):
        pts = [(r, -1 + i / n_line) for i in range(n_line)]
        pts += [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi, n_arc + 1)]
        pts += [(-r, -i / n_line) for i in range(1, n_line + 1)]
        out.append(pts)
    return np.array(out)


def straight_targets(n=12):
    """Two parallel lines 0.65 m apart; robot2's spacing is 1.6x robot1's (it has farther to go)."""
    s1 = np.linspace(0.0, 2.0, n)
    s2 = np.linspace(0.0, 3.2, n)
    return np.array([np.c_[s1, np.zeros(n)], np.c_[s2, np.full(n, 0.65)]])


def run(policy, targets, start_offsets=(0.0, 0.0), steps=4000):
    """Unicycle loop with pure-pursuit steering (omega = v * curvature, so scaling v keeps the path)."""
    heads = [math.atan2(*(targets[a, 1] - targets[a, 0])[::-1]) for a in range(2)]
    poses = [
        Pose2D(
            targets[a, 0, 0] - start_offsets[a] * math.cos(heads[a]),
            targets[a, 0, 1] - start_offsets[a] * math.sin(heads[a]),
            heads[a],
        )
        for a in range(2)
    ]
    dec = policy.reset(targets, RHO)
    log = []
    for _ in range(steps):
        if dec.done:
            break
        row = {"dec": dec, "v": []}
        for a in range(2):
            p, t = poses[a], targets[a, dec.targets[a]]
            v = 0.0 if dec.stopped[a] else V * dec.speed_scale[a]
            dist = math.hypot(t[0] - p.x, t[1] - p.y)
            alpha = wrap_angle(math.atan2(t[1] - p.y, t[0] - p.x) - p.theta)
            omega = float(np.clip(v * 2.0 * math.sin(alpha) / max(dist, 1e-6), -1.82, 1.82))
            poses[a] = integrate_unicycle(p, v, omega, DT)
            row["v"].append(v)
        row["xy"] = np.array([[p.x, p.y] for p in poses])
        log.append(row)
        dec = policy.update(row["xy"])
    return dec, log


def waypoint_lag(log, targets):
    """Largest difference of the two robots' continuous waypoint parameter (segment + fraction)."""
    lines = [Polyline(targets[a]) for a in range(2)]
    lag = 0.0
    for r in log:
        u = []
        for a in range(2):
            proj = lines[a].project(r["xy"][a])
            u.append(proj.segment + proj.fraction)
        lag = max(lag, abs(u[0] - u[1]))
    return lag


@pytest.mark.parametrize("targets", [paper_targets(), straight_targets()], ids=["arc", "straight"])
@pytest.mark.parametrize(
    "offsets", [(0.0, 0.0), (0.0, 0.25), (0.25, 0.0)], ids=["together", "robot2-behind", "robot1-behind"]
)
def test_no_stop_before_goal_bounded_scale_rate_and_in_step(targets, offsets):
    policy = SpeedScaling(nominal_speed_mps=V, max_accel_mps2=0.25, dt_s=DT, min_scale=0.2)
    dec, log = run(policy, targets, offsets)
    n_d = targets.shape[1]
    assert dec.done
    assert sum(r["dec"].advanced for r in log) + dec.advanced >= n_d - 2
    for r in log:
        for a in range(2):
            if r["v"][a] == 0.0:  # only a robot that has arrived at its goal may stand still
                assert r["dec"].stopped[a] and r["dec"].targets[a] == n_d - 1
            else:
                assert r["v"][a] >= 0.2 * V - 1e-12
    scales = np.array([r["dec"].speed_scale for r in log if not any(r["dec"].stopped)])
    assert np.abs(np.diff(scales, axis=0)).max() <= policy.max_scale_step + 1e-12
    # Stop-and-Sync stands robots still; speed scaling never does, and keeps them in step as well.
    _, log_stop = run(StopAndSync(), targets, offsets)
    assert any(min(r["v"]) == 0.0 for r in log_stop[: len(log_stop) // 2])
    _, log_free = run(NoSync(), targets, offsets)
    # After the start-up transient (a start offset cannot be undone without stopping), the robots
    # are at least as well in step as with Stop-and-Sync, and far better than unsynchronised.
    lag = waypoint_lag(log[len(log) // 4 :], targets)
    assert lag <= 1.1 * waypoint_lag(log_stop[len(log_stop) // 4 :], targets) + 0.02
    assert lag < 0.25 * waypoint_lag(log_free[len(log_free) // 4 :], targets)


def test_scale_follows_the_distance_ratio_without_oscillating():
    policy = SpeedScaling(nominal_speed_mps=V, max_accel_mps2=0.25, dt_s=DT, min_scale=0.2)
    _, log = run(policy, paper_targets())
    s1 = np.array([r["dec"].speed_scale[0] for r in log if not any(r["dec"].stopped)])
    # On the semicircle the inner robot has 1/1.65 of the outer's path: its scale settles there.
    mid = s1[len(s1) // 3 : 2 * len(s1) // 3]
    # The bases stay 0.65 m apart radially as on the paper's figure (Stop-and-Sync: about 7 mm).
    assert max(abs(np.linalg.norm(r["xy"][0] - r["xy"][1]) - 0.65) for r in log) < 0.01
    assert np.median(mid) == pytest.approx(1 / 1.65, abs=0.03)
    # Direction reversals of the scale are few (no chattering around the ratio).
    d = np.diff(s1)
    d = d[np.abs(d) > 1e-3]
    reversals = int(np.sum(np.sign(d[1:]) != np.sign(d[:-1])))
    assert reversals <= 6


def test_early_robot_steers_to_next_target_and_is_latched():
    # Robot1 already sits at its target 1; robot2 is far from its own.
    targets = np.array([[[0, 0], [0.1, 0], [1.0, 0], [2.0, 0]], [[0, 1], [1.0, 1], [2.0, 1], [3.0, 1]]], float)
    policy = SpeedScaling(nominal_speed_mps=V, dt_s=DT, min_scale=0.1, max_accel_mps2=10.0)
    policy.reset(targets, RHO)
    dec = policy.update(np.array([[0.1, 0.0], [0.0, 1.0]]))
    assert dec.targets == (2, 1) and not any(dec.stopped) and not dec.advanced
    assert 0.1 <= dec.speed_scale[0] < dec.speed_scale[1] == 1.0
    # Robot1 passes its target 2 while robot2 is still on its way: it counts at the next advance.
    dec = policy.update(np.array([[1.0, 0.0], [0.5, 1.0]]))
    dec = policy.update(np.array([[1.3, 0.0], [1.0, 1.0]]))
    assert dec.advanced and dec.targets == (3, 2)


def test_last_target_stops_the_arrived_robot_and_done_needs_both():
    targets = np.array([[[0, 0], [1.0, 0]], [[0, 1], [2.0, 1]]], float)
    policy = SpeedScaling(nominal_speed_mps=V, max_accel_mps2=10.0)
    policy.reset(targets, RHO)
    dec = policy.update(np.array([[1.0, 0.0], [1.0, 1.0]]))
    assert dec.stopped == (True, False) and dec.speed_scale[0] == 0.0 and dec.speed_scale[1] == 1.0
    assert not dec.done
    dec = policy.update(np.array([[1.0, 0.0], [2.0, 1.0]]))
    assert dec.done and dec.advanced


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"nominal_speed_mps": 0.0}, "nominal_speed_mps"),
        ({"max_accel_mps2": -1.0}, "max_accel_mps2"),
        ({"dt_s": 0.0}, "dt_s"),
        ({"min_scale": 0.0}, "min_scale"),
        ({"min_scale": 1.5}, "min_scale"),
        ({"lookahead_targets": 0}, "lookahead_targets"),
    ],
)
def test_bad_arguments(kwargs, key):
    with pytest.raises(ConfigError) as err:
        SpeedScaling(**({"nominal_speed_mps": V} | kwargs))
    assert err.value.key == key


def test_update_before_reset_and_bad_targets():
    with pytest.raises(HarnessError):
        SpeedScaling(V).update(np.zeros((2, 2)))
    with pytest.raises(ConfigError):
        SpeedScaling(V).reset(np.zeros((2, 1, 2)), RHO)
