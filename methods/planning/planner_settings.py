"""The ``planner`` group's settings: which planner, its budget, the footprint, the smoothing (checked)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from methods.errors import ConfigError, check_choice, check_in_range, check_non_negative, check_positive

#: Planner names: ``prm`` is the project's lazy PRM of forward Dubins motions (`DubinsPRM`), the
#: others are OMPL's (OMPL 2.0's Python bindings have no LazyPRM, SPARS or AIT*).
PLANNER_NAMES = ("none", "prm", "ompl_prm", "prmstar", "rrtconnect", "bitstar", "fmt")

#: Robot footprint shapes for the validity checker.
FOOTPRINTS = ("disc", "box")


@dataclass(frozen=True)
class PlannerSettings:
    """How a planning problem is solved and post-processed.

    Values live in ``conf/planner/``: ``prm.yaml`` sets every key, the other choices change what
    differs. A scenario with a given path (segments or waypoint lists) is used as is with every
    planner; the planner only runs on a scenario with a ``problem``. Keys in errors are
    unprefixed (``neighbours``); the ``planner`` registry adds the group's prefix.

    Attributes:
        name: One of `PLANNER_NAMES`; ``none`` uses the scenario's given path.
        time_limit_s: ``prm``: a safety net only (the search is bounded by ``max_roadmap_vertices``;
            hitting the time limit is a failure that says so, never a different plan). OMPL's PRM and
            PRM*: the wall-clock budget of the search for a first solution in [s] (the improvement
            after it is bounded by roadmap size); RRT-Connect, BIT*, FMT*: of their whole solve.
        neighbours: OMPL's PRM: number of nearest neighbours c each new milestone tries to connect to.
        max_roadmap_vertices: PRM: the search fails when the roadmap reaches this many vertices
            without a path (a limit that, unlike the time limit, does not depend on the machine).
        batch_positions: ``prm``: positions drawn in the first batch; each later batch doubles the roadmap.
        heading_count: ``prm``: evenly spaced headings each position carries.
        passage_fraction: ``prm``: share of the positions drawn in the world's passages (around the
            midpoints of the gaps between obstacles, `passage_points`), heading through them.
        passage_spread_m: ``prm``: standard deviation of a passage position along the passage in [m]
            (a quarter of it across).
        connect_positions: ``prm``: nearest positions whose headings each position's headings try to
            reach (and be reached from) with one forward Dubins motion.
        clearance_m: Smallest distance kept between the formation footprint and any obstacle or
            the workspace bounds in [m].
        footprint: ``disc`` (radius ``robot_radius_m``) or ``box`` (``robot_length_m`` x ``robot_width_m``,
            oriented along the robot's direction of travel).
        robot_radius_m: Radius of a disc footprint in [m] (TurtleBot3 Waffle Pi: 0.22 m).
        robot_length_m: Box footprint side along the robot's heading in [m] (0.281 m).
        robot_width_m: Box footprint side across the robot's heading in [m] (0.306 m).
        footprint_offset_m: Distance of the footprint centre behind the rod end along the robot's
            heading in [m] (0: the footprint is centred on the end effector).
        motion_check_step_m: Longest travel of any footprint point between two poses checked along a
            motion in [m]; the footprint keeps ``clearance_m`` between them too (`FormationFootprint`).
        wall_aligned_fraction: Share of roadmap samples heading along the nearest wall (the rest
            have uniform headings); see `WallAlignedSampler`.
        improve_fraction: PRM: after the first solution the roadmap grows by this share of its
            size more and is queried again, for a shorter path (0: stop at the first solution).
        simplify: Shortcut the solution (OMPL's PathSimplifier, then a greedy pass), forward motions only.
        taut_spacing_m: Then shortcut it over candidate poses this far apart along it in [m]
            (`path_shortcut.taut_path`, clearance kept; 0: not).
        min_turn_radius_m: Smallest turn radius allowed on either end-effector path in [m]; the
            load centre then turns no tighter than this plus half the load length.
    """

    name: str
    time_limit_s: float
    neighbours: int
    max_roadmap_vertices: int
    batch_positions: int
    heading_count: int
    connect_positions: int
    passage_fraction: float
    passage_spread_m: float
    clearance_m: float
    footprint: str
    robot_radius_m: float
    robot_length_m: float
    robot_width_m: float
    footprint_offset_m: float
    motion_check_step_m: float
    wall_aligned_fraction: float
    improve_fraction: float
    simplify: bool
    taut_spacing_m: float
    min_turn_radius_m: float

    def __post_init__(self) -> None:
        check_choice("name", self.name, PLANNER_NAMES)
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type == "float" and isinstance(value, int) and not isinstance(value, bool):
                object.__setattr__(self, f.name, float(value))
            elif f.type == "float" and not isinstance(value, float):
                raise ConfigError(f.name, f"must be a number, got {value!r}")
        check_positive("time_limit_s", self.time_limit_s)
        if isinstance(self.neighbours, bool) or not isinstance(self.neighbours, int) or self.neighbours < 1:
            raise ConfigError("neighbours", f"must be an integer >= 1, got {self.neighbours!r}")
        for key, low, high in (
            ("max_roadmap_vertices", 2, 1_000_000),
            ("batch_positions", 1, 100_000),
            ("heading_count", 1, 64),
            ("connect_positions", 1, 200),
        ):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
                raise ConfigError(key, f"must be an integer in [{low}, {high}], got {value!r}")
        check_non_negative("clearance_m", self.clearance_m)
        check_choice("footprint", self.footprint, FOOTPRINTS)
        check_positive("robot_radius_m", self.robot_radius_m)
        check_positive("robot_length_m", self.robot_length_m)
        check_positive("robot_width_m", self.robot_width_m)
        if not math.isfinite(self.footprint_offset_m):
            raise ConfigError("footprint_offset_m", "must be a finite number")
        check_positive("motion_check_step_m", self.motion_check_step_m)
        check_in_range("wall_aligned_fraction", self.wall_aligned_fraction, 0.0, 1.0)
        check_in_range("passage_fraction", self.passage_fraction, 0.0, 1.0)
        check_non_negative("passage_spread_m", self.passage_spread_m)
        check_non_negative("improve_fraction", self.improve_fraction)
        if not isinstance(self.simplify, bool):
            raise ConfigError("simplify", f"must be true or false, got {self.simplify!r}")
        check_positive("min_turn_radius_m", self.min_turn_radius_m)
        check_in_range("taut_spacing_m", self.taut_spacing_m, 0.0, 100.0)
        if 0.0 < self.taut_spacing_m < 0.05:
            raise ConfigError("taut_spacing_m", f"must be 0 (off) or >= 0.05 m, got {self.taut_spacing_m!r}")
