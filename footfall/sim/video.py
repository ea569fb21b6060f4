"""Offscreen video of a MuJoCo model posed frame by frame (MP4, or GIF without ffmpeg).

Rendering needs an OpenGL context without a screen: MuJoCo's EGL or OSMesa backend
(``MUJOCO_GL=egl``, set by the ``footfall`` command when there is no display) and the
system's libEGL or libOSMesa; encoding needs the ``video`` extra (imageio, imageio-ffmpeg).
Where either is missing, :func:`open_video` says why and returns None, and the run goes on
without video.

Frames show poses, not physics: :class:`FrameRenderer` sets a model's ``qpos`` in its own
``MjData`` and runs ``mj_forward``, so a simulation's video can be drawn during the run or
afterwards from its log (:mod:`footfall.sim.replay`) alike.

Without a GPU, Mesa draws in software (llvmpipe), where shadows, reflections and
multisampling are most of a frame's cost: :attr:`VideoSettings.quality` ``"auto"`` leaves
them out there and keeps them on a GPU.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from footfall.errors import InvalidInputError


@dataclass(frozen=True)
class CameraView:
    """Where a camera that tracks the robot's root body looks from.

    Attributes
    ----------
    azimuth
        [deg] about the world z axis; 0 looks along +x, 90 along +y.
    elevation
        [deg]; negative looks down.
    distance
        From the tracked point [m].
    """

    azimuth: float
    elevation: float
    distance: float


CAMERAS = {
    "follow": CameraView(135.0, -15.0, 3.0),
    "side": CameraView(90.0, -5.0, 3.5),
    "front": CameraView(180.0, -5.0, 3.5),
    "top": CameraView(90.0, -90.0, 5.0),
}
"""Camera views by name: ``follow`` from the side-front, ``side`` from the robot's right
(walking along +x goes left to right), ``front`` facing it, ``top`` from above."""


QUALITIES = ("auto", "full", "fast")
"""Video qualities: ``full`` draws MuJoCo's shadows and reflections with the model's
multisampling, ``fast`` none of them, ``auto`` fast where OpenGL draws in software."""

SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast")
"""Names in ``GL_RENDERER`` of Mesa's software rasterizers (no GPU)."""


@dataclass(frozen=True)
class VideoSettings:
    """What a video shows and how it is sampled.

    Attributes
    ----------
    camera
        A name of :data:`CAMERAS`.
    width, height
        Frame size [pixels].
    fps
        Frames per second of simulated time [1/s].
    quality
        One of :data:`QUALITIES`.

    Raises
    ------
    InvalidInputError
        An unknown camera or quality, or a size or rate that is not positive.
    """

    camera: str = "follow"
    width: int = 640
    height: int = 480
    fps: float = 30.0
    quality: str = "auto"

    def __post_init__(self) -> None:
        if self.camera not in CAMERAS:
            raise InvalidInputError(f"unknown camera {self.camera!r}; known: {', '.join(CAMERAS)}")
        if self.quality not in QUALITIES:
            raise InvalidInputError(
                f"unknown video quality {self.quality!r}; known: {', '.join(QUALITIES)}"
            )
        if self.width <= 0 or self.height <= 0 or not self.fps > 0:
            raise InvalidInputError(
                f"a video needs a positive size and frame rate, not {self.width}×{self.height} "
                f"pixels at {self.fps} frames/s"
            )


def parse_resolution(text: str) -> tuple[int, int]:
    """Return (width, height) [pixels] from ``"WxH"``, e.g. ``"1280x720"``.

    Raises
    ------
    InvalidInputError
        Not of that form.
    """
    match = re.fullmatch(r"\s*(\d+)\s*[x×]\s*(\d+)\s*", text)
    if match is None:
        raise InvalidInputError(f"a resolution is WIDTHxHEIGHT in pixels (1280x720), not {text!r}")
    return int(match[1]), int(match[2])


def aim(camera: mujoco.MjvCamera, view: str, body: int = 1) -> None:
    """Make ``camera`` track ``body`` (default: the robot's root) from view ``view``."""
    chosen = CAMERAS[view]
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = body
    camera.azimuth, camera.elevation = chosen.azimuth, chosen.elevation
    camera.distance = chosen.distance


