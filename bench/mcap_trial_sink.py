"""A `TrialSink` that writes one trial to an MCAP file that Foxglove opens as it is.

Channels (all JSON-encoded, each with a JSON schema):

========================  =========================  ==============================================
topic                     schema                     content
========================  =========================  ==============================================
``/tf``                   foxglove.FrameTransform    world -> robotN/base_footprint each step, the
                                                     arm joints each step, fixed links once
``/scene/obstacles``      foxglove.SceneUpdate       obstacle prisms, once
``/scene/trajectories``   foxglove.SceneUpdate       desired trajectories T_a and projections P_a
``/scene/robots``         foxglove.SceneUpdate       chassis boxes and arm links, frame-locked, once
``/scene/rod``            foxglove.SceneUpdate       the rod between both end effectors, each step
``/robotN/target``        foxglove.PoseInFrame       current target waypoint of robot N, each step
``/events``               foxglove.Log               `event` calls, target switches, stops
``/commands``             bench.Commands             v, omega, joint targets of both robots
``/state``                bench.State                measured state of both robots, signals
``/metrics/step``         bench.StepMetrics          l(t), rod length, tracking errors, solve times
``/world``                bench.World                planned trajectories and obstacles, once
``/config``               bench.Config               resolved config, once
``/metrics/final``        bench.FinalMetrics         final metrics, once at `finish`
========================  =========================  ==============================================

Log time is the trial's wall-clock start plus trial time (``time_s`` of each record), so Foxglove
shows the date the trial ran; every message's ``timestamp`` is trial time. The messages themselves
are built in `bench.mcap_messages`; those of every step (``/tf``, ``/scene/rod``, ``/commands``, ``/state``,
``/metrics/step``) are formatted by `bench.mcap_step_encoder` to the same bytes, and the file is
written by `bench.mcap_chunk_writer` (one `struct` pack a message, where the `mcap` library's
`Writer` builds a record object). Chunks
are small and flushed at least every ``flush_period_s`` of log time or of wall time, whichever comes
first, so a process killed mid-trial leaves a file from which a streaming reader
(`bench.trial_log.read_trial_log`) recovers every message but the last ``flush_period_s`` or so.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from bench.arm_link_chain import ArmLinkChain, axis_angle_quaternion
from bench.foxglove_schemas import FOXGLOVE_SCHEMAS, LOG_LEVELS
from bench.harness_log_schemas import HARNESS_SCHEMAS
from bench.mcap_chunk_writer import McapChunkWriter
from bench.mcap_messages import (  # the sink's message builders
    IDENTITY,
    ROBOT_COLOURS,
    WORLD_FRAME,
    cylinder,
    derived_events,
    encode_json,
    frame_transform,
    obstacle_entity,
    plain_config,
    pose_message,
    rgba,
    ros_time,
    scalar,
    scene_entity,
    scene_update,
    to_ns,
    trajectory_entities,
    vector,
    world_message,
    z_to,
)
from bench.mcap_step_encoder import EncodedStep, StepEncoder
from bench.step_record import ROBOTS, StepRecord
from methods.errors import ConfigError, HarnessError, check_choice, check_non_negative, check_positive
from methods.planning.planned_trajectories import PlannedTrajectories

__all__ = ["CHANNELS", "McapTrialSink"]

#: Topic -> schema name of every channel the sink writes.
CHANNELS: dict[str, str] = {
    "/tf": "foxglove.FrameTransform",
    "/scene/obstacles": "foxglove.SceneUpdate",
    "/scene/trajectories": "foxglove.SceneUpdate",
    "/scene/robots": "foxglove.SceneUpdate",
    "/scene/rod": "foxglove.SceneUpdate",
    **{f"/{name}/target": "foxglove.PoseInFrame" for name in ROBOTS},
    "/events": "foxglove.Log",
    "/commands": "bench.Commands",
    "/state": "bench.State",
    "/metrics/step": "bench.StepMetrics",
    "/world": "bench.World",
    "/config": "bench.Config",
    "/metrics/final": "bench.FinalMetrics",
}

_LOGGER_NAME = "bench.trial"
#: Waffle Pi chassis box in base_link [m] (FACTS.md), wheel geometry [m].
_CHASSIS_CENTRE, _CHASSIS_SIZE = (-0.064, 0.0, 0.047), (0.266, 0.266, 0.094)
_WHEEL_Y, _WHEEL_Z, _WHEEL_RADIUS, _WHEEL_WIDTH = 0.144, 0.023, 0.033, 0.018
_LINK_DIAMETER_M = 0.03


class McapTrialSink:
    """Write a trial's records to ``path`` as MCAP with Foxglove-readable JSON channels.

    Args:
        path: File to write (``<run dir>/trial.mcap``); its directory must exist.
        chunk_size: Uncompressed chunk size [bytes] at which a chunk is closed and written.
        flush_period_s: Longest stretch of log time, or of wall time, without a flush [s].
        derive_events: Also log the target switches and sync stops seen in the records as
            ``/events`` (the trial loop sends the rest: role changes, IK failures, faults, the
            failure reason).
        chain: Link chain of one robot for the arm frame transforms (the Waffle Pi + OMX).
        compression: ``"zstd"`` or ``"none"`` for the chunks.
        scene_period_s: Least log time between two writes of the moving 3-D scene (``/tf`` of the
            bases and joints, ``/scene/rod``) [s]; 0 writes it every step. The harness channels
            (commands, state, step metrics) are always written every step, and the last step's
            scene is always written.
        wall_start_ns: The trial's wall-clock start [ns since the Unix epoch] (default: now). Log
            and publish times are this plus the trial time, so Foxglove shows the date the trial
            ran; the messages' own ``timestamp`` fields stay the trial (simulated) time.
    """

    def __init__(
        self,
        path: Path,
        *,
        chunk_size: int = 64 * 1024,
        flush_period_s: float = 0.5,
        derive_events: bool = True,
        chain: ArmLinkChain | None = None,
        compression: str = "zstd",
        scene_period_s: float = 0.0,
        wall_start_ns: int | None = None,
    ) -> None:
        self.path = Path(path)
        if not self.path.parent.is_dir():
            raise ConfigError("path", f"directory {self.path.parent} does not exist")
        if int(chunk_size) < 256:
            raise ConfigError("chunk_size", f"must be >= 256 bytes, got {chunk_size!r}")
        self.chunk_size = int(chunk_size)
        self.flush_period_s = check_positive("flush_period_s", flush_period_s)
        self.derive_events = bool(derive_events)
        self.scene_period_s = check_non_negative("scene_period_s", scene_period_s)
        self.wall_start_ns = time.time_ns() if wall_start_ns is None else int(wall_start_ns)
        self._last_scene_ns: int | None = None
        self._scene_pending: StepRecord | None = None
        self.chain = chain if chain is not None else ArmLinkChain()
        self._encoder = StepEncoder(self.chain)
        self._compression = check_choice("compression", compression, ("zstd", "none"))
        self._file: IO[bytes] | None = None
        self._writer: McapChunkWriter | None = None
        self._channels: dict[str, int] = {}
        self._finished = False
        self._trajectories: PlannedTrajectories | None = None
        self._previous: StepRecord | None = None
        self._last_log_ns = 0
        self._last_flush_log_ns = 0
        self._last_flush_wall = 0.0
        self.messages_written = 0

    # --- TrialSink -------------------------------------------------------------------------------

    def start(self, config: Mapping[str, Any], trajectories: PlannedTrajectories) -> None:
        """Write the config, the planned world, the static scene and the fixed link transforms."""
        self._open()
        self._trajectories = trajectories
        stamp = ros_time(0)
        self._write("/config", 0, {"timestamp": stamp, "config": plain_config(config)})
        self._write("/world", 0, world_message(trajectories, stamp))
        self._write("/scene/obstacles", 0, scene_update([obstacle_entity(o, i, stamp) for i, o in
                                                         enumerate(trajectories.obstacles)]))
        self._write("/scene/trajectories", 0, scene_update(trajectory_entities(trajectories, stamp)))
        self._write("/scene/robots", 0, scene_update(self._robot_entities(stamp)))
        for name in ROBOTS:
            for t in self.chain.fixed:
                self._write("/tf", 0, frame_transform(stamp, t, name))
        self._flush()

    def step(self, record: StepRecord) -> None:
        """Write one control step: transforms, rod, targets (when they change), commands, state, metrics."""
        writer = self._open()
        ns = to_ns(record.time_s)
        stamp = self._encoder.stamp(ns)
        due = self._last_scene_ns is None or ns - self._last_scene_ns >= self.scene_period_s * 1e9 - 1
        encoded = self._encoder.encode(record, stamp, scene=due)
        if due:
            self._write_scene(encoded, ns)
        self._scene_pending = None if due else record
        for i, (name, robot) in enumerate(zip(ROBOTS, record.robots, strict=True)):
            previous = self._previous.robots[i].target_index if self._previous is not None else None
            if robot.target_index != previous:
                target = self._target_pose(i, robot.target_index)
                if target is not None:
                    self._write(f"/{name}/target", ns, {"timestamp": ros_time(ns), "frame_id": WORLD_FRAME,
                                                        "pose": target})
        wall_ns = self.wall_start_ns + ns
        channels = self._channels
        writer.add_message(channels["/commands"], wall_ns, encoded.commands)
        writer.add_message(channels["/state"], wall_ns, encoded.state)
        writer.add_message(channels["/metrics/step"], wall_ns, encoded.step_metrics)
        self._wrote(ns, 3)
        if self.derive_events and self._previous is not None:
            for level, message in derived_events(self._previous, record):
                self._log(ns, level, message)
        self._previous = record
        self._maybe_flush(ns)

    def _write_scene(self, encoded: EncodedStep, ns: int) -> None:
        """The moving part of the 3-D scene: base and joint transforms, the rod."""
        writer, wall_ns = self._open(), self.wall_start_ns + ns
        writer.add_messages(self._channels["/tf"], wall_ns, encoded.transforms)
        writer.add_message(self._channels["/scene/rod"], wall_ns, encoded.rod)  # type: ignore[arg-type]
        self._wrote(ns, len(encoded.transforms) + 1)
        self._last_scene_ns = ns

    def event(self, time_s: float, level: str, message: str) -> None:
        """Write a `foxglove.Log` line; errors are flushed at once."""
        self._open()
        check_choice("level", level, tuple(LOG_LEVELS))
        ns = to_ns(time_s)
        self._log(ns, level, message)
        if LOG_LEVELS[level] >= LOG_LEVELS["error"]:
            self._flush()
        else:
            self._maybe_flush(ns)

    def finish(self, metrics: Mapping[str, Any]) -> None:
        """Write the final metrics and close the file; later calls do nothing."""
        if self._finished:
            return
        try:
            writer = self._open()
            if self._scene_pending is not None:  # the last step's scene was skipped by scene_period_s
                pending_ns = to_ns(self._scene_pending.time_s)
                stamp = self._encoder.stamp(pending_ns)
                self._write_scene(self._encoder.encode(self._scene_pending, stamp, scene=True), pending_ns)
            ns = self._last_log_ns
            plain = {str(k): scalar(v) for k, v in metrics.items()}
            self._write("/metrics/final", ns, {"timestamp": ros_time(ns), "metrics": plain})
            writer.finish()
        finally:
            self._finished = True
            if self._file is not None:
                self._file.close()

    # --- context manager ---------------------------------------------------------------------------

    def __enter__(self) -> McapTrialSink:
        return self

    def __exit__(self, *exc: object) -> None:
        self.finish({})

    # --- internals ---------------------------------------------------------------------------------

    def _open(self) -> McapChunkWriter:
        if self._finished:
            raise HarnessError(f"{self.path}: the trial log is finished; nothing more can be written")
        if self._writer is not None:
            return self._writer
        self._file = open(self.path, "wb")  # noqa: SIM115 - closed in finish()
        writer = self._writer = McapChunkWriter(self._file, chunk_size=self.chunk_size, compression=self._compression)
        schema_ids: dict[str, int] = {}
        all_schemas = {**FOXGLOVE_SCHEMAS, **HARNESS_SCHEMAS}
        for topic, schema_name in CHANNELS.items():
            if schema_name not in schema_ids:
                data = json.dumps(all_schemas[schema_name]).encode()  # as the library writer's files had it
                schema_ids[schema_name] = writer.register_schema(schema_name, "jsonschema", data)
            self._channels[topic] = writer.register_channel(topic, "json", schema_ids[schema_name])
        self._last_flush_wall = time.monotonic()
        return writer

    def _write(self, topic: str, log_ns: int, message: dict[str, Any]) -> None:
        data = encode_json(message).encode()
        # log_ns is trial time; the file's clock is the wall clock
        self._open().add_message(self._channels[topic], self.wall_start_ns + log_ns, data)
        self._wrote(log_ns, 1)

    def _wrote(self, log_ns: int, count: int) -> None:
        if log_ns > self._last_log_ns:
            self._last_log_ns = log_ns
        self.messages_written += count

    def _log(self, ns: int, level: str, message: str) -> None:
        self._write("/events", ns, {
            "timestamp": ros_time(ns),
            "level": LOG_LEVELS[level],
            "message": str(message),
            "name": _LOGGER_NAME,
            "file": "",
            "line": 0,
        })

    def _maybe_flush(self, log_ns: int) -> None:
        period_ns = self.flush_period_s * 1e9
        wall_due = time.monotonic() - self._last_flush_wall >= self.flush_period_s
        if log_ns - self._last_flush_log_ns >= period_ns or wall_due:
            self._flush()

    def _flush(self) -> None:
        self._open().flush()
        self._last_flush_log_ns = self._last_log_ns
        self._last_flush_wall = time.monotonic()

    def _target_pose(self, robot: int, index: int) -> dict[str, Any] | None:
        if self._trajectories is None:
            return None
        waypoints = self._trajectories.waypoints[robot]
        i = min(max(int(index), 0), len(waypoints) - 1)
        j = min(i + 1, len(waypoints) - 1)
        direction = waypoints[j] - waypoints[max(j - 1, 0)]
        heading = math.atan2(direction[1], direction[0])
        return pose_message(waypoints[i], axis_angle_quaternion((0.0, 0.0, 1.0), heading))

    def _robot_entities(self, stamp: dict[str, int]) -> list[dict[str, Any]]:
        entities = []
        for name in ROBOTS:
            colour = rgba(*ROBOT_COLOURS[name], 1.0)
            dark = rgba(0.15, 0.15, 0.15, 1.0)
            wheel_q = axis_angle_quaternion((1.0, 0.0, 0.0), math.pi / 2)
            wheels = [
                cylinder((0.0, side * _WHEEL_Y, _WHEEL_Z), wheel_q,
                          (2 * _WHEEL_RADIUS, 2 * _WHEEL_RADIUS, _WHEEL_WIDTH), dark)
                for side in (1.0, -1.0)
            ]
            base = scene_entity(stamp, f"{name}/base_link", f"{name}/chassis", frame_locked=True)
            base["cubes"] = [{"pose": pose_message(_CHASSIS_CENTRE, IDENTITY), "size": vector(_CHASSIS_SIZE),
                              "color": colour}]
            base["cylinders"] = wheels
            entities.append(base)
            for joint in self.chain.joints:
                if joint.parent in (self.chain.root, "base_link"):
                    continue
                segment = np.array(joint.origin)
                length = float(np.linalg.norm(segment))
                if length < 1e-9:
                    continue
                link = scene_entity(stamp, f"{name}/{joint.parent}", f"{name}/{joint.parent}", frame_locked=True)
                link["cylinders"] = [cylinder(tuple(segment / 2), z_to(segment / length),
                                               (_LINK_DIAMETER_M, _LINK_DIAMETER_M, length),
                                               rgba(0.75, 0.75, 0.78, 1.0))]
                entities.append(link)
        return entities


# --- message builders --------------------------------------------------------------------------------
