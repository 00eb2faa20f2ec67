"""The force along the rod where no backend measures it: the load path as one linear spring.

The rod itself hardly stretches; what gives way when the two end effectors are not ``l0`` apart is
the load path holding it (the arms' position servos, the grippers, the fixtures). Lumped into one
axial spring of stiffness k [N/m], a true distance ``l0 + Δl`` between the attachment points pulls
the rod (Δl > 0) or pushes it (Δl < 0) with ``F = k Δl`` [N], tension positive. This is the static
part of PyBullet's rod (`sims.pybullet_rod`: the same spring with a damper beside it): where
PyBullet runs, its measured ``rod_axial_force_max_n`` is the figure to trust. The model has no
damping and no dynamics (the arms are taken to sit at their joint targets), so it is a lower
bound on the peak force of a real load path of that stiffness.

k is the nominal stiffness (``conditions.rod_axial_stiffness_npm``, or PyBullet's own) times the
trial's drawn ``rod_stiffness_factor`` (`draw_disturbances`, the same draw PyBullet's rod gets),
so a spread in the conditions spreads the force too, paired by seed.
"""

from __future__ import annotations

from methods.conditions.condition_settings import ConditionLevels
from methods.conditions.physical_disturbances import draw_disturbances


def rod_spring_stiffness_npm(levels: ConditionLevels, seed: int, nominal_npm: float | None = None) -> float:
    """The load path's axial stiffness k of a trial with ``seed`` in [N/m].

    Args:
        levels: The scaled condition levels (``rod_stiffness_spread``, ``rod_axial_stiffness_npm``).
        seed: The trial's seed (the stiffness factor's stream).
        nominal_npm: The nominal stiffness in [N/m]; None takes ``levels.rod_axial_stiffness_npm``.
    """
    nominal = levels.rod_axial_stiffness_npm if nominal_npm is None else float(nominal_npm)
    if levels.rod_stiffness_spread <= 0.0:
        return nominal
    return nominal * draw_disturbances(levels, seed).rod_stiffness_factor


def rod_spring_force_n(length_error_m, stiffness_npm: float):
    """The axial force [N], tension positive, for a true length error ``length_error_m`` [m] (scalar or array).

    Args:
        length_error_m: True distance between the attachment points minus the rod's length in [m].
        stiffness_npm: The load path's axial stiffness k in [N/m].
    """
    return stiffness_npm * length_error_m
