"""Trackers of the mobile base (unicycle): Proportional Navigation Guidance and RRT-sampling.

Each steers one base towards its current target; the leader-follower controller
(`methods.control`) runs one per robot under a sync policy.
"""

from methods.base_tracking.base_controller import BaseController, BaseVelocity
from methods.base_tracking.proportional_navigation import ProportionalNavigation
from methods.base_tracking.rrt_sampling import RrtSampling

__all__ = ["BaseController", "BaseVelocity", "ProportionalNavigation", "RrtSampling"]
