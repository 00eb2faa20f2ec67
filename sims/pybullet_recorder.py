"""Offscreen frames of a PyBullet trial (TinyRenderer, no display needed) written as an animated GIF."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import imageio.v3 as iio
import numpy as np
from PIL import Image, ImageDraw

from sims.pybullet_quiet_import import p

#: Vertical field of view of the camera in [deg].
FOV_DEG = 50.0
#: Near and far clipping planes in [m].
NEAR_M, FAR_M = 0.05, 30.0
#: Colours kept per GIF frame (palette size).
GIF_BITS = 8


class PybulletRecorder:
    """Renders the world every few control steps from a camera that follows the formation.

    Frames are rendered with PyBullet's TinyRenderer (``ER_TINY_RENDERER``, CPU, works in
    DIRECT mode), captioned with the trial time, quantised to a palette and streamed to
    ``path`` through imageio's Pillow writer; the GIF is finished by `close`.

    Args:
        client: PyBullet client id.
        path: Output file (``.gif``).
        width_px: Frame width in [px].
        height_px: Frame height in [px].
        frame_period_s: Trial time between two frames in [s].
        playback_speed: How many times faster than real time the GIF plays.
        distance_m: Camera distance from its target in [m].
        yaw_deg: Camera yaw in [deg].
        pitch_deg: Camera pitch in [deg].
    """

    def __init__(
        self,
        client: int,
        path: Path,
        width_px: int,
        height_px: int,
        frame_period_s: float,
        playback_speed: float,
        distance_m: float,
        yaw_deg: float,
        pitch_deg: float,
    ) -> None:
        self.client = client
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._size = (int(width_px), int(height_px))
        self._duration_ms = max(10.0, 1000.0 * frame_period_s / playback_speed)
        self._camera = (float(distance_m), float(yaw_deg), float(pitch_deg))
        self._projection = p.computeProjectionMatrixFOV(
            FOV_DEG, width_px / height_px, NEAR_M, FAR_M, physicsClientId=client
        )
        self._writer: Any = None
        self.frames = 0

    def capture(self, target: np.ndarray, caption: str) -> None:
        """Render one frame looking at ``target`` (3,) [m] and append it with ``caption``."""
        distance, yaw, pitch = self._camera
        view = p.computeViewMatrixFromYawPitchRoll(
            [float(v) for v in target], distance, yaw, pitch, 0.0, 2, physicsClientId=self.client
        )
        width, height = self._size
        _, _, rgba, _, _ = p.getCameraImage(
            width,
            height,
            view,
            self._projection,
            renderer=p.ER_TINY_RENDERER,
            flags=p.ER_NO_SEGMENTATION_MASK,
            lightDirection=[0.4, -0.6, 1.0],
            shadow=0,
            physicsClientId=self.client,
        )
        frame = np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[:, :, :3]
        image = Image.fromarray(np.ascontiguousarray(frame))
        draw = ImageDraw.Draw(image)
        bottom = draw.multiline_textbbox((4, 2), caption)[3]  # the caption may span several lines
        draw.rectangle([0, 0, width, bottom + 2], fill=(255, 255, 255))
        draw.multiline_text((4, 2), caption, fill=(0, 0, 0))
        if self._writer is None:
            self._writer = iio.imopen(self.path, "w", plugin="pillow")
        self._writer.write(np.asarray(image), bits=GIF_BITS, duration=self._duration_ms, loop=0)
        self.frames += 1

    def close(self) -> Path | None:
        """Finish the GIF; return its path, or None when no frame was captured. Safe to call twice."""
        if self._writer is None:
            return self.path if self.frames else None
        writer, self._writer = self._writer, None
        writer.close()
        return self.path
