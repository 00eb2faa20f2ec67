"""What one SLQ MPC period's iterations return, on either path (Python loop or compiled kernel)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class SlqTrace(NamedTuple):
    """The iterate at the start of each iteration and at the end (M = iterations run + 1).

    Attributes:
        xs: (M, N + 1, 7) states.
        us: (M, N, 6) inputs.
        cost: (M,) costs J.
    """

    xs: np.ndarray
    us: np.ndarray
    cost: np.ndarray


class SlqSolution(NamedTuple):
    """One period's SLQ iterations.

    Attributes:
        xs: (N + 1, 7) states of the final nominal trajectory.
        us: (N, 6) its inputs.
        cost: Its cost J.
        lam: The Levenberg-Marquardt term after the iterations (the next period starts from it).
        iterations: Iterations run (the last one may have stopped on convergence).
        accepted: Line-search steps accepted.
        trace: The iterates, when asked for; else None.
    """

    xs: np.ndarray
    us: np.ndarray
    cost: float
    lam: float
    iterations: int
    accepted: int
    trace: SlqTrace | None = None


class SlqPeriod(NamedTuple):
    """What one robot's control period hands to the iterations.

    Attributes:
        time_s: The period's start on the reference's clock in [s].
        x0: (7,) measured state.
        u_init: (N, 6) the warm start (zeros when cold).
        reference: (N, 3) r(t) at the states x_1..x_N in [m].
        iterations: The iteration budget (warm or cold).
    """

    time_s: float
    x0: np.ndarray
    u_init: np.ndarray
    reference: np.ndarray
    iterations: int


class TracedSolve(NamedTuple):
    """One solve as `SlqMpc.trace` records it: its inputs, the LM term it started from, its solution."""

    x0: np.ndarray
    u_init: np.ndarray
    reference: np.ndarray
    iterations: int
    lam: float
    solution: SlqSolution
