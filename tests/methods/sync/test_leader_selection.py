import math

import numpy as np
import pytest

from methods.errors import ConfigError
from methods.sync.leader_selection import LeaderSelection

HALF = 0.325  # half the rod: the paths lie 0.65 m apart


def s_curve(radius=1.2, ds=0.1, straight=1.0):
    """Pair of parallel S paths: straight, 90 deg left turn, 90 deg right turn, straight.

    Robot1 drives on the left of the centre line, robot2 on the right, so robot1 is inside on
    the left turn and robot2 on the right turn.
    """
    pts, heads = [], []
    x, y, h = 0.0, 0.0, 0.0
    n_s = int(straight / ds)
    n_a = int(round(0.5 * math.pi * radius / ds))
    plan = [(0.0, n_s), (1.0 / radius, n_a), (-1.0 / radius, n_a), (0.0, n_s)]
    pts.append((x, y))
    heads.append(h)
    for kappa, n in plan:
        for _ in range(n):
            h_mid = h + 0.5 * kappa * ds
            x, y, h = x + ds * math.cos(h_mid), y + ds * math.sin(h_mid), h + kappa * ds
            pts.append((x, y))
            heads.append(h)
    pts, heads = np.array(pts), np.array(heads)
    normal = np.c_[-np.sin(heads), np.cos(heads)]
    return np.stack([pts + HALF * normal, pts - HALF * normal]), (n_s, n_a)


def run(selector, targets):
    selector.reset(targets)
    return [selector.update((p, p)) for p in range(1, targets.shape[1])]


def test_auto_hands_the_role_to_the_inside_robot_on_an_s_curve():
    targets, (n_s, n_a) = s_curve()
    decisions = run(LeaderSelection("auto", lookahead_targets=5, min_dwell_steps=3), targets)
    leaders = [d.leader for d in decisions]
    switches = [i for i, d in enumerate(decisions) if d.switched]
    assert len(switches) == 1  # one hand-over at the inflection, no chattering
    p_switch = switches[0] + 1
    inflection = n_s + n_a
    assert inflection - 5 <= p_switch <= inflection + 1
    assert all(leader == 0 for leader in leaders[n_s : inflection - 5])  # robot1 inside the left turn
    assert all(leader == 1 for leader in leaders[inflection + 1 : inflection + n_a])  # robot2 inside the right
    # Curvatures: left turn positive, inner larger in magnitude.
    k_left = decisions[n_s + n_a // 2].curvature_per_m
    assert k_left[0] > k_left[1] > 0
    assert k_left[0] == pytest.approx(1 / (1.2 - HALF), rel=0.05)


def test_role_is_kept_on_straights_and_reverse_s():
    targets, _ = s_curve()
    mirrored = targets[::-1]  # robot2 now on the left: inside first, then robot1
    decisions = run(LeaderSelection("auto", min_dwell_steps=3), mirrored)
    leaders = [d.leader for d in decisions]
    assert leaders[0] == 0  # straight start: the initial leader (robot1) keeps the role
    assert leaders[20] == 1  # robot2 inside the first (left) turn
    assert sum(d.switched for d in decisions) == 2


def test_fixed_modes_never_switch():
    targets, _ = s_curve()
    for mode, leader in (("robot1", 0), ("robot2", 1)):
        decisions = run(LeaderSelection(mode), targets)
        assert {d.leader for d in decisions} == {leader}
        assert not any(d.switched for d in decisions)
        assert decisions[0].follower == 1 - leader


def test_dwell_and_hysteresis_hold_the_role():
    targets, (n_s, n_a) = s_curve()
    # The first decision may pick the right leader at once; after that the dwell holds it.
    long_dwell = LeaderSelection("auto", min_dwell_steps=10_000)
    assert sum(d.switched for d in run(long_dwell, targets)) == 1
    assert sum(d.switched for d in run(long_dwell, targets[::-1])) == 1
    # Concentric arcs whose curvatures differ by less than the margin: no switch.
    theta = np.linspace(0, math.pi, 30)
    arcs = np.stack(
        [np.c_[1.0 * np.cos(theta), 1.0 * np.sin(theta)], np.c_[1.05 * np.cos(theta), 1.05 * np.sin(theta)]]
    )
    sel = LeaderSelection("auto", hysteresis=0.1, min_dwell_steps=0)
    sel.reset(arcs[::-1])  # robot1 on the outer (1.05) arc, robot2 on the inner: ratio 1.05 < 1.1
    assert not any(sel.update((p, p)).switched for p in range(1, 30))


def test_tracking_error_criterion():
    targets, _ = s_curve()
    sel = LeaderSelection(
        "auto", targets, criterion="tracking_error", hysteresis=0.2, min_dwell_steps=2, error_margin_m=0.001
    )
    assert sel.update((1, 1), (0.010, 0.009)).leader == 0  # within the margin: keep
    d = sel.update((2, 2), (0.020, 0.005))
    assert d.leader == 1 and d.switched
    assert sel.update((3, 3), (0.001, 0.030)).leader == 1  # dwell
    assert sel.update((4, 4), (0.001, 0.030)).leader == 1
    assert sel.update((5, 5), (0.001, 0.030)).leader == 0
    with pytest.raises(ConfigError):
        sel.update((6, 6))


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"mode": "both"}, "leader"),
        ({"criterion": "random"}, "leader_criterion"),
        ({"lookahead_targets": 1}, "lookahead_targets"),
        ({"hysteresis": -0.1}, "hysteresis"),
        ({"min_dwell_steps": -1}, "min_dwell_steps"),
        ({"curvature_threshold_per_m": -1.0}, "curvature_threshold_per_m"),
    ],
)
def test_bad_arguments(kwargs, key):
    with pytest.raises(ConfigError) as err:
        LeaderSelection(**kwargs)
    assert err.value.key == key


