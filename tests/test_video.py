import mujoco
import pytest

from footfall.errors import InvalidInputError
from footfall.sim.video import CAMERAS, VideoSettings, aim, parse_resolution


def test_resolutions_are_read_as_width_by_height() -> None:
    assert parse_resolution("1280x720") == (1280, 720)
    assert parse_resolution(" 640 × 480 ") == (640, 480)
    for bad in ("1280", "1280x", "axb", "-3x4"):
        with pytest.raises(InvalidInputError, match="WIDTHxHEIGHT"):
            parse_resolution(bad)


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"camera": "orbit"}, "unknown camera 'orbit'; known: follow, side, front, top"),
        ({"width": 0}, "positive size"),
        ({"fps": 0.0}, "positive size and frame rate"),
        ({"fps": float("nan")}, "positive size and frame rate"),
        ({"quality": "best"}, "unknown video quality 'best'; known: auto, full, fast"),
    ],
)
def test_bad_video_settings_are_refused_by_name(fields: dict[str, object], message: str) -> None:
    with pytest.raises(InvalidInputError, match=message):
        VideoSettings(**fields)  # type: ignore[arg-type]


@pytest.mark.parametrize("name", sorted(CAMERAS))
def test_every_camera_tracks_the_robot_root_from_its_view(name: str) -> None:
    camera = mujoco.MjvCamera()
    aim(camera, name)
    view = CAMERAS[name]
    assert camera.type == mujoco.mjtCamera.mjCAMERA_TRACKING
    assert camera.trackbodyid == 1
    assert (camera.azimuth, camera.elevation, camera.distance) == (
        view.azimuth,
        view.elevation,
        view.distance,
    )


def test_the_side_camera_sees_walking_along_x_go_left_to_right() -> None:
    # MuJoCo's camera looks along (cos az cos el, sin az cos el, sin el); its right is
    # forward × z: for the side view that is +x.
    import numpy as np

    view = CAMERAS["side"]
    az, el = np.radians(view.azimuth), np.radians(view.elevation)
    forward = np.array([np.cos(az) * np.cos(el), np.sin(az) * np.cos(el), np.sin(el)])
    right = np.cross(forward, [0.0, 0.0, 1.0])
    assert right[0] > 0.99 * np.linalg.norm(right)


DRAW_EACH_QUALITY = """
import json, mujoco, numpy as np
from footfall.sim.video import FrameRenderer, VideoSettings, software_rendered
SCENE = (
    "<mujoco><worldbody><light pos='0 0 3' castshadow='true'/>"
    "<geom type='plane' size='2 2 0.1'/><body pos='0 0 0.5'><freejoint/>"
    "<geom type='box' size='0.1 0.1 0.1' rgba='1 0 0 1'/></body></worldbody></mujoco>"
)
out = {}
for quality in ('full', 'fast', 'auto'):
    model = mujoco.MjModel.from_xml_string(SCENE)
    samples = int(model.vis.quality.offsamples)
    try:
        renderer = FrameRenderer(model, VideoSettings(width=64, height=48, quality=quality))
    except Exception as error:  # as open_renderer: no offscreen OpenGL context
        print(json.dumps({'skip': f'{type(error).__name__}: {error}'}))
        raise SystemExit
    frame = renderer.render(model.qpos0)
    out[quality] = [renderer.fast, software_rendered(), samples,
                    int(model.vis.quality.offsamples), list(frame.shape), int(np.ptp(frame))]
    renderer.close()
print(json.dumps(out))
"""


def test_a_fast_video_is_drawn_without_multisampling_and_a_full_one_with() -> None:
    # In a process of its own: MuJoCo picks its OpenGL backend once, from MUJOCO_GL.
    import json
    import os
    import subprocess
    import sys

    env = {**os.environ, "MUJOCO_GL": "egl"}
    done = subprocess.run(
        [sys.executable, "-c", DRAW_EACH_QUALITY], env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    drawn = json.loads(done.stdout.strip().splitlines()[-1])
    if "skip" in drawn:
        pytest.skip(f"no offscreen OpenGL renderer: {drawn['skip']}")
    for quality, (fast, software, samples, kept, shape, spread) in drawn.items():
        assert fast is (quality == "fast" or (quality == "auto" and software)), quality
        assert samples > 0  # MuJoCo's default multisampling, which a fast video gives up
        assert kept == (0 if fast else samples), quality
        assert shape == [48, 64, 3]
        assert spread > 0  # the box and the floor, not a blank frame
