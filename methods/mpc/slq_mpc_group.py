"""Several robots' SLQ MPC periods solved together: one call into the compiled kernel for all of them."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from methods.mpc.slq_mpc import SlqMpc
from methods.robot_state import Pose2D, RobotCommand


class SlqMpcGroup:
    """The robots' `SlqMpc` periods at one time, each robot's problem its own (nothing is coupled).

    On the compiled path the periods are one call into ``methods.mpc._slq_kernel``; on the
    Python path they run one after the other. Each robot gets the command its own
    `SlqMpc.command` would give.

    Args:
        mpcs: One `SlqMpc` per robot, all on the same path.

    Raises:
        ConfigError: No MPC is given.
    """

    def __init__(self, mpcs: Sequence[SlqMpc]) -> None:
        self.mpcs = list(mpcs)
        if not self.mpcs:
            from methods.errors import ConfigError

            raise ConfigError("mpcs", "needs at least one SlqMpc")
        self.compiled = all(m.path == "compiled" for m in self.mpcs)

    @classmethod
    def of(cls, controllers: Sequence[object]) -> SlqMpcGroup | None:
        """The group of ``controllers`` where every one is an `SlqMpc`; else None."""
        if controllers and all(isinstance(c, SlqMpc) for c in controllers):
            return cls(controllers)  # type: ignore[arg-type]
        return None

    def commands(self, poses: Sequence[Pose2D], joints: Sequence[np.ndarray], time_s: float) -> list[RobotCommand]:
        """Each robot's command for the period starting at ``time_s`` [s] from its pose and joints [rad]."""
        mpcs = self.mpcs
        periods = [m.prepare_period(p, q, time_s) for m, p, q in zip(mpcs, poses, joints, strict=True)]
        trace = any(m.trace is not None for m in mpcs)
        if self.compiled:
            from methods.mpc.slq_compiled_solver import SlqCompiledSolver

            solutions = SlqCompiledSolver.solve_all(
                [m.solver for m in mpcs], [p.x0 for p in periods], [p.u_init for p in periods],  # type: ignore[misc]
                [p.reference for p in periods], [p.iterations for p in periods], [m.lm_damping for m in mpcs], trace,
            )
        else:
            solutions = [m.solver.solve(p.x0, p.u_init, p.reference, p.iterations, m.lm_damping, m.trace is not None)
                         for m, p in zip(mpcs, periods, strict=True)]
        return [m.complete_period(p, s, q) for m, p, s, q in zip(mpcs, periods, solutions, joints, strict=True)]
