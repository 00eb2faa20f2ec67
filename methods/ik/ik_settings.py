"""The ``ik`` group's settings: one frozen object per solver that checks its own keys."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar

from methods.errors import check_in_range, check_non_negative, check_positive
from methods.ik.arm_model import ArmModel
from methods.ik.ik_solver import IKSolver
from methods.ik.ik_tolerances import IKTolerances

__all__ = ["ProxsuiteSettings", "SlsqpSettings", "build_ik_solver"]


@dataclass(frozen=True)
class SolverSettings:
    """What every ``ik`` choice sets: its iteration budget and the tolerances of `IKTolerances`."""

    max_iterations: int
    tolerance_m: float
    load_tolerance_m: float
    pitch_tolerance_rad: float

    #: The largest ``max_iterations`` the solver accepts.
    MAX_ITERATIONS: ClassVar[int] = 10_000

    def __post_init__(self) -> None:
        check_in_range("max_iterations", self.max_iterations, 1, self.MAX_ITERATIONS)
        IKTolerances(self.tolerance_m, self.load_tolerance_m, self.pitch_tolerance_rad)


@dataclass(frozen=True)
class ProxsuiteSettings(SolverSettings):
    """``ik=proxsuite`` (values in ``conf/ik/proxsuite.yaml``; meanings in `ProxsuiteSQP`)."""

    damping: float
    residual_damping: float
    step_tolerance_rad: float
    qp_eps_abs: float
    qp_max_iterations: int
    qp_rho: float
    qp_mu_eq: float

    def __post_init__(self) -> None:
        super().__post_init__()
        for key in ("damping", "step_tolerance_rad", "qp_eps_abs", "qp_rho", "qp_mu_eq"):
            check_positive(key, getattr(self, key))
        check_non_negative("residual_damping", self.residual_damping)
        check_in_range("qp_max_iterations", self.qp_max_iterations, 1, 1_000_000)


@dataclass(frozen=True)
class SlsqpSettings(SolverSettings):
    """``ik=slsqp`` (values in ``conf/ik/slsqp.yaml``; meanings in `SlsqpIK`)."""

    ftol: float

    MAX_ITERATIONS: ClassVar[int] = 100_000

    def __post_init__(self) -> None:
        super().__post_init__()
        check_positive("ftol", self.ftol)


def build_ik_solver(settings: ProxsuiteSettings | SlsqpSettings, arm: ArmModel) -> IKSolver:
    """The solver these settings are for, on ``arm``."""
    params: dict[str, Any] = dataclasses.asdict(settings)
    if isinstance(settings, ProxsuiteSettings):
        from methods.ik.proxsuite_sqp import ProxsuiteSQP

        return ProxsuiteSQP(arm, **params)
    from methods.ik.slsqp_ik import SlsqpIK

    return SlsqpIK(arm, **params)


def check_proxsuite_kernel(settings: ProxsuiteSettings, **_: Any) -> None:
    """``ik=proxsuite``'s SQP path can run here (key ``name``, or ``LF_SQP_KERNEL``).

    ``LF_SQP_KERNEL`` must be valid, and a compiled kernel it insists on (``compiled``) must be
    built from the source beside it; under ``auto`` a missing or stale kernel takes the Python loop.
    """
    from methods.ik.proxsuite_sqp import sqp_path

    sqp_path()
