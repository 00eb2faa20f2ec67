"""Pose2D's frame maps: one point on floats is the batched form to the bit."""

import numpy as np

from methods.robot_state import Pose2D


def test_one_point_maps_like_a_batch_of_one():
    rng = np.random.default_rng(0)
    for _ in range(500):
        pose = Pose2D(*(rng.normal(size=3) * 3))
        p = rng.normal(size=3)
        assert np.array_equal(pose.to_world(p), pose.to_world(p[None, :])[0])
        assert np.array_equal(pose.to_base(p), pose.to_base(p[None, :])[0])
        assert np.allclose(pose.to_base(pose.to_world(p)), p)
