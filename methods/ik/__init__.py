"""Arm kinematics and the leader-follower inverse-kinematics solvers."""

from methods.ik.ik_problem import IKProblem
from methods.ik.proxsuite_sqp import ProxsuiteSQP

__all__ = ["IKProblem", "ProxsuiteSQP", "SlsqpIK"]


def __getattr__(name: str):
    """``SlsqpIK`` on first access: scipy.optimize is needed by ``ik=slsqp`` only."""
    if name == "SlsqpIK":
        from methods.ik.slsqp_ik import SlsqpIK

        return SlsqpIK
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
