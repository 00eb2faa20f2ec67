"""Build each robot's `RobotIO` for the configured hardware (real ports, or the emulators' ports)."""

from __future__ import annotations

from hardware.drivers.arm_servos import ArmServos
from hardware.drivers.canopen_master import CanopenMaster
from hardware.drivers.canopen_robot_io import CanopenRobotIO
from hardware.drivers.cia402_wheel_drives import Cia402WheelDrives
from hardware.drivers.dynamixel_port import DynamixelPort
from hardware.drivers.dynamixel_robot_io import DynamixelRobotIO
from hardware.drivers.opencr_robot_io import OpenCrRobotIO
from hardware.drivers.robot_io import RobotIO
from hardware.drivers.xm430_bus import Xm430Bus
from hardware.emulation.emulated_rig import EmulatedRig
from hardware.hardware_config import ROBOTS, HardwareConfig
from methods.backend_protocol import RobotLimits
from methods.errors import ConfigError


def build_emulated_rig(
    config: HardwareConfig, limits: RobotLimits, *, realtime: bool, seed: int, with_faults: bool = True
) -> EmulatedRig:
    """The emulators of ``config``'s device kind, answering at the configured IDs (not started).

    Args:
        config: The ``hardware`` group (``hardware=emulated``).
        limits: The robots' limits (wheel radius and separation).
        realtime: Pace the emulators on the wall clock, or on a manual clock the backend advances.
        seed: Seed of the fault draws.
        with_faults: Inject ``config.faults`` (the device check does not).
    """
    robots = config.robots
    return EmulatedRig(
        config.device,
        ROBOTS,
        limits.wheel_radius_m,
        limits.wheel_separation_m,
        config.faults if with_faults else {},
        realtime=realtime,
        seed=seed,
        counts_per_rev=config.counts_per_rev,
        can_nodes={r.name: (r.can.left_node, r.can.right_node) for r in robots if r.can is not None},
        arm_ids={r.name: r.dynamixel.arm_ids for r in robots if r.dynamixel is not None},
        extra_ids={r.name: r.dynamixel.extra_ids for r in robots if r.dynamixel is not None},
        wheel_ids={r.name: r.dynamixel.wheel_ids for r in robots if r.dynamixel is not None},
        opencr_ids={r.name: r.opencr.device_id for r in robots if r.opencr is not None},
    )


def profile_settings(config: HardwareConfig) -> tuple[int, int, int]:
    """The joints' (Profile Acceleration, Profile Velocity, hold Profile Velocity) in servo units.

    Under ``hardware.speed_scale`` s the robots' time runs 1/s slower: velocities scale by s and
    accelerations by s^2 (0 stays 0, no profile; a set value stays at least 1).
    """
    s = config.speed_scale

    def scaled(value: int, factor: float) -> int:
        return max(1, round(value * factor)) if value else 0

    return (
        scaled(config.joint_profile_acceleration, s * s),
        scaled(config.joint_profile_velocity, s),
        scaled(config.hold_profile_velocity, s),
    )


def build_robot_ios(
    config: HardwareConfig, limits: RobotLimits, rig: EmulatedRig | None
) -> tuple[list[RobotIO], CanopenMaster | None]:
    """Return (robot1, robot2) buses and the shared CANopen master (``canopen`` only).

    Args:
        config: The hardware settings.
        limits: The robots' limits (geometry, joint limits written to the servos, wheel ramps).
        rig: The emulators whose ports replace the configured ones, or None for real robots.
    """
    ios: list[RobotIO] = []
    master: CanopenMaster | None = None
    profile = profile_settings(config)
    if config.device == "canopen":
        channel = rig.can_channel if rig is not None else config.can_channel
        interface = "virtual" if rig is not None else config.can_interface
        master = CanopenMaster(interface, channel, config.can_bitrate)
    for robot in config.robots:
        name = robot.name
        if config.device == "opencr":
            if robot.opencr is None:
                raise ConfigError(f"robots.{name}", "has no OpenCR settings")
            path = rig.port_name(name) if rig is not None else robot.opencr.port
            port = DynamixelPort(path, robot.opencr.baud_rate, config.latency_timer_ms, name)
            ios.append(
                OpenCrRobotIO(name, robot.opencr, port, limits.joint_lower_rad, limits.joint_upper_rad, *profile)
            )
            continue
        bus = robot.dynamixel
        if bus is None:
            raise ConfigError(f"robots.{name}", "has no Dynamixel bus settings")
        path = rig.port_name(name) if rig is not None else bus.port
        port = DynamixelPort(path, bus.baud_rate, config.latency_timer_ms, name)
        if config.device == "dynamixel":
            ios.append(
                DynamixelRobotIO(
                    name,
                    bus,
                    port,
                    limits.wheel_radius_m,
                    limits.wheel_separation_m,
                    config.wheel_model,
                    config.arm_model,
                    limits.joint_lower_rad,
                    limits.joint_upper_rad,
                    config.bus_watchdog_ms,
                    profile=profile,
                )
            )
            continue
        if robot.can is None or master is None:
            raise ConfigError(f"robots.{name}", "has no CANopen drive settings")
        wheel_accel = limits.max_linear_accel_mps2 / limits.wheel_radius_m
        wheels = Cia402WheelDrives(
            name,
            master,
            robot.can.left_node,
            robot.can.right_node,
            config.counts_per_rev,
            accel_radps2=wheel_accel,
            quick_stop_radps2=2.0 * wheel_accel,
            command_timeout_ms=config.drive_timeout_ms,
        )
        arm = ArmServos(
            Xm430Bus(name, port),
            bus.arm_ids,
            bus.extra_ids,
            config.arm_model,
            limits.joint_lower_rad,
            limits.joint_upper_rad,
            *profile,
        )
        ios.append(CanopenRobotIO(name, wheels, port, arm, limits.wheel_radius_m, limits.wheel_separation_m))
    return ios, master
