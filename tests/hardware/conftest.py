"""Shared fixtures of the hardware tests: the harness's context with the project's arm model."""

import math

import numpy as np
import pytest

from methods.backend_protocol import BackendContext, RobotLimits
from methods.ik.arm_model import ArmModel
from methods.robot_state import Pose2D
from sims.assets import urdf_path

START_POSES = (Pose2D(1.0, -1.0, math.pi), Pose2D(1.65, -1.0, math.pi))
START_JOINTS = (np.array([0.0, -0.5, 0.6, -0.1]), np.array([0.05, -0.45, 0.55, -0.1]))


@pytest.fixture
def start_poses():
    return START_POSES


@pytest.fixture
def start_joints():
    return START_JOINTS


@pytest.fixture(scope="session")
def arm():
    return ArmModel.from_urdf(urdf_path())


@pytest.fixture(scope="session")
def limits(arm):
    return RobotLimits(0.26, 1.82, 1.0, 4.0, 0.033, 0.287, arm.lower, arm.upper, arm.velocity_limit)


@pytest.fixture
def context(arm, limits, tmp_path):
    return BackendContext(
        dt_s=0.08, seed=0, arm=arm, urdf_path=urdf_path(), limits=limits, load_length_m=0.65, run_dir=tmp_path
    )