def software_rendered() -> bool:
    """Return whether the current OpenGL context draws in software (Mesa's rasterizers).

    False where the context does not say (a video is then drawn in full).
    """
    try:
        from OpenGL import GL  # PyOpenGL, which mujoco requires

        renderer = GL.glGetString(GL.GL_RENDERER) or b""
    except Exception:  # PyOpenGL's errors are its own classes; any of them: unknown
        return False
    return any(name in renderer.decode(errors="replace") for name in SOFTWARE_RENDERERS)


class FrameRenderer:
    """Draws a model at given joint positions, with its own data (no physics is run).

    Attributes
    ----------
    fast
        Whether it draws without shadows, reflections and multisampling
        (:attr:`VideoSettings.quality`).
    """

    def __init__(self, model: mujoco.MjModel, settings: VideoSettings) -> None:
        # The offscreen buffer must hold the frame; its size is display-only state.
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, settings.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, settings.height)
        self.model, self.settings = model, settings
        self._renderer = mujoco.Renderer(model, height=settings.height, width=settings.width)
        # The renderer's context is current: its GL_RENDERER says whether a GPU draws.
        self.fast = settings.quality == "fast" or (
            settings.quality == "auto" and software_rendered()
        )
        if self.fast:
            if model.vis.quality.offsamples:  # the offscreen buffer is made with them
                self._renderer.close()
                model.vis.quality.offsamples = 0
                self._renderer = mujoco.Renderer(
                    model, height=settings.height, width=settings.width
                )
            flags = self._renderer.scene.flags
            flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
            flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        self._data = mujoco.MjData(model)
        self._camera = mujoco.MjvCamera()
        aim(self._camera, settings.camera)

    def render(self, qpos: npt.ArrayLike) -> npt.NDArray[np.uint8]:
        """Return the frame [height × width × RGB] of the model at ``qpos`` (MuJoCo's)."""
        self._data.qpos[:] = qpos
        mujoco.mj_forward(self.model, self._data)
        self._renderer.update_scene(self._data, self._camera)
        return np.asarray(self._renderer.render())

    def close(self) -> None:
        """Free the OpenGL context."""
        self._renderer.close()


def open_renderer(model: mujoco.MjModel, settings: VideoSettings) -> FrameRenderer | None:
    """Return a renderer, or None after saying why there is none (no OpenGL context)."""
    try:
        renderer = FrameRenderer(model, settings)
    except Exception as error:  # MuJoCo raises several types when no GL context exists
        print(f"  video skipped: no offscreen OpenGL renderer ({type(error).__name__}: {error})")
        return None
    if renderer.fast and settings.quality == "auto":
        print(
            "  video: software OpenGL (no GPU), drawn without shadows, reflections and "
            "antialiasing (quality 'full' draws them, several times slower)"
        )
    return renderer


class VideoRecorder:
    """Writes a frame to ``path`` for each 1/fps of simulated time (see :meth:`capture`)."""

    def __init__(self, renderer: FrameRenderer, writer: Any, path: Path) -> None:
        self.path, self._renderer, self._writer = path, renderer, writer
        self._next_time = 0.0

    def capture(self, time: float, qpos: npt.ArrayLike) -> bool:
        """Add the frame of the pose ``qpos`` at ``time`` [s] if a frame is due; say if one was.

        Frame n shows the first pose at or after n / fps.
        """
        if time + 1e-9 < self._next_time:
            return False
        self._writer.append_data(self._renderer.render(qpos))
        self._next_time += 1.0 / self._renderer.settings.fps
        return True

    def close(self) -> None:
        """Finish the file."""
        self._writer.close()
        self._renderer.close()


def open_video(
    model: mujoco.MjModel, path: Path, settings: VideoSettings | None = None
) -> VideoRecorder | None:
    """Return a recorder writing ``path`` (.mp4), or None after saying why it cannot."""
    settings = settings or VideoSettings()
    try:
        import imageio.v2 as imageio
    except ImportError:
        print("  video skipped: install the 'video' extra (imageio, imageio-ffmpeg)")
        return None
    renderer = open_renderer(model, settings)
    if renderer is None:
        return None
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        writer = imageio.get_writer(path, fps=settings.fps, macro_block_size=8)
    except (ImportError, RuntimeError, ValueError):  # no ffmpeg: a GIF instead
        path = path.with_suffix(".gif")
        writer = imageio.get_writer(path, duration=1.0 / settings.fps)
    return VideoRecorder(renderer, writer, path)
