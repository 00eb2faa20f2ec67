"""Real-world conditions between a backend's truth and the controllers: sensing, delays, the link, disturbances.

Pure and seeded: every model draws from its own stream of the trial's seed (`condition_stream`),
so two methods with the same seed meet the same realisation.
"""

from methods.conditions.command_delay import CommandDelay
from methods.conditions.condition_settings import ConditionLevels, ConditionSettings
from methods.conditions.condition_streams import condition_stream
from methods.conditions.delay_compensation import DelayCompensation
from methods.conditions.gilbert_elliott_channel import GilbertElliottChannel
from methods.conditions.leader_follower_link import LeaderFollowerLink, follower_input, hold_decision
from methods.conditions.link_channel import LinkChannel, RadioMedium
from methods.conditions.link_messages import FollowerStatus, LeaderMessage, leader_ee_ahead
from methods.conditions.physical_disturbances import PhysicalDisturbances, draw_disturbances
from methods.conditions.pose_sensor import PoseSensor
from methods.conditions.rod_spring_force import rod_spring_force_n, rod_spring_stiffness_npm

__all__ = [
    "CommandDelay",
    "ConditionLevels",
    "ConditionSettings",
    "DelayCompensation",
    "FollowerStatus",
    "GilbertElliottChannel",
    "LeaderFollowerLink",
    "LeaderMessage",
    "LinkChannel",
    "PhysicalDisturbances",
    "PoseSensor",
    "RadioMedium",
    "condition_stream",
    "draw_disturbances",
    "follower_input",
    "hold_decision",
    "leader_ee_ahead",
    "rod_spring_force_n",
    "rod_spring_stiffness_npm",
]
