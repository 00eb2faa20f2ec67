"""The whole-body SLQ MPC baseline: base and arm of one robot steered together along r(t).

`SlqMpc` (the solver and its settings `MpcSettings`), `SlqMpcGroup` (several robots' periods in
one call), its model of the mobile manipulator and the arm's closed form (`omx_kinematics`), the
reference r(t), the relaxed log barrier. The iterations run in the compiled ``_slq_kernel`` where
it is built, else in Python (`slq_kernel_path`: ``LF_SLQ_KERNEL``).
"""

__all__: list[str] = []
