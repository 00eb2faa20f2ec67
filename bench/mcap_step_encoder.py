"""The JSON of the messages a trial log writes every control step, formatted straight from the step record.

Building each message as a dict (as `tests/bench/mcap_reference_messages.py` still does) and having
the JSON encoder walk every key again costs more than this does (`tests/benchmarks/test_bench_mcap_sink.py`
times the sink against the old way in the same run). Here each message is one ``%`` template built
once (keys, frame names and constants already encoded) with the
step's numbers put in by ``repr``, which is what `json` itself writes for a float; a number that
several messages carry is repr'd once. The bytes are the same as ``json.dumps(dict, separators=(",",
":"), allow_nan=False)`` of the reference dict, to the byte
(`tests/bench/test_mcap_step_encoder.py` holds the two to each other), and a NaN or infinity where
the dict has a plain float is a `ValueError`, as it is there; where the dict writes ``null`` for
one (solve times, signals), so does this. What is left is mostly ``repr`` itself (CPython's dtoa).

Messages: the moving ``/tf`` transforms, ``/scene/rod``, ``/commands``, ``/state``, ``/metrics/step``.
Lengths in [m], angles in [rad], times in [s], stamps in [ns] as ``{sec, nsec}``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from bench.arm_link_chain import ArmLinkChain
from bench.mcap_messages import (
    ROD_DIAMETER_M,
    ROD_GREEN_M,
    ROD_RED_M,
    WORLD_FRAME,
    encode_json,
    finite_or_none,
    z_to_floats,
)
from bench.step_record import ROBOTS, StepRecord

__all__ = ["EncodedStep", "StepEncoder", "check_finite"]

_F64 = np.dtype(float)


def _static(value: object) -> str:
    """``value`` as JSON, made safe to sit inside a ``%`` template."""
    return encode_json(value).replace("%", "%%")


def check_finite(values: list[float], topic: str) -> None:
    """Raise `ValueError` if one of ``values`` is NaN or infinite (what `json` refuses with ``allow_nan=False``)."""
    total = sum(values)
    if total - total == 0.0:  # every value finite (an overflowing sum falls through to the exact check)
        return
    for v in values:
        if not math.isfinite(v):
            raise ValueError(f"{topic}: out of range float values are not JSON compliant: {v!r}")


def _floats(values: object) -> list[float]:
    """``[float(v) for v in values]``, in one call for a float64 array."""
    if type(values) is np.ndarray and values.dtype == _F64:
        return values.tolist()
    return [float(v) for v in values]  # type: ignore[attr-defined]


def _nullable(value: float) -> str:
    """A float as the reference dicts write it: its repr, or ``null`` when not finite."""
    f = float(value)
    return repr(f) if math.isfinite(f) else "null"


class EncodedStep(NamedTuple):
    """One step's messages as JSON bytes; ``transforms`` empty and ``rod`` None when the scene was not asked for."""

    transforms: list[bytes]
    rod: bytes | None
    commands: bytes
    state: bytes
    step_metrics: bytes


