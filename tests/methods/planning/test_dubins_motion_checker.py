"""The batched motion check agrees with the per-motion check it replaced, motion by motion.

`reference_forward_length` is the replaced `DubinsMotionValidator.forward_length` (main 5f2ac70)
kept here as it was: one scalar Dubins path, a few probes, then all poses of `sample_by_piece`.
Both the NumPy batch and, when it is built, the compiled kernel must give the same validity and
the same length on thousands of random motions, in worlds with walls, pillars and a low obstacle,
with disc and box footprints.
"""

import math

import numpy as np
import pytest

from bench.plan_benchmark import planner_settings
from methods.planning import Formation, Obstacle
from methods.planning.dubins_batch import dubins_lengths, poses_at, sample_paths
from methods.planning.dubins_batch import dubins_words as batch_words
from methods.planning.dubins_motion_checker import DubinsMotionChecker
from methods.planning.dubins_path import shortest_dubins
from methods.planning.formation_footprint import FormationFootprint

_PROBES = (0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875)


def reference_forward_length(footprint, radius_m, step_m, a, b):
    """The replaced checker: length of the Dubins motion from a to b in [m], or inf."""
    path_step_m = step_m / (1.0 + footprint.lever_m / radius_m)
    path = shortest_dubins(a, b, radius_m)
    total = path.length_m
    for frac in _PROBES[: min(len(_PROBES), int(total / path_step_m))]:
        if not footprint.robots_clear(*path.pose_at(frac * total)):
            return math.inf
    return total if footprint.valid(path.sample_by_piece(path_step_m)) else math.inf


def _box(x0, y0, x1, y1, height=2.0, name="box"):
    return Obstacle(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float), height, name)


WORLDS = {
    "doorway": ((0.0, 0.0, 6.0, 5.0), (_box(2.9, 0.0, 3.1, 1.8), _box(2.9, 3.2, 3.1, 5.0))),
    "pillars_and_pallet": (
        (0.0, 0.0, 8.0, 6.0),
        (
            _box(2.0, 1.5, 2.6, 2.1),
            _box(5.0, 3.6, 5.6, 4.2),
            _box(3.5, 4.0, 4.2, 4.4, height=0.1, name="pallet"),  # below the rod: robots only
            Obstacle(np.array([[6.5, 0.5], [7.5, 1.0], [6.8, 2.0]]), 1.0, "triangle"),
        ),
    ),
}


def _motions(bounds, n, rng):
    xmin, ymin, xmax, ymax = bounds
    a = np.column_stack([rng.uniform(xmin, xmax, n), rng.uniform(ymin, ymax, n), rng.uniform(-math.pi, math.pi, n)])
    d, ang = rng.uniform(0.05, 2.5, n), rng.uniform(-math.pi, math.pi, n)
    b = np.column_stack([a[:, 0] + d * np.cos(ang), a[:, 1] + d * np.sin(ang), rng.uniform(-math.pi, math.pi, n)])
    return a, b


@pytest.mark.parametrize("world", sorted(WORLDS))
@pytest.mark.parametrize("footprint", ["disc", "box"])
def test_batched_check_agrees_with_the_replaced_one(world, footprint):
    bounds, obstacles = WORLDS[world]
    settings = planner_settings(footprint=footprint)
    fp = FormationFootprint(Formation("side_by_side", 0.65), settings, obstacles, bounds, 0.2)
    radius = fp.turn_radius_m
    rng = np.random.default_rng(7)
    a, b = _motions(bounds, 1500 if footprint == "disc" else 400, rng)
    expected = np.array(
        [reference_forward_length(fp, radius, 0.06, tuple(p), tuple(q)) for p, q in zip(a, b, strict=True)]
    )
    valid = np.isfinite(expected)
    assert 0.05 < valid.mean() < 0.95  # both kinds are exercised
    checkers = [DubinsMotionChecker(fp, radius, 0.06, compiled=False)]
    if fp.kernel() is not None:
        checkers.append(DubinsMotionChecker(fp, radius, 0.06, compiled=True))
    for checker in checkers:
        got = np.concatenate([checker.lengths(a[i : i + 97], b[i : i + 97]) for i in range(0, len(a), 97)])
        np.testing.assert_array_equal(np.isfinite(got), valid)
        np.testing.assert_allclose(got[valid], expected[valid], rtol=0, atol=1e-9)


def test_the_compiled_kernel_is_built():
    """Say so when the optional extension is missing (the NumPy fallback is then what runs)."""
    fp = FormationFootprint(Formation("side_by_side", 0.65), planner_settings(), (), (0.0, 0.0, 5.0, 5.0), 0.2)
    if fp.kernel() is None:
        pytest.skip("methods.planning._footprint_kernel is not built: pip install -e . builds it")


def test_batched_dubins_matches_the_scalar_paths():
    rng = np.random.default_rng(3)
    a, b = _motions((0.0, 0.0, 4.0, 4.0), 500, rng)
    word, pieces = batch_words(a, b, 0.625)
    lengths = dubins_lengths(a, b, 0.625)
    poses, owner = sample_paths(a, word, pieces, 0.625, 0.05)
    probes = poses_at(a, word, pieces, 0.625, np.array([0.0, 0.3, 1.0]))
    for k in range(len(a)):
        ref = shortest_dubins(tuple(a[k]), tuple(b[k]), 0.625)
        assert lengths[k] == pytest.approx(ref.length_m, abs=1e-12)
        np.testing.assert_allclose(poses[owner == k], ref.sample_by_piece(0.05)[:, :3], atol=1e-12)
        for j, f in enumerate((0.0, 0.3, 1.0)):
            np.testing.assert_allclose(probes[k, j], ref.pose_at(f * ref.length_m), atol=1e-9)
