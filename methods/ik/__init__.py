"""Arm kinematics and the leader-follower inverse-kinematics solvers."""

from methods.ik.arm_model import ArmModel
from methods.ik.ik_problem import IKProblem
from methods.ik.ik_result import IKResult, IKStatus
from methods.ik.ik_solver import IKSolver
from methods.ik.ik_tolerances import IKTolerances
from methods.ik.leader_follower_ik import LeaderFollowerIK
from methods.ik.leader_follower_result import LeaderFollowerResult
from methods.ik.planar_arm import PlanarArm
from methods.ik.proxsuite_sqp import ProxsuiteSQP
from methods.ik.reach_disc import ReachDisc, reach_disc

__all__ = [
    "ArmModel",
    "IKProblem",
    "IKResult",
    "IKSolver",
    "IKStatus",
    "IKTolerances",
    "LeaderFollowerIK",
    "LeaderFollowerResult",
    "PlanarArm",
    "ProxsuiteSQP",
    "ReachDisc",
    "SlsqpIK",
    "reach_disc",
]


def __getattr__(name: str):
    """``SlsqpIK`` on first access: scipy.optimize is needed by ``ik=slsqp`` only."""
    if name == "SlsqpIK":
        from methods.ik.slsqp_ik import SlsqpIK

        return SlsqpIK
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
