"""Write ``trial_log_reference.mcap``: a trial log from the sink as it was before its per-step encoder.

Run once, at commit bf47136 (the `mcap` library's writer and `json.dumps` of the message dicts):
``PYTHONPATH=<checkout at bf47136> python tests/bench/data/make_trial_log_reference.py``. The log holds every
24th step of the default kinematic trial, three of them changed to reach the rarer branches (an estimated
pose apart from the truth; robot2 leading; no IK that step and the backend's signals, one NaN), two
explicit events and final metrics with a NaN. `tests/bench/test_trial_log_reference.py` rebuilds the
sink's inputs from this file alone and holds today's sink to every message in it.
"""

import dataclasses
from pathlib import Path

from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.mcap_trial_sink import McapTrialSink
from bench.trial import Trial
from methods.planning.planned_trajectories import Obstacle
from methods.robot_state import Pose2D

WALL_START_NS = 1_767_323_045 * 10**9
STRIDE = 24


def main() -> None:
    """Run the trial, pick and change its records, write the log beside this file."""
    cfg = OmegaConf.to_container(compose_config(["sim=kinematic"]), resolve=True)
    calls = []

    class Recorder:
        def start(self, config, trajectories):
            calls.append(("start", config, trajectories))

        def step(self, record):
            calls.append(("step", record))

        def event(self, *args):
            pass

        def finish(self, metrics):
            pass

    Trial(cfg).run([Recorder()])
    _, config, world = calls[0]
    world = dataclasses.replace(world, obstacles=(
        Obstacle([[-0.2, 0.3], [0.2, 0.3], [0.25, 0.6], [0.0, 0.8], [-0.25, 0.6]], 0.4, "pentagon"),))
    records = [c[1] for c in calls[1:]][::STRIDE]
    r = records[10]
    moved = dataclasses.replace(r.robots[0], pose=Pose2D(r.robots[0].pose.x + 1e-3, r.robots[0].pose.y,
                                                         r.robots[0].pose.theta - 2e-3))
    records[10] = dataclasses.replace(r, robots=(moved, r.robots[1]))
    r = records[11]
    records[11] = dataclasses.replace(r, robots=(dataclasses.replace(r.robots[0], is_leader=False),
                                                 dataclasses.replace(r.robots[1], is_leader=True)))
    records[12] = dataclasses.replace(records[12], ik_time_leader_s=float("nan"), ik_time_follower_s=float("nan"),
                                      signals={"rod_axial_force_n": 0.125, "bus_round_trip_s": float("nan")})
    path = Path(__file__).with_name("trial_log_reference.mcap")
    sink = McapTrialSink(path, wall_start_ns=WALL_START_NS)
    sink.start(config, world)
    for i, record in enumerate(records):
        sink.step(record)
        if i == 5:
            sink.event(record.time_s, "warning", "robot2: IK residual 3 mm")
    sink.event(records[-1].time_s, "error", "trial failed: a reason for the test")
    sink.finish({"reached_goal": False, "failure": "a reason for the test", "steps": len(records),
                 "load_length_error_max_m": 3.3e-16, "odometry_drift_m": float("nan")})
    print(f"{path}: {sink.messages_written} messages, {path.stat().st_size} bytes")


if __name__ == "__main__":
    main()
