"""The whole-body SLQ MPC baseline: base and arm of one robot steered together along r(t).

`SlqMpc` (the solver and its settings `MpcSettings`), its model of the mobile manipulator
and the arm's closed form (`omx_kinematics`), the reference r(t), the relaxed log barrier.
"""

__all__: list[str] = []
