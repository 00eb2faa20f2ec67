"""Record SlqMpc's iterates on fixed closed-loop problems into ``data/slq_reference.npz``.

Made with ``PYTHONPATH=. python tests/methods/mpc/record_slq_reference.py`` at commit 684f05b
(the Python SLQ loop of ``methods/mpc/slq_mpc.py`` before it was compiled), default settings
unless a scenario says otherwise. Each scenario drives both robots for `PERIODS` control periods
through ``SlqMpc.command`` (cold start, then warm starts), the bases moved by
``integrate_unicycle`` and the arms by the commanded joints:

- ``paper``: the semicircle of the paper's Sec. IV (load-centre radii 1.0 and 1.65 m), the
  trial's construction (``arm=``, synchronised r(t)), starting on the reference.
- ``barrier``: an unreachable reference 0.9 m high at 0.6 m/s, the joints started near their
  limits, ``barrier_mu=1e-2``, ``pitch_weight=0.5``, ``convergence_tolerance=0`` (the full
  budget): the input and joint barriers are active, on both sides of their relaxation margin.
- ``offset``: the paper's paths started 0.1-0.3 m and 0.5-1.0 rad off, N = 12, a terminal weight
  of 5, one period skipped (the warm start shifted by two): rejected line-search steps and
  the Levenberg-Marquardt term moving.

For every solve the file holds its inputs (``x0``, ``u_init``, ``ref``, the iteration budget,
the LM term before and after) and the iterate at the start of each iteration and at the end
(``xs``, ``us``, ``cost``), with the iterations run and the steps accepted; keys are
``<scenario>__<name>``. `run` is what the recording test calls on each path.

The recording was taken by wrapping ``SlqMpc.solve`` and ``SlqMpc.quadratise`` (called at the start
of each iteration) of that commit; `run` now reads the same quantities from ``SlqMpc.trace``,
which both paths fill.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from methods.ik.arm_model import ArmModel
from methods.mpc.slq_mpc import SlqMpc
from methods.mpc.slq_mpc_group import SlqMpcGroup
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle
from sims.assets import urdf_path

PATH = Path(__file__).parent / "data" / "slq_reference.npz"
SCENARIOS = ("paper", "barrier", "offset")
PERIODS = 8
DT_S = 0.08
#: The arm posture with the end effector 0.15 m ahead of the base centre at z = 0.2 m [rad].
Q0 = np.array([0.0, 0.08599610, 0.89377138, -0.97976748])


def paper_path(radius_m: float, n_line: int = 5, n_arc: int = 20, z_m: float = 0.2) -> np.ndarray:
    """The paper's semicircle for one robot: a straight, a half circle of ``radius_m``, a straight [m]."""
    pts = [(radius_m, -1 + i / n_line) for i in range(n_line)]
    pts += [(radius_m * math.cos(a), radius_m * math.sin(a)) for a in np.linspace(0, math.pi, n_arc + 1)]
    pts += [(-radius_m, -i / n_line) for i in range(1, n_line + 1)]
    return np.array([(x, y, z_m) for x, y in pts])


