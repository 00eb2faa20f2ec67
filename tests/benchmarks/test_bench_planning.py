"""Benchmarks of the OMPL planning pipeline on the shipped obstacle worlds.

Each round is one whole `build_trajectories` call with the next seed (footprint set-up, search,
smoothing, resampling, independent re-check), so the reported median is over seeds. The search
time alone, the roadmap size and the path length go into ``extra_info``. The default form runs
5 seeds per world and planner; the slow form 20. The table of ``python -m bench.plan_benchmark``
gives the same figures over all planners.

Run ``pytest tests/benchmarks/test_bench_planning.py --benchmark-only -s`` to see the table.
"""

import copy
import itertools
import statistics

import pytest

from bench.plan_benchmark import load_group, planner_settings
from methods.errors import PlanningError
from methods.planning import build_trajectories

WORLDS = ("corridor_bend", "warehouse_aisles", "doorway", "pillar_grid", "l_bend", "slalom", "dead_end")


def _bench(benchmark, world, planner_name, seeds):
    scenario, planner = load_group("scenario", world), planner_settings(planner_name)
    seed_iter = itertools.count()
    found = []

    def setup():
        return (copy.deepcopy(scenario), planner, next(seed_iter)), {}

    def plan(scenario, planner, seed):
        try:
            found.append(build_trajectories(scenario, planner, seed).metrics)
        except PlanningError:
            found.append(None)

    benchmark.pedantic(plan, setup=setup, rounds=seeds, iterations=1)
    solved = [m for m in found if m is not None]
    benchmark.extra_info.update(
        solved=f"{len(solved)}/{len(found)}",
        search_median_s=statistics.median(m["planning_time_s"] for m in solved) if solved else None,
        roadmap_vertices_median=statistics.median(m["roadmap_vertices"] for m in solved) if solved else None,
        path_length_median_m=statistics.median(m["path_length_m"] for m in solved) if solved else None,
    )
    assert solved, f"{planner_name} solved none of {seeds} seeds of {world}"


@pytest.mark.parametrize("world", WORLDS)
def test_bench_prm(benchmark, world):
    _bench(benchmark, world, "prm", 5)


@pytest.mark.parametrize("world", WORLDS[:3])
def test_bench_prmstar(benchmark, world):
    _bench(benchmark, world, "prmstar", 3)


def _recorded_motions(world, count, seed=0):
    """Motions of the kind the search checks: from valid poses, to poses 0.3-2 m away, any headings."""
    import numpy as np

    from methods.planning.formation_footprint import FormationFootprint
    from methods.planning.scenario import Scenario

    sc = Scenario.from_mapping(load_group("scenario", world))
    fp = FormationFootprint(sc.formation, planner_settings(), sc.obstacles, sc.bounds, sc.height_m)
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = sc.bounds
    a = np.column_stack([rng.uniform(xmin, xmax, 8 * count), rng.uniform(ymin, ymax, 8 * count)])
    a = np.column_stack([a, rng.uniform(-np.pi, np.pi, len(a))])
    a = a[fp.valid_mask(a)][:count]
    d, phi = rng.uniform(0.3, 2.0, len(a)), rng.uniform(-np.pi, np.pi, len(a))
    b = np.column_stack([a[:, 0] + d * np.cos(phi), a[:, 1] + d * np.sin(phi), rng.uniform(-np.pi, np.pi, len(a))])
    return fp, a, b


@pytest.mark.parametrize("world", ["doorway", "warehouse_aisles"])
def test_bench_motion_check_speed_up(benchmark, world):
    """Per-check time of the batched (compiled when built) check against the replaced scalar one, same run.

    ``extra_info`` holds both times per check and their ratio (the issue asks for >= 10x; not
    asserted, the machine is shared).
    """
    import time

    from methods.planning.dubins_motion_checker import DubinsMotionChecker
    from tests.methods.planning.test_dubins_motion_checker import reference_forward_length

    fp, a, b = _recorded_motions(world, 400)
    checker = DubinsMotionChecker(fp, fp.turn_radius_m, 0.06)
    t0 = time.process_time()
    old = [reference_forward_length(fp, fp.turn_radius_m, 0.06, tuple(p), tuple(q)) for p, q in zip(a, b, strict=True)]
    old_s = (time.process_time() - t0) / len(a)
    new = benchmark(checker.lengths, a, b)
    new_s = benchmark.stats.stats.median / len(a)
    benchmark.extra_info.update(
        compiled=checker.kernel is not None, old_us=1e6 * old_s, new_us=1e6 * new_s, speed_up=old_s / new_s
    )
    import numpy as np

    np.testing.assert_array_equal(np.isfinite(new), np.isfinite(old))


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["prm", "ompl_prm", "prmstar", "rrtconnect"])
@pytest.mark.parametrize("world", WORLDS)
def test_bench_20_seeds(benchmark, world, planner):
    _bench(benchmark, world, planner, 20)
