"""The per-step templates against their reference: json.dumps of `mcap_reference_messages`'s dicts, to the byte."""

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from bench.arm_link_chain import ArmLinkChain, ChainJoint, urdf_chain
from bench.mcap_messages import ros_time, scene_update, to_ns
from bench.mcap_step_encoder import StepEncoder, check_finite
from bench.step_record import RobotStepRecord, StepRecord
from methods.robot_state import Pose2D

if str(Path(__file__).parent) not in sys.path:  # the synthetic-trial and reference helpers sit next to this file
    sys.path.insert(0, str(Path(__file__).parent))
from mcap_reference_messages import (  # noqa: E402
    commands_message,
    moving_transforms,
    rod_entity,
    state_message,
    step_metrics_message,
)
from synthetic_trials import simulate  # noqa: E402

CHAIN = ArmLinkChain()


def _dumps(message) -> bytes:
    return json.dumps(message, separators=(",", ":"), allow_nan=False).encode()


def _reference(record: StepRecord, chain: ArmLinkChain = CHAIN) -> tuple:
    stamp = ros_time(to_ns(record.time_s))
    return ([_dumps(m) for m in moving_transforms(record, stamp, chain)],
            _dumps(scene_update([rod_entity(record, stamp)])), _dumps(commands_message(record, stamp)),
            _dumps(state_message(record, stamp)), _dumps(step_metrics_message(record, stamp)))


def _encoded(record: StepRecord, encoder: StepEncoder | None = None) -> tuple:
    encoder = encoder or StepEncoder(CHAIN)
    step = encoder.encode(record, encoder.stamp(to_ns(record.time_s)), scene=True)
    return step.transforms, step.rod, step.commands, step.state, step.step_metrics


def _robot(**changes) -> RobotStepRecord:
    base = dict(pose=Pose2D(0.1, -0.2, 0.3), pose_true=Pose2D(0.1, -0.2, 0.3), v_cmd=0.2, omega_cmd=-0.01,
                joints=np.array([0.1, -0.2, 0.3, 0.4]), joints_cmd=np.array([0.11, -0.21, 0.31, 0.41]),
                ee=np.array([0.3, -0.2, 0.2]), ee_desired=np.array([0.301, -0.2, 0.2]), target_index=3,
                stopped=False, is_leader=True)
    return RobotStepRecord(**(base | changes))


def _record(r1=None, r2=None, **changes) -> StepRecord:
    r1 = r1 or _robot()
    r2 = r2 or _robot(ee=np.array([0.3, 0.45, 0.2]), ee_desired=np.array([0.3, 0.45, 0.2]), is_leader=False)
    base = dict(step=7, time_s=0.56, robots=(r1, r2), load_length_m=0.6501, load_length_error_m=1e-4,
                ik_time_leader_s=3e-5, ik_time_follower_s=4e-5, control_time_s=2e-4, signals={})
    return StepRecord(**(base | changes))


@pytest.fixture(scope="module")
def synthetic_records():
    _, records, _ = simulate("png", 1)
    return records


def test_every_step_of_a_trial_encodes_to_the_reference_bytes(synthetic_records):
    encoder = StepEncoder(CHAIN)
    for record in synthetic_records:
        assert _encoded(record, encoder) == _reference(record), f"step {record.step}"


