"""Trackers of the mobile base (unicycle): Proportional Navigation Guidance and RRT-sampling.

Each steers one base towards its current target; the leader-follower controller
(`methods.control`) runs one per robot under a sync policy.
"""

__all__: list[str] = []
