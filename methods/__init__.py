"""The algorithms, free of I/O and of any simulator: planning, base tracking, synchronisation, IK."""

from methods.backend_protocol import Backend, BackendContext, RobotLimits
from methods.errors import ConfigError, HarnessError
from methods.robot_state import Pose2D, RobotCommand, RobotState, StepResult

__all__ = [
    "Backend",
    "BackendContext",
    "ConfigError",
    "HarnessError",
    "Pose2D",
    "RobotCommand",
    "RobotLimits",
    "RobotState",
    "StepResult",
]