CASES = {
    "estimated pose differs from truth": _record(_robot(pose=Pose2D(0.1000001, -0.2, 0.2999))),
    "robot2 leads": _record(_robot(is_leader=False), _robot(is_leader=True, ee=np.array([0.3, 0.4, 0.2]))),
    "both claim the lead": _record(_robot(), _robot(is_leader=True, ee=np.array([0.3, 0.4, 0.2]))),
    "negative zeros": _record(_robot(pose=Pose2D(-0.0, 0.0, -0.0), pose_true=Pose2D(-0.0, 0.0, -0.0), v_cmd=-0.0,
                                     joints=np.array([-0.0, 0.0, -0.0, -1e-300]))),
    "no IK this step, NaN control time": _record(ik_time_leader_s=float("nan"), ik_time_follower_s=float("inf"),
                                                 control_time_s=float("nan")),
    "signals, NaN among them, odd keys": _record(signals={"rod_axial_force_n": 0.25, "bus": float("nan"), "n": 3,
                                                          "quote\"%s": np.float64(1e-7), "grüße": np.float32(0.1)}),
    "numpy scalars and float32 arrays": _record(
        _robot(pose=Pose2D(np.float64(0.1), np.float64(0.2), np.float64(-3.0)), v_cmd=np.float32(0.2),
               joints=np.array([0.1, 0.2, 0.3, 0.4], dtype=np.float32), target_index=np.int64(4),
               stopped=np.bool_(True)),
        time_s=np.float64(1.04), step=np.int64(13), load_length_m=np.float64(0.65)),
    "joint lists": _record(_robot(joints=[0.1, 0.2, 0.3, 0.4], joints_cmd=(1, 2, 3, 4))),
    "rod of zero length": _record(_robot(ee=np.array([0.3, 0.45, 0.2])),
                                  _robot(ee=np.array([0.3, 0.45, 0.2]), is_leader=False)),
    "rod straight up, no error": _record(_robot(ee=np.array([0.0, 0.0, 0.0])),
                                         _robot(ee=np.array([0.0, 0.0, 0.65]), is_leader=False),
                                         load_length_error_m=0.0),
    "rod straight down, error past red": _record(_robot(ee=np.array([0.0, 0.0, 0.65])),
                                                 _robot(ee=np.array([0.0, 0.0, 0.0]), is_leader=False),
                                                 load_length_error_m=-0.2),
    "huge numbers whose sum overflows": _record(_robot(pose=Pose2D(1.7e308, 1.7e308, 0.0),
                                                       pose_true=Pose2D(1.7e308, 1.7e308, 0.0))),
    "time past a second": _record(time_s=36.48, step=456),
}


@pytest.mark.parametrize("name", list(CASES))
def test_edge_cases_encode_to_the_reference_bytes(name):
    assert _encoded(CASES[name]) == _reference(CASES[name])


NON_FINITE = {
    "v_cmd": lambda v: _record(_robot(v_cmd=v)),
    "pose_true": lambda v: _record(_robot(pose_true=Pose2D(0.1, v, 0.3))),
    "joints": lambda v: _record(_robot(joints=np.array([0.1, v, 0.3, 0.4]))),
    "joints_cmd": lambda v: _record(_robot(joints_cmd=np.array([0.1, 0.2, v, 0.4]))),
    "ee_desired": lambda v: _record(_robot(ee_desired=np.array([0.1, 0.2, v]))),
    "time_s": lambda v: _record(time_s=v),
    "load_length_m": lambda v: _record(load_length_m=v),
    "load_length_error_m": lambda v: _record(load_length_error_m=v),
}


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("field", list(NON_FINITE))
def test_a_non_finite_plain_number_is_an_error_as_json_makes_it(field, value):
    record = NON_FINITE[field](value)
    with pytest.raises(ValueError):  # json's "not JSON compliant", or math.sin's domain error for a joint
        _reference(record)
    with pytest.raises(ValueError, match="not JSON compliant"):
        _encoded(record)


def test_check_finite_tells_an_overflowing_sum_from_a_non_finite_value():
    check_finite([1.7e308, 1.7e308, -0.0], "/x")
    with pytest.raises(ValueError, match="/x: .*inf"):
        check_finite([1.7e308, 1.7e308, float("inf")], "/x")
    with pytest.raises(ValueError, match="inf"):
        check_finite([float("inf"), -float("inf")], "/x")  # the sum is NaN, the first culprit named


def test_frame_names_that_need_escaping_are_escaped_as_json_does():
    joints = tuple(dataclasses.replace(j, child=f'{j.child}_"%d\\') if j.axis is not None else j
                   for j in urdf_chain())
    chain = ArmLinkChain(joints)
    record = _record()
    assert _encoded(record, StepEncoder(chain))[0] == _reference(record, chain)[0]


def test_a_chain_with_other_axes_and_origins():
    joints = (ChainJoint("base_footprint", "base_link", (0.0, 0.0, 0.01)),
              ChainJoint("base_link", "a", (0.01, 0.0, 0.1), (0.0, 0.0, 1.0)),
              ChainJoint("a", "b", (0.0, 0.02, 0.0), (0.0, -1.0, 0.0)),
              ChainJoint("b", "c", (0.1, 0.0, 0.0), (1.0, 0.0, 0.0)),
              ChainJoint("c", "d", (0.0, 0.0, -0.1), (0.0, math.sqrt(0.5), math.sqrt(0.5))))
    chain = ArmLinkChain(joints)
    record = _record()
    assert _encoded(record, StepEncoder(chain))[0] == _reference(record, chain)[0]


def test_no_scene_asked_gives_no_scene_messages():
    step = StepEncoder(CHAIN).encode(_record(), '{"sec":0,"nsec":0}', scene=False)
    assert step.transforms == [] and step.rod is None
    assert step.commands.startswith(b'{"timestamp":{"sec":0,"nsec":0},"step":7,')
