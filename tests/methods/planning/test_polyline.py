import numpy as np
import pytest

from methods.errors import ConfigError
from methods.planning.polyline import Polyline


def test_projection_is_the_perpendicular_foot():
    line = Polyline(np.array([[0.0, 0.0, 0.2], [1.0, 0.0, 0.2], [1.0, 1.0, 0.2]]))
    proj = line.project(np.array([0.3, 0.4]))
    assert np.allclose(proj.point, [0.3, 0.0, 0.2]) and proj.segment == 0 and proj.distance == pytest.approx(0.4)
    proj = line.project(np.array([1.5, 0.7]))
    assert np.allclose(proj.point, [1.0, 0.7, 0.2]) and proj.segment == 1


def test_projection_clamps_to_the_ends_and_respects_the_window():
    line = Polyline(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))
    assert np.allclose(line.project(np.array([-1.0, 0.5])).point, [0.0, 0.0])
    assert np.allclose(line.project(np.array([0.2, 0.1]), first=1).point, [1.0, 0.0])


def test_projection_matches_brute_force_sampling():
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1, 1, size=(6, 2))
    line = Polyline(pts)
    dense = np.concatenate([np.linspace(pts[i], pts[i + 1], 2001) for i in range(5)])
    for q in rng.uniform(-1.5, 1.5, size=(20, 2)):
        assert line.project(q).distance == pytest.approx(np.min(np.linalg.norm(dense - q, axis=1)), abs=2e-3)


def test_tangents_are_unit_and_repeat_at_the_end():
    t = Polyline(np.array([[0.0, 0.0], [0.0, 2.0], [1.0, 2.0]])).tangents()
    assert np.allclose(t, [[0, 1], [1, 0], [1, 0]])


def test_needs_two_points():
    with pytest.raises(ConfigError):
        Polyline(np.zeros((1, 2)))


def test_scalar_projection_is_the_vectorised_one_to_the_bit():
    """`project`'s float loop against its NumPy form (`_project_arrays`) on random polylines and windows."""
    rng = np.random.default_rng(3)
    for trial in range(60):
        dims = 3 if trial % 3 else 2
        w = np.cumsum(rng.normal(scale=0.25, size=(int(rng.integers(2, 30)), dims)), axis=0)
        if trial % 7 == 0:
            w[len(w) // 2] = w[len(w) // 2 - 1]  # a zero-length segment
        line = Polyline(w)
        for _ in range(40):
            q = w[rng.integers(len(w))] + rng.normal(scale=0.3, size=dims)
            axes = int(rng.integers(2, dims + 1))
            first, last = int(rng.integers(-3, len(w))), int(rng.integers(0, len(w) + 3))
            fast = line.project(q, first, last, axes)
            lo = max(0, min(first, min(last, line.n_segments - 1)))
            ref = line._project_arrays(q[:axes], lo, min(last, line.n_segments - 1), axes)
            assert np.array_equal(fast.point, ref.point) and fast.segment == ref.segment
            assert fast.fraction == ref.fraction and fast.distance == ref.distance


@pytest.mark.parametrize("dims", [2, 3])
def test_scalar_projection_keeps_numpys_ties_and_nans(dims):
    """Equal distances keep the first segment, a NaN coordinate gives np.argmin's first NaN, as the array form."""
    # a zigzag whose every vertex is as far from the axis y = 0.5 as the next: exact ties in x-y
    w = np.array([[float(i), float(i % 2), 0.1 * i][:dims] for i in range(8)])
    line = Polyline(w)
    queries = [np.array([x, 0.5, 0.3][:dims]) for x in (0.5, 1.0, 2.0, 3.5, 6.0)]
    queries += [np.array([np.nan, 0.5, 0.3][:dims]), np.array([2.0, np.nan, 0.0][:dims])]
    queries += [np.array([np.inf, 0.5, 0.3][:dims]), np.array([2.0, 0.5, np.nan][:dims])]
    for q in queries:
        for axes in range(2, dims + 1):
            for first, last in ((0, 6), (2, 5), (3, 3)):
                fast = line.project(q, first, last, axes)
                ref = line._project_arrays(q[:axes], first, last, axes)
                assert np.array_equal(fast.point, ref.point, equal_nan=True) and fast.segment == ref.segment
                assert np.array_equal([fast.fraction, fast.distance], [ref.fraction, ref.distance], equal_nan=True)


def test_search_from_the_last_answer_keeps_the_first_of_a_tie_and_skips_nothing_nearer():
    """The 3-D search starts where the last one ended: a tie with an earlier segment still goes to it."""
    line = Polyline(np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [2.0, 1.0, 0.0]]))
    assert line.project(np.array([0.9, 0.2, 0.0]), 0, 2, axes=3).segment == 1  # the search now starts at 1
    tie = line.project(np.array([0.0, 0.5, 0.3]), 0, 2, axes=3)  # mirror images: segments 0 and 1 tie
    ref = line._project_arrays(np.array([0.0, 0.5, 0.3]), 0, 2, 3)
    assert tie.segment == ref.segment == 0 and np.array_equal(tie.point, ref.point) and tie.distance == ref.distance
    # a walk along a long curve, its windows around each answer: every answer the array form's
    rng = np.random.default_rng(5)
    w = np.cumsum(rng.normal(scale=0.25, size=(60, 3)), axis=0)
    line, seg = Polyline(w), 0
    for k in range(400):
        q = w[min(k // 7, 58)] + rng.normal(scale=0.2 if k % 5 else 2.0, size=3)
        fast = line.project(q, seg - 3, seg + 6, axes=3)
        lo, hi = max(0, seg - 3), min(seg + 6, line.n_segments - 1)
        ref = line._project_arrays(q, lo, hi, 3)
        assert (fast.segment, fast.fraction, fast.distance) == (ref.segment, ref.fraction, ref.distance)
        assert np.array_equal(fast.point, ref.point)
        seg = fast.segment


@pytest.mark.parametrize("scale", [1e-120, 1e-3, 1.0, 1e6])
def test_skipping_far_segments_holds_at_every_scale(scale):
    """The round-off margin scales with the coordinates; below 1e-100 m nothing is skipped."""
    rng = np.random.default_rng(11)
    w = np.cumsum(rng.normal(scale=0.25, size=(40, 3)), axis=0) * scale
    line, seg = Polyline(w), 0
    for k in range(200):
        q = w[min(k // 6, 38)] + rng.normal(scale=0.3, size=3) * scale
        fast = line.project(q, seg - 3, seg + 6, axes=3)
        ref = line._project_arrays(q, max(0, seg - 3), min(seg + 6, line.n_segments - 1), 3)
        assert (fast.segment, fast.fraction, fast.distance) == (ref.segment, ref.fraction, ref.distance)
        assert np.array_equal(fast.point, ref.point)
        seg = fast.segment
