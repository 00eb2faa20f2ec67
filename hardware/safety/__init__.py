"""Safety of the hardware loop: limits, first-read guard, failure budget, deadlines, watchdogs, safe stop."""

from hardware.safety.command_limiter import CommandLimiter
from hardware.safety.command_watchdog import CommandWatchdog
from hardware.safety.deadline_monitor import DeadlineMonitor
from hardware.safety.failure_budget import FailureBudget
from hardware.safety.first_read_guard import FirstReadGuard
from hardware.safety.frozen_encoder_monitor import FrozenEncoderMonitor
from hardware.safety.safe_stop import safe_stop

__all__ = [
    "CommandLimiter",
    "CommandWatchdog",
    "DeadlineMonitor",
    "FailureBudget",
    "FirstReadGuard",
    "FrozenEncoderMonitor",
    "safe_stop",
]
