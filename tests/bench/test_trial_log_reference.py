"""Today's trial log against one written before its per-step encoder and writer (`data/trial_log_reference.mcap`).

The reference was written at commit bf47136 by `data/make_trial_log_reference.py` (the `mcap` library's
writer, `json.dumps` of the message dicts). Its harness channels hold every input of the sink, so the
test rebuilds the config, the world and every step record from the file alone, writes them again
with today's sink and compares each message: topic, schema, order, log time and content. Strings,
integers, booleans and nulls must be equal; floats are held to 2 ulp (the numbers computed on the way,
the rod's length and the joints' quaternions, go through NumPy's dot and libm, so another platform may
differ in the last bit; on this project's machines they come out equal).
"""

import json
import math
from pathlib import Path

import numpy as np

from bench.mcap_trial_sink import McapTrialSink
from bench.step_record import ROBOTS, RobotStepRecord, StepRecord
from bench.trial_log import read_trial_log
from methods.planning.planned_trajectories import Obstacle, PlannedTrajectories
from methods.robot_state import Pose2D

REFERENCE = Path(__file__).parent / "data" / "trial_log_reference.mcap"
WALL_START_NS = 1_767_323_045 * 10**9
#: The explicit events the reference's maker sent: (after which record, level, message); -1 is after the last.
EVENTS = [(5, "warning", "robot2: IK residual 3 mm"), (-1, "error", "trial failed: a reason for the test")]


def _nan(value):
    return float("nan") if value is None else value


def _world(message) -> PlannedTrajectories:
    return PlannedTrajectories(
        waypoints=np.array([message["waypoints_m"][name] for name in ROBOTS]),
        start_poses=tuple(Pose2D(p["x_m"], p["y_m"], p["theta_rad"]) for p in message["start_poses"].values()),
        obstacles=tuple(Obstacle(np.array(o["polygon"]), o["height_m"], o["name"]) for o in message["obstacles"]),
        bounds=None if message["bounds_m"] is None else tuple(message["bounds_m"]),
        metrics=message["planning_metrics"],
    )


def _records(log) -> list[StepRecord]:
    records = []
    for (_, state), (_, commands), (_, metrics) in zip(log.messages["/state"], log.messages["/commands"],
                                                       log.messages["/metrics/step"], strict=True):
        robots = []
        for name in ROBOTS:
            s, c = state[name], commands[name]
            true = Pose2D(s["x_true_m"], s["y_true_m"], s["theta_true_rad"])
            pose = Pose2D(s["x_m"], s["y_m"], s["theta_rad"])
            robots.append(RobotStepRecord(
                pose=true if pose == true else pose, pose_true=true, v_cmd=c["v_mps"], omega_cmd=c["omega_radps"],
                joints=np.array(s["joints_rad"]), joints_cmd=np.array(c["joints_cmd_rad"]),
                ee=np.array([s["ee_m"][a] for a in "xyz"]), ee_desired=np.array([s["ee_desired_m"][a] for a in "xyz"]),
                target_index=s["target_index"], stopped=s["stopped"], is_leader=s["is_leader"]))
        records.append(StepRecord(
            step=state["step"], time_s=state["time_s"], robots=tuple(robots), load_length_m=metrics["load_length_m"],
            load_length_error_m=metrics["load_length_error_m"], ik_time_leader_s=_nan(metrics["ik_time_leader_s"]),
            ik_time_follower_s=_nan(metrics["ik_time_follower_s"]), control_time_s=_nan(metrics["control_time_s"]),
            signals={k: _nan(v) for k, v in state["signals"].items()}))
    return records


def _rewrite(path: Path) -> None:
    log = read_trial_log(REFERENCE)
    assert log.complete
    sink = McapTrialSink(path, wall_start_ns=WALL_START_NS)
    sink.start(log.first("/config")["config"], _world(log.first("/world")))
    records = _records(log)
    for i, record in enumerate(records):
        sink.step(record)
        for after, level, message in EVENTS:
            if after == i or (after == -1 and i == len(records) - 1):
                sink.event(record.time_s, level, message)
    sink.finish({k: _nan(v) for k, v in log.first("/metrics/final")["metrics"].items()})


def _ordered(path: Path):
    """Every message in file order: (topic, log time [ns], data), and the topics' schemas."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schemas = {c.topic: (summary.schemas[c.schema_id].name, summary.schemas[c.schema_id].data,
                             c.message_encoding) for c in summary.channels.values()}
        messages = [(c.topic, m.log_time, m.publish_time, m.data)
                    for _, c, m in reader.iter_messages(log_time_order=False)]
    return schemas, messages


def _differences(a, b, where="") -> list[str]:
    if isinstance(a, float) and isinstance(b, float):
        same = a == b or math.isclose(a, b, rel_tol=4.5e-16, abs_tol=1e-300)
        return [] if same else [f"{where}: {a!r} != {b!r}"]
    if type(a) is not type(b):
        return [f"{where}: {type(a).__name__} != {type(b).__name__}"]
    if isinstance(a, dict):
        if list(a) != list(b):
            return [f"{where}: keys {list(a)} != {list(b)}"]
        return [d for k in a for d in _differences(a[k], b[k], f"{where}/{k}")]
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} != {len(b)} items"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True)) for d in _differences(x, y, f"{where}[{i}]")]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def test_todays_sink_writes_every_message_of_the_reference_again(tmp_path):
    path = tmp_path / "trial.mcap"
    _rewrite(path)
    old_schemas, old = _ordered(REFERENCE)
    new_schemas, new = _ordered(path)
    assert new_schemas == old_schemas
    assert [m[0] for m in new] == [m[0] for m in old]  # the same topics in the same order
    assert {m[0] for m in old} == set(old_schemas)  # every channel has messages
    problems = []
    for (topic, log_time, publish_time, data), (_, log_time2, publish_time2, data2) in zip(old, new, strict=True):
        if (log_time, publish_time) != (log_time2, publish_time2):
            problems.append(f"{topic}: times {log_time}, {publish_time} != {log_time2}, {publish_time2}")
        problems += _differences(json.loads(data), json.loads(data2), topic)
    assert problems == []