def scenario(name: str, arm: ArmModel) -> tuple[list[SlqMpc], list[Pose2D], list[np.ndarray], list[float]]:
    """Both robots' MPCs, start poses, start joints and the period start times [s] of scenario ``name``."""
    times = [k * DT_S for k in range(PERIODS)]
    if name == "paper":
        group = np.stack([paper_path(1.0), paper_path(1.65)])
        mpcs = [SlqMpc(group[a], arm=arm, dt_s=DT_S, group_waypoints=group) for a in range(2)]
        poses = [Pose2D(1.0, -1.15, math.pi / 2), Pose2D(1.65, -1.15, math.pi / 2)]
        return mpcs, poses, [Q0.copy(), Q0.copy()], times
    if name == "barrier":
        far = np.array([[[0.0, 0.0, 0.9], [1.0, 0.0, 0.9]], [[0.0, 0.65, 0.9], [1.0, 0.65, 0.9]]])
        mpcs = [
            SlqMpc(far[a], arm=arm, dt_s=DT_S, nominal_speed_mps=0.6, group_waypoints=far, barrier_mu=1e-2,
                   pitch_weight=0.5, convergence_tolerance=0.0)
            for a in range(2)
        ]
        near = arm.upper - np.array([0.05, 0.02, 0.3, 0.01])
        poses = [Pose2D(0.0, 0.0, 0.0), Pose2D(0.0, 0.65, 0.1)]
        return mpcs, poses, [near, arm.lower + np.array([0.4, 0.03, 0.6, 0.02])], times
    if name == "offset":
        group = np.stack([paper_path(1.0), paper_path(1.65)])
        mpcs = [SlqMpc(group[a], arm=arm, dt_s=DT_S, group_waypoints=group, horizon=12, terminal_scale=5.0)
                for a in range(2)]
        poses = [Pose2D(1.1, -1.25, 0.5), Pose2D(1.35, -1.05, 2.6)]
        times[4:] = [t + DT_S for t in times[4:]]  # period 4 skipped: the warm start shifts by two
        return mpcs, poses, [Q0.copy(), Q0 + 0.2], times
    raise ValueError(f"scenario {name!r}; allowed: {', '.join(SCENARIOS)}")


def run(name: str, arm: ArmModel, together: bool = True) -> dict[str, np.ndarray]:
    """Scenario ``name`` in closed loop; its solves as arrays keyed ``<name>__<field>`` (robots alternate).

    ``together``: both robots' periods in one `SlqMpcGroup` call; else each robot's ``command``.
    """
    mpcs, poses, joints, times = scenario(name, arm)
    solves: list = []
    for mpc in mpcs:
        mpc.trace = solves
    group = SlqMpcGroup(mpcs)
    commands = []
    for a in range(2):
        mpcs[a].reset(poses[a], joints[a])
    for t in times:
        if together:
            cmds = group.commands(poses, joints, t)
        else:
            cmds = [mpcs[a].command(poses[a], joints[a], t) for a in range(2)]
        for a, cmd in enumerate(cmds):
            commands.append(np.concatenate([[cmd.v, cmd.omega], cmd.joints]))
            poses[a] = integrate_unicycle(poses[a], cmd.v, cmd.omega, DT_S)
            joints[a] = cmd.joints
    traces = [s.solution.trace for s in solves]
    out = {
        "x0": np.stack([s.x0 for s in solves]),
        "u_init": np.stack([s.u_init for s in solves]),
        "ref": np.stack([s.reference for s in solves]),
        "budget": np.array([s.iterations for s in solves]),
        "lambda_in": np.array([s.lam for s in solves]),
        "lambda_out": np.array([s.solution.lam for s in solves]),
        "done": np.array([s.solution.iterations for s in solves]),
        "accepted": np.array([s.solution.accepted for s in solves]),
        "command": np.stack(commands),
        "solve_of_iterate": np.concatenate([[k] * len(tr.cost) for k, tr in enumerate(traces)]),
        "xs": np.concatenate([tr.xs for tr in traces]),
        "us": np.concatenate([tr.us for tr in traces]),
        "cost": np.concatenate([tr.cost for tr in traces]),
    }
    return {f"{name}__{key}": value for key, value in out.items()}


def main() -> None:
    """Write `PATH` and say what it holds."""
    arm = ArmModel.from_urdf(urdf_path())
    data: dict[str, np.ndarray] = {}
    for name in SCENARIOS:
        part = run(name, arm)
        data.update(part)
        done, accepted = part[f"{name}__done"], part[f"{name}__accepted"]
        print(f"{name}: {len(done)} solves, {done.sum()} iterations, {accepted.sum()} accepted, "
              f"lambda {part[f'{name}__lambda_out'].min():.0e}..{part[f'{name}__lambda_out'].max():.0e}")
    PATH.parent.mkdir(exist_ok=True)
    np.savez_compressed(PATH, **data)
    print(f"wrote {PATH} ({PATH.stat().st_size / 1e3:.0f} kB)")


if __name__ == "__main__":
    main()
