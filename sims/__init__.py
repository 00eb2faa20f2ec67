"""Simulated backends behind the backend protocol: the ideal kinematic world and PyBullet.

`sims.pybullet_backend` is imported on demand (it loads the physics engine); `sims.assets`
holds the project's one URDF.
"""

__all__: list[str] = []
