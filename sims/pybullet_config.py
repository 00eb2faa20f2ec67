"""Parameters of the PyBullet backend (``sim=pybullet``), read and checked from the ``sim`` config group."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from methods.backend_protocol import BackendCapabilities
from methods.errors import ConfigError, check_choice, check_in_range, check_non_negative, check_positive

#: Where the controllers' base pose comes from.
POSE_SOURCES = ("truth", "odometry")

#: Tolerance on physics_rate_hz * dt_s being a whole number.
_WHOLE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class PybulletConfig:
    """Every parameter of the PyBullet world; the defaults live in ``conf/sim/pybullet.yaml``.

    Attributes:
        physics_rate_hz: Physics rate in [Hz]; ``physics_rate_hz * dt_s`` must be a whole number.
        solver_iterations: Constraint-solver iterations per physics step.
        gui: Open the PyBullet viewer (needs a display) instead of running headless (DIRECT).
        render: Render offscreen frames (TinyRenderer) into ``trial.gif`` in the run directory.
        render_every: Control steps between two rendered frames.
        render_width_px: Width of a rendered frame in [px].
        render_height_px: Height of a rendered frame in [px].
        render_playback_speed: How many times faster than real time the GIF plays.
        camera_distance_m: Distance of the following camera from the formation's centre in [m].
        camera_pitch_deg: Camera pitch in [deg] (negative looks down).
        camera_yaw_deg: Camera yaw in [deg] about the world Z axis.
        pose_source: ``odometry`` (wheel odometry, what a real robot knows) or ``truth``
            (ground truth) as the pose handed to the controllers.
        odometry_noise_std: Standard deviation of the relative error added to each wheel's
            angle increment per control step [fraction] (0 = encoder quantisation only).
        encoder_resolution_rad: Wheel encoder resolution in [rad] (0 = exact angles).
        wheel_torque_nm: Wheel motor torque limit in [N m] (XM430-W210 stall torque).
        wheel_max_speed_radps: Largest wheel speed in [rad/s] (firmware cap).
        wheel_position_gain: Gain of the wheel servo's integral (position) action, in (0, 1].
        wheel_friction: Lateral friction coefficient of the wheels (the floor's is 1).
        caster_friction: Lateral friction coefficient of the ball casters.
        arm_torque_nm: Arm joint torque limit in [N m] (XM430-W350 stall torque).
        arm_position_gain: Position gain of PyBullet's joint position servo, in (0, 1].
        arm_velocity_gain: Velocity gain of PyBullet's joint position servo, in [0, 1].
        gripper_force_n: Force holding each gripper finger at its neutral position in [N].
        rod_mass_kg: Mass of the rod in [kg].
        rod_radius_m: Radius of the rod in [m].
        fixture_height_m: Length of each vertical fixture's revolute axis in [m] (the spacing
            of the two point constraints that make the hinge).
        rod_axial_stiffness_npm: Axial stiffness of the load path (arms, grippers, fixtures,
            lumped into the rod) in [N/m].
        rod_axial_damping_nspm: Axial damping of the load path in [N s/m].
        reset_length_tolerance_m: Largest |end-effector distance - rod length| at reset in [m];
            a larger mismatch makes the first reading a failure.
    """

    physics_rate_hz: float
    solver_iterations: int
    gui: bool
    render: bool
    render_every: int
    render_width_px: int
    render_height_px: int
    render_playback_speed: float
    camera_distance_m: float
    camera_pitch_deg: float
    camera_yaw_deg: float
    pose_source: str
    odometry_noise_std: float
    encoder_resolution_rad: float
    wheel_torque_nm: float
    wheel_max_speed_radps: float
    wheel_position_gain: float
    wheel_friction: float
    caster_friction: float
    arm_torque_nm: float
    arm_position_gain: float
    arm_velocity_gain: float
    gripper_force_n: float
    rod_mass_kg: float
    rod_radius_m: float
    fixture_height_m: float
    rod_axial_stiffness_npm: float
    rod_axial_damping_nspm: float
    reset_length_tolerance_m: float

    def substeps(self, dt_s: float) -> int:
        """Physics steps per control step of ``dt_s`` [s] (checked to be whole at construction)."""
        return round(self.physics_rate_hz * dt_s)

    def __post_init__(self) -> None:
        """Check every key's kind and range (keys unprefixed: the registry adds ``sim.``)."""
        for key in ("gui", "render"):
            if not isinstance(getattr(self, key), bool):
                raise ConfigError(key, f"must be true or false, got {getattr(self, key)!r}")
        for key in ("solver_iterations", "render_every", "render_width_px", "render_height_px"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(key, f"must be a whole number >= 1, got {value!r}")
        for key in _POSITIVE:
            check_positive(key, getattr(self, key))
        for key in _NON_NEGATIVE:
            check_non_negative(key, getattr(self, key))
        check_in_range("camera_pitch_deg", self.camera_pitch_deg, -89.0, 89.0)
        check_in_range("camera_yaw_deg", self.camera_yaw_deg, -360.0, 360.0)
        check_in_range("arm_position_gain", self.arm_position_gain, 0.0, 1.0, low_open=True)
        check_in_range("wheel_position_gain", self.wheel_position_gain, 0.0, 1.0, low_open=True)
        check_in_range("arm_velocity_gain", self.arm_velocity_gain, 0.0, 1.0)
        check_choice("pose_source", self.pose_source, POSE_SOURCES)

    @property
    def capabilities(self) -> BackendCapabilities:
        """The wheels ramp (torque-limited motors); poses are estimated with ``pose_source=odometry``."""
        return BackendCapabilities(drives_ramp=True, poses_estimated=self.pose_source == "odometry")

    def check_period(self, dt_s: float) -> None:
        """Raise `ConfigError` (key ``physics_rate_hz``) unless ``dt_s`` [s] is a whole number of physics steps."""
        ratio = self.physics_rate_hz * check_positive("dt_s", dt_s)
        if round(ratio) < 1 or not math.isclose(ratio, round(ratio), rel_tol=0.0, abs_tol=_WHOLE_TOLERANCE):
            raise ConfigError(
                "physics_rate_hz",
                f"physics_rate_hz * dt_s must be a whole number of physics steps per control step, "
                f"got {self.physics_rate_hz:g} Hz * {dt_s:g} s = {ratio:g} (e.g. 250 Hz with 0.08 s = 20)",
            )

    @classmethod
    def from_mapping(cls, cfg: Mapping[str, Any], dt_s: float) -> PybulletConfig:
        """Read and check the ``sim`` group (``name`` and every field above) for a control period ``dt_s`` [s].

        Raises:
            ConfigError: A key is missing, unknown, of the wrong kind or out of range, or the
                physics rate does not give a whole number of physics steps per control step.
        """
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(cfg) - fields - {"name"})
        if unknown:
            raise ConfigError(unknown[0], f"unknown key of sim=pybullet; known keys: {', '.join(sorted(fields))}")
        missing = sorted(fields - set(cfg))
        if missing:
            raise ConfigError(missing[0], "missing (conf/sim/pybullet.yaml gives every key)")
        config = cls(**{key: cfg[key] for key in fields})
        config.check_period(dt_s)
        return config


#: Keys that must be > 0.
_POSITIVE = (
    "physics_rate_hz", "render_playback_speed", "camera_distance_m", "wheel_torque_nm", "wheel_max_speed_radps",
    "arm_torque_nm", "rod_mass_kg", "rod_radius_m", "fixture_height_m", "reset_length_tolerance_m",
    "rod_axial_stiffness_npm",
)
#: Keys that must be >= 0.
_NON_NEGATIVE = (
    "odometry_noise_std", "encoder_resolution_rad", "wheel_friction", "caster_friction", "gripper_force_n",
    "rod_axial_damping_nspm",
)