def test_update_before_reset():
    with pytest.raises(ConfigError):
        LeaderSelection("auto").update((1, 1))


def test_paper_scenario_keeps_the_inner_robot1_leading():
    out = []
    for r in (1.0, 1.65):
        pts = [(r, -1 + i / 5) for i in range(5)]
        pts += [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi, 21)]
        pts += [(-r, -i / 5) for i in range(1, 6)]
        out.append(pts)
    decisions = run(LeaderSelection("auto"), np.array(out))
    assert {d.leader for d in decisions} == {0}
    assert decisions[10].curvature_per_m[0] == pytest.approx(1.0, rel=0.02)
    assert decisions[10].curvature_per_m[1] == pytest.approx(1 / 1.65, rel=0.02)


def test_waypoints_at_construction_and_leader_index():
    targets, _ = s_curve()
    waypoints = np.concatenate([targets, np.full(targets.shape[:2] + (1,), 0.2)], axis=2)  # (2, n_d, 3)
    sel = LeaderSelection("auto", waypoints, min_dwell_steps=3)
    leaders = [sel.leader_index((p, p)) for p in range(1, targets.shape[1])]
    assert leaders[0] == 0 and leaders[-1] == 1 and sel.switches == 1


def test_outside_criterion_is_the_mirror_of_inside():
    targets, _ = s_curve()
    inside = [d.leader for d in run(LeaderSelection("auto", min_dwell_steps=3), targets)]
    outside = [d.leader for d in run(LeaderSelection("auto", criterion="outside", min_dwell_steps=3), targets)]
    turning = slice(15, 25)  # inside the first (left) turn
    assert set(inside[turning]) == {0} and set(outside[turning]) == {1}


@pytest.mark.parametrize("mode", ["robot1", "robot2"])
def test_fixed_leader_index_is_updates_leader_and_needs_a_reset(mode):
    targets, _ = s_curve()
    with pytest.raises(ConfigError, match="before reset"):
        LeaderSelection(mode).leader_index((1, 1))
    fast, full = LeaderSelection(mode, targets), LeaderSelection(mode, targets)
    for p in range(1, targets.shape[1]):
        assert fast.leader_index((p, p)) == full.update((p, p)).leader == (0 if mode == "robot1" else 1)
    assert fast.switches == full.switches == 0
