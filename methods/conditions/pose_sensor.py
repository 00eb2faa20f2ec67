"""Localisation as a robot's controllers see it: noisy, biased samples at a finite rate.

A sample is the pose the backend reports plus a bias and white noise. The bias is a first-order
Gauss-Markov process on x, y and heading (stationary std ``pose_bias_m`` / ``heading_bias_rad``,
correlation time ``bias_time_constant_s``): the slowly wandering offset of a localisation system
against its map (AMCL) or of a motion-capture calibration, bounded, unlike a random walk.

Between samples the pose is either held (``hold``) or, as a ROS navigation stack forms it
(``odometry``), the last sample's correction ``T = sample * pose_at_sample^-1`` applied to the
backend's pose now: AMCL publishes the map -> odom transform at its own rate while odom -> base
follows the wheels at theirs.
"""

from __future__ import annotations

import math

import numpy as np

from methods.conditions.condition_settings import ConditionLevels
from methods.robot_state import Pose2D, wrap_angle


class PoseSensor:
    """The localisation of one robot.

    Args:
        levels: The scaled condition levels.
        dt_s: Control period in [s] (a sample interval at or below it samples every period).
        rng: This robot's ``pose_noise`` stream.
    """

    def __init__(self, levels: ConditionLevels, dt_s: float, rng: np.random.Generator) -> None:
        self.levels = levels
        self.dt_s = float(dt_s)
        self.rng = rng
        self.ideal = levels.senses_ideally(dt_s)
        # scalars, not arrays: a sample is a handful of float operations (the same ones, in the same order)
        self._sigma = (levels.pose_noise_m, levels.pose_noise_m, levels.heading_noise_rad)
        self._bias_sigma = (levels.pose_bias_m, levels.pose_bias_m, levels.heading_bias_rad)
        self._bias = (0.0, 0.0, 0.0)
        self._has_bias = any(self._bias_sigma)
        self._has_noise = any(self._sigma)
        self._holds = levels.pose_between_samples == "hold"
        self._interval_s = levels.pose_interval_s
        self._slack_s = 0.5 * self.dt_s  # half a period of slack against round-off in time_s
        self._normals: list[list[float]] = []  # the block of normals in threes
        self._next_normal = 0  # the next three's index in the block
        self._decays: dict[float, tuple[float, float, float]] = {}  # interval [s] -> `_decay_over`
        self._next_sample_s = 0.0
        self._due_s = math.inf if self.ideal else -math.inf  # when the next sample is due, less the slack [s]
        self._last_sample_s = 0.0
        self._sample: Pose2D | None = None
        self._pose_at_sample: Pose2D | None = None
        self.samples = 0

    def reset(self, time_s: float, pose: Pose2D) -> Pose2D:
        """Start over at ``time_s`` [s]: the bias from its stationary law, then the first sample."""
        self._normals, self._next_normal = [], 0
        if self._has_bias:
            n0, n1, n2 = self._draw()
            self._bias = (self._bias_sigma[0] * n0, self._bias_sigma[1] * n1, self._bias_sigma[2] * n2)
        else:
            self._bias = (0.0, 0.0, 0.0)
        self._sample = None
        self.samples = 0
        self._next_sample_s = time_s
        self._due_s = math.inf if self.ideal else -math.inf
        self._last_sample_s = time_s
        return self.measure(time_s, pose)

    def measure(self, time_s: float, pose: Pose2D) -> Pose2D:
        """The pose the controllers see at ``time_s`` [s] when the backend reports ``pose``."""
        if time_s < self._due_s:  # no sample due (always so when ideal)
            if self.ideal:
                return pose
            sample, at_sample = self._sample, self._pose_at_sample
            if self._holds or pose is at_sample:
                return sample  # type: ignore[return-value]
            return _compose(_compose(sample, _inverse(at_sample)), pose)  # type: ignore[arg-type]
        # a new sample: the bias moves on over the interval, then the white noise (one pass, in scalars)
        elapsed = time_s - self._last_sample_s
        bx, by, bt = self._bias
        triples, j = self._normals, self._next_normal
        if self._has_bias and elapsed > 0.0:
            decay = self._decays.get(elapsed)  # a few intervals recur (the period, to the last bit)
            if decay is None:
                decay = self._decay_over(elapsed)
            a, gain_p, gain_h = decay
            if j >= len(triples):
                triples, j = self._refill()
            n0, n1, n2 = triples[j]
            j += 1
            bx, by, bt = a * bx + gain_p * n0, a * by + gain_p * n1, a * bt + gain_h * n2
            self._bias = (bx, by, bt)
        if self._has_noise:
            if j >= len(triples):
                triples, j = self._refill()
            n0, n1, n2 = triples[j]
            j += 1
            sx, sy, st = self._sigma
            bx, by, bt = bx + sx * n0, by + sy * n1, bt + st * n2
        self._next_normal = j
        sample = self._sample = Pose2D(pose.x + bx, pose.y + by, wrap_angle(pose.theta + bt))
        self._pose_at_sample = pose
        self._last_sample_s = time_s
        due = self._next_sample_s + self._interval_s
        self._next_sample_s = due = due if due > time_s else time_s  # max(due, time_s)
        self._due_s = due - self._slack_s
        self.samples += 1
        return sample

    @property
    def bias(self) -> np.ndarray:
        """The bias now (x [m], y [m], heading [rad])."""
        return np.array(self._bias)

    def _decay_over(self, elapsed: float) -> tuple[float, float, float]:
        """The bias's decay factor over ``elapsed`` [s] and its innovation gains on x, y and heading (kept)."""
        a = math.exp(-elapsed / self.levels.bias_time_constant_s)
        gain = math.sqrt(1.0 - a * a)
        if len(self._decays) >= _DECAYS_KEPT:  # irregular sample times: start the memo over
            self._decays.clear()
        decay = self._decays[elapsed] = (a, gain * self._bias_sigma[0], gain * self._bias_sigma[2])
        return decay

    def _refill(self) -> tuple[list[list[float]], int]:
        """A new block of standard normals from the stream, in threes (the same numbers as one by one)."""
        self._normals = self.rng.standard_normal(_BLOCK).reshape(-1, 3).tolist()
        return self._normals, 0

    def _draw(self) -> list[float]:
        """Three standard normals, drawn from the stream in blocks (`measure` takes them inline)."""
        j = self._next_normal
        if j >= len(self._normals):
            _, j = self._refill()
        self._next_normal = j + 1
        return self._normals[j]


#: Normals drawn from the stream at a time (a multiple of 3: none is left over between blocks).
_BLOCK = 3 * 256
#: Decay factors kept by interval: more distinct intervals than this clear the memo.
_DECAYS_KEPT = 64


def _compose(a: Pose2D, b: Pose2D) -> Pose2D:
    """The SE(2) product a * b."""
    c, s = math.cos(a.theta), math.sin(a.theta)
    return Pose2D(a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta))


def _inverse(a: Pose2D) -> Pose2D:
    """The SE(2) inverse of a."""
    c, s = math.cos(a.theta), math.sin(a.theta)
    return Pose2D(-c * a.x - s * a.y, s * a.x - c * a.y, wrap_angle(-a.theta))
