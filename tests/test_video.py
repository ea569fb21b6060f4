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
