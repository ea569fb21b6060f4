"""Offscreen video of a MuJoCo simulation (MP4, or GIF without ffmpeg).

Rendering needs an OpenGL context without a screen: MuJoCo's EGL or OSMesa backend
(``MUJOCO_GL=egl``, set by the ``footfall`` command when there is no display) and the
system's libEGL or libOSMesa; encoding needs the ``video`` extra (imageio, imageio-ffmpeg).
Where either is missing, :func:`open_video` says why and returns None, and the run goes on
without video.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

FPS = 30
"""Frames per second of the video."""


def follow_robot(camera: mujoco.MjvCamera) -> None:
    """Point ``camera`` at the robot's root body from the side-front, following it."""
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = 1
    camera.distance = 3.0
    camera.azimuth = 135.0
    camera.elevation = -15.0


class VideoRecorder:
    """Renders the scene every 1/FPS simulated seconds and writes it to ``path``.

    The camera follows the robot (:func:`follow_robot`).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        path: Path,
        writer: Any,
        renderer: mujoco.Renderer,
    ) -> None:
        self.model, self.data, self.path = model, data, path
        self._writer, self._renderer = writer, renderer
        self._camera = mujoco.MjvCamera()
        follow_robot(self._camera)
        self._next_time = 0.0

    def capture(self) -> None:
        """Add a frame if one is due at the current simulated time."""
        if self.data.time + 1e-9 < self._next_time:
            return
        self._renderer.update_scene(self.data, self._camera)
        self._writer.append_data(np.asarray(self._renderer.render()))
        self._next_time += 1.0 / FPS

    def close(self) -> None:
        """Finish the file."""
        self._writer.close()
        self._renderer.close()


def open_video(
    model: mujoco.MjModel, data: mujoco.MjData, path: Path, size: tuple[int, int] = (640, 480)
) -> VideoRecorder | None:
    """Return a recorder writing ``path`` (.mp4), or None after saying why it cannot."""
    try:
        renderer = mujoco.Renderer(model, height=size[1], width=size[0])
    except Exception as error:  # MuJoCo raises several types when no GL context exists
        print(f"  video skipped: no offscreen OpenGL renderer ({type(error).__name__}: {error})")
        return None
    try:
        import imageio.v2 as imageio
    except ImportError:
        renderer.close()
        print("  video skipped: install the 'video' extra (imageio, imageio-ffmpeg)")
        return None
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        writer = imageio.get_writer(path, fps=FPS, macro_block_size=8)
    except (ImportError, RuntimeError, ValueError):  # no ffmpeg: a GIF instead
        path = path.with_suffix(".gif")
        writer = imageio.get_writer(path, duration=1.0 / FPS)
    return VideoRecorder(model, data, path, writer, renderer)