class StepEncoder:
    """Per-step message templates for one link chain (both robots).

    Args:
        chain: One robot's link chain; each robot's frames are ``<robot>/<link>``.
    """

    def __init__(self, chain: ArmLinkChain) -> None:
        self._axes = [tuple(float(a) for a in j.axis) for j in chain.joints if j.axis is not None]
        # every /tf message of a step in one template, one message a line (JSON holds no raw newline)
        lines = []
        for name in ROBOTS:
            lines.append('{"timestamp":%s,"parent_frame_id":' + _static(WORLD_FRAME) + ',"child_frame_id":'
                         + _static(f"{name}/{chain.root}") + ',"translation":{"x":%s,"y":%s,"z":0.0},'
                         '"rotation":{"x":0.0,"y":0.0,"z":%r,"w":%r}}')
            for j in chain.joints:
                if j.axis is not None:
                    lines.append('{"timestamp":%s,"parent_frame_id":' + _static(f"{name}/{j.parent}")
                                 + ',"child_frame_id":' + _static(f"{name}/{j.child}") + ',"translation":'
                                 + _static({k: float(v) for k, v in zip("xyz", j.origin, strict=False)})
                                 + ',"rotation":{"x":%r,"y":%r,"z":%r,"w":%r}}')
        self._transforms = "\n".join(lines)
        self._rod_empty = self._rod_entity("")
        size = repr(float(ROD_DIAMETER_M))
        self._rod = self._rod_entity(
            '{"pose":{"position":{"x":%r,"y":%r,"z":%r},"orientation":{"x":%r,"y":%r,"z":%r,"w":%r}},'
            '"size":{"x":' + size + ',"y":' + size + ',"z":%r},"bottom_scale":1.0,"top_scale":1.0,'
            '"color":{"r":%r,"g":%r,"b":0.1,"a":1.0}}')
        names = [_static(name) for name in ROBOTS]
        head = '{"timestamp":%s,"step":%d,"time_s":%s'
        self._commands = head + "".join(
            "," + n + ':{"v_mps":%r,"omega_radps":%r,"joints_cmd_rad":[%s]}' for n in names) + "}"
        self._robot_state = ('{"x_m":%s,"y_m":%s,"theta_rad":%s,"x_true_m":%s,"y_true_m":%s,"theta_true_rad":%s,'
                             '"joints_rad":[%s],"ee_m":{"x":%r,"y":%r,"z":%r},"ee_desired_m":{"x":%r,"y":%r,'
                             '"z":%r},"tracking_error_m":%s,"target_index":%d,"stopped":%s,"is_leader":%s}')
        self._state = head + "".join("," + n + ":%s" for n in names) + ',"signals":%s}'
        self._metrics = head + (',"load_length_m":%r,"rod_length_m":%r,"load_length_error_m":%r,'
                                '"tracking_error_robot1_m":%s,"tracking_error_robot2_m":%s,'
                                '"tracking_error_leader_m":%s,"tracking_error_follower_m":%s,'
                                '"ik_time_leader_s":%s,"ik_time_follower_s":%s,"control_time_s":%s}')

    @staticmethod
    def stamp(ns: int) -> str:
        """Foxglove's ``{sec, nsec}`` time of ``ns`` [ns] as JSON."""
        sec, nsec = divmod(ns, 1_000_000_000)
        return f'{{"sec":{sec},"nsec":{nsec}}}'

    @staticmethod
    def _rod_entity(cylinders: str) -> str:
        return ('{"deletions":[],"entities":[{"timestamp":%s,"frame_id":' + _static(WORLD_FRAME)
                + ',"id":"rod","lifetime":{"sec":0,"nsec":0},"frame_locked":false,"metadata":[],"arrows":[],'
                  '"cubes":[],"spheres":[],"cylinders":[' + cylinders + '],"lines":[],"triangles":[],"texts":[],'
                  '"models":[]}]}')

    def encode(self, record: StepRecord, stamp: str, *, scene: bool) -> EncodedStep:
        """Every per-step message of ``record`` at ``stamp`` (`stamp`); the scene's only when ``scene``.

        Raises:
            ValueError: A number that the dicts hold as a plain float is NaN or infinite (nothing is
                returned for the step, where the dicts' encoder would have failed on that message).
        """
        r1, r2 = record.robots
        e1, e2 = r1.tracking_error_m, r2.tracking_error_m
        # numbers that several messages carry: each repr'd once (a pose that is its truth, once)
        shared = [float(record.time_s), e1, e2]
        for r in (r1, r2):
            t, p = r.pose_true, r.pose
            shared += (float(t.x), float(t.y), float(t.theta))
            if p is not t:
                shared += (float(p.x), float(p.y), float(p.theta))
        own = [float(record.load_length_m), float(record.load_length_m - record.load_length_error_m),
               float(record.load_length_error_m)]
        joints, joints_cmd, ends = [], [], []
        for r in (r1, r2):
            joints.append(_floats(r.joints))
            joints_cmd.append(_floats(r.joints_cmd))
            ends.append(_floats(r.ee)[:3] + _floats(r.ee_desired)[:3])
            own += (float(r.v_cmd), float(r.omega_cmd))
        check_finite(shared + own + joints[0] + joints[1] + joints_cmd[0] + joints_cmd[1] + ends[0] + ends[1],
                     "step record")
        text = list(map(repr, shared))
        time_r, e1_r, e2_r = text[:3]
        robots = []  # per robot: true x, y, theta; then the controller's x, y, theta
        at = 3
        for r in (r1, r2):
            true = text[at:at + 3]
            at += 3
            if r.pose is not r.pose_true:
                robots.append(true + text[at:at + 3])
                at += 3
            else:
                robots.append(true + true)
        step = int(record.step)
        q = [",".join(map(repr, a)) for a in joints]
        q_cmd = [",".join(map(repr, a)) for a in joints_cmd]
        load, rod_length, load_error, v1, w1, v2, w2 = own
        commands = self._commands % (stamp, step, time_r, v1, w1, q_cmd[0], v2, w2, q_cmd[1])
        parts = [self._robot_state % (*pose[3:], *pose[:3], q_text, *end, error, int(r.target_index),
                                      "true" if r.stopped else "false", "true" if r.is_leader else "false")
                 for r, pose, q_text, end, error in zip((r1, r2), robots, q, ends, (e1_r, e2_r), strict=True)]
        signals = record.signals
        encoded = encode_json({str(k): finite_or_none(v) for k, v in signals.items()}) if signals else "{}"
        state = self._state % (stamp, step, time_r, parts[0], parts[1], encoded)
        leader, follower = (e2_r, e1_r) if r2.is_leader and not r1.is_leader else (e1_r, e2_r)
        metrics = self._metrics % (stamp, step, time_r, load, rod_length, load_error, e1_r, e2_r, leader, follower,
                                   _nullable(record.ik_time_leader_s), _nullable(record.ik_time_follower_s),
                                   _nullable(record.control_time_s))
        transforms: list[bytes] = []
        rod = None
        if scene:
            transforms = self._transforms_of(record, stamp, robots, joints)
            rod = self._rod_of(record, stamp, ends)
        return EncodedStep(transforms, rod, commands.encode(), state.encode(), metrics.encode())

    def _transforms_of(self, record: StepRecord, stamp: str, robots: list[list[str]],
                       joints: list[list[float]]) -> list[bytes]:
        values: list = []
        axes = self._axes
        for robot, pose, angles in zip(record.robots, robots, joints, strict=True):
            half = 0.5 * float(robot.pose_true.theta)
            values += (stamp, pose[0], pose[1], math.sin(half), math.cos(half))
            for (ax, ay, az), angle in zip(axes, angles, strict=True):
                h = 0.5 * angle
                sh = math.sin(h)
                values += (stamp, ax * sh, ay * sh, az * sh, math.cos(h))
        return (self._transforms % tuple(values)).encode().split(b"\n")

    def _rod_of(self, record: StepRecord, stamp: str, ends: list[list[float]]) -> bytes:
        span = np.subtract(record.robots[1].ee, record.robots[0].ee, dtype=float)
        length = math.sqrt(float(span.dot(span)))  # np.linalg.norm's arithmetic for a vector (BLAS's dot)
        if length < 1e-9 or not math.isfinite(length):
            return (self._rod_empty % stamp).encode()
        error = abs(float(record.load_length_error_m))
        if math.isfinite(error):
            red = min(max((error - ROD_GREEN_M) / (ROD_RED_M - ROD_GREEN_M), 0.0), 1.0)
        else:
            red = 1.0
        dx, dy, dz = (d / length for d in span.tolist())  # float arithmetic is NumPy's, element by element
        a, b = ends[0], ends[1]
        values = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2, *z_to_floats(dx, dy, dz), length,
                  float(red), float(1.0 - 0.7 * red)]
        check_finite(values, "/scene/rod")
        return (self._rod % (stamp, *values)).encode()
