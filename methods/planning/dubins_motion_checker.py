"""Many forward Dubins motions of the formation checked at once against the footprint.

All poses of all motions (`dubins_batch.sample_paths`) go through one vectorised footprint
call: the Python cost of a check is paid once per batch, not once per motion. A coarse pass
over every fourth pose first drops most invalid motions, then the survivors' remaining poses
are checked; the answer is the same as checking every pose (the poses are those of
`DubinsPath.sample_by_piece`, which the scalar validator checks one motion at a time).
"""

from __future__ import annotations

import numpy as np

from methods.planning.dubins_batch import dubins_words, poses_at, sample_paths
from methods.planning.formation_footprint import FormationFootprint

#: Every how many poses the coarse pass checks.
_COARSE = 4

#: Fractions of each motion probed before it is sampled whole, in rounds (bisection order).
_PROBE_ROUNDS = (np.array([0.5]), np.array([0.25, 0.75]), np.array([0.125, 0.375, 0.625, 0.875]))


def path_check_step(footprint: FormationFootprint, radius_m: float, step_m: float) -> float:
    """The arc length [m] between checked poses of a motion at ``radius_m`` [m], for ``step_m`` [m] of travel.

    Along the path the heading turns by ds / R, moving a point at the lever by lever * ds / R, so a
    footprint point travels at most ``step_m`` between two checks.

    Raises:
        ValueError: The footprint's between-checks margin does not hold for this step or radius (it
            holds for its own ``motion_check_step_m`` and turn radius only).
    """
    if step_m > footprint.settings.motion_check_step_m or radius_m < footprint.turn_radius_m - 1e-12:
        raise ValueError(
            f"motions checked every {step_m} m at radius {radius_m} m; the footprint keeps its clearance "
            f"for steps <= {footprint.settings.motion_check_step_m} m, radius >= {footprint.turn_radius_m} m"
        )
    return step_m / (1.0 + footprint.lever_m / radius_m)


class DubinsMotionChecker:
    """Validity and length of forward Dubins motions of the load centre, many per call.

    Args:
        footprint: The formation's validity check (its clearance holds between checked poses
            for its own ``motion_check_step_m`` and turn radius, see `FormationFootprint`).
        radius_m: Turn radius of the load centre in [m].
        step_m: Largest travel of any footprint point between two checked poses in [m].
        compiled: Use the compiled footprint check when it is built (``False``: NumPy only).
    """

    def __init__(self, footprint: FormationFootprint, radius_m: float, step_m: float, compiled: bool = True) -> None:
        self.footprint = footprint
        self.radius_m = radius_m
        self.path_step_m = path_check_step(footprint, radius_m, step_m)
        #: Motions checked so far (for the search figures).
        self.checked = 0
        self.kernel = footprint.kernel() if compiled else None
        if self.kernel is not None:
            from methods.planning._footprint_kernel import motion_lengths

            self._motion_lengths = motion_lengths

    def lengths(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(n,) length in [m] of the forward Dubins motion from each a to each b, ``inf`` if invalid.

        Args:
            a: (n, 3) start poses (x [m], y [m], heading [rad]).
            b: (n, 3) end poses.
        """
        a = np.asarray(a, dtype=float).reshape(-1, 3)
        b = np.asarray(b, dtype=float).reshape(-1, 3)
        if self.kernel is not None:
            self.checked += a.shape[0]
            return self._motion_lengths(self.kernel, a, b, self.radius_m, self.path_step_m)
        word, pieces = dubins_words(a, b, self.radius_m)
        length = self.radius_m * ((pieces[:, 0] + pieces[:, 1]) + pieces[:, 2])
        return np.where(self.valid(a, word, pieces), length, np.inf)

    def probes_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(n,) whether the few probe poses of each motion are valid: necessary for `lengths` to be finite.

        A quick filter (a microsecond or so a motion compiled): a motion failing it is invalid.
        """
        a = np.asarray(a, dtype=float).reshape(-1, 3)
        b = np.asarray(b, dtype=float).reshape(-1, 3)
        if self.kernel is not None:
            return np.isfinite(self._motion_lengths(self.kernel, a, b, self.radius_m, self.path_step_m, True))
        word, pieces = dubins_words(a, b, self.radius_m)
        return self.valid(a, word, pieces, probes_only=True)

    def valid(self, a: np.ndarray, word: np.ndarray, pieces: np.ndarray, probes_only: bool = False) -> np.ndarray:
        """(n,) whether each Dubins motion (start, word, pieces as in `dubins_words`) keeps the footprint clear."""
        n = a.shape[0]
        self.checked += n
        ok = np.ones(n, dtype=bool)
        if n == 0:
            return ok
        # Probes first: most invalid motions fail at one of a few poses. A motion shorter than
        # k steps gets at most k probes.
        steps = self.radius_m * pieces.sum(axis=1) / self.path_step_m
        alive = np.arange(n)
        done = 0
        for fractions in _PROBE_ROUNDS:
            use = alive[steps[alive] >= done + 1]
            done += fractions.size
            if use.size == 0:
                break
            probes = poses_at(a[use], word[use], pieces[use], self.radius_m, fractions)
            valid = self.footprint.valid_mask(probes.reshape(-1, 3)).reshape(use.size, -1)
            rank = done - fractions.size + np.arange(fractions.size)
            valid |= rank[None, :] >= np.floor(steps[use])[:, None]  # beyond this motion's probe count
            ok[use[~valid.all(axis=1)]] = False
            alive = np.flatnonzero(ok)
        if probes_only:
            return ok
        if alive.size == 0:
            return ok
        poses, owner = sample_paths(a[alive], word[alive], pieces[alive], self.radius_m, self.path_step_m)
        owner = alive[owner]
        index = np.arange(owner.size)
        first = np.searchsorted(owner, np.arange(n))
        coarse = (index - first[owner]) % _COARSE == 0
        bad = ~self.footprint.valid_mask(poses[coarse])
        ok[owner[coarse][bad]] = False
        rest = ~coarse & ok[owner]
        if np.any(rest):
            bad = ~self.footprint.valid_mask(poses[rest])
            ok[owner[rest][bad]] = False
        return ok
