from pathlib import Path

import pytest

from footfall.errors import RobotDescriptionError, UnknownRobotError
from footfall.robot import (
    G1,
    ROBOTS,
    TALOS,
    FootDescription,
    RobotDescription,
    RobotModel,
    SoleRectangle,
    get_robot,
    load_description,
    robot_summaries,
    robots_directory,
)

# The built-in robots as they were written in Python before they became description files.
TALOS_AS_DATACLASS = RobotDescription(
    name="talos",
    urdf="talos_data/robots/talos_reduced.urdf",
    left_foot=FootDescription("left_sole_link"),
    right_foot=FootDescription("right_sole_link"),
    sole=SoleRectangle(front=0.10, back=0.11, half_width=0.069),
    torso_frame="torso_2_link",
    srdf="talos_data/srdf/talos.srdf",
    posture_name="half_sitting",
    upper_body_posture_weight=1.0,
    sole_margin=0.03,
)
G1_AS_DATACLASS = RobotDescription(
    name="g1",
    urdf="g1_description/urdf/g1_29dof_rev_1_0.urdf",
    left_foot=FootDescription("left_ankle_roll_link", (0.035, 0.0, -0.035)),
    right_foot=FootDescription("right_ankle_roll_link", (0.035, 0.0, -0.035)),
    sole=SoleRectangle(front=0.085, back=0.085, half_width=0.0275),
    torso_frame="torso_link",
    sole_margin=0.005,
    posture={
        **{f"{side}_hip_pitch_joint": -0.3 for side in ("left", "right")},
        **{f"{side}_knee_joint": 0.6 for side in ("left", "right")},
        **{f"{side}_ankle_pitch_joint": -0.3 for side in ("left", "right")},
        "left_shoulder_roll_joint": 0.2,
        "right_shoulder_roll_joint": -0.2,
        **{f"{side}_elbow_joint": 1.0 for side in ("left", "right")},
    },
    armature={  # Unitree's motors, reflected through their gears [kg m²]
        **{
            f"{side}_{joint}_joint": inertia
            for side in ("left", "right")
            for joint, inertia in (
                ("hip_pitch", 0.010178),
                ("hip_roll", 0.025102),
                ("hip_yaw", 0.010178),
                ("knee", 0.025102),
                ("ankle_pitch", 0.0072194),
                ("ankle_roll", 0.0072194),
                *((f"shoulder_{axis}", 0.0036097) for axis in ("pitch", "roll", "yaw")),
                ("elbow", 0.0036097),
                ("wrist_roll", 0.0036097),
                ("wrist_pitch", 0.00425),
                ("wrist_yaw", 0.00425),
            )
        },
        "waist_yaw_joint": 0.010178,
        "waist_roll_joint": 0.0072194,
        "waist_pitch_joint": 0.0072194,
    },
)

MINIMAL = """
urdf = "{urdf}"
torso_frame = "torso_2_link"
[left_foot]
parent_frame = "left_sole_link"
[right_foot]
parent_frame = "right_sole_link"
[sole]
front = 0.1
back = 0.1
half_width = 0.05
"""


def test_built_in_description_files_hold_the_dataclass_values() -> None:
    assert TALOS == TALOS_AS_DATACLASS
    assert G1 == G1_AS_DATACLASS
    assert TALOS.max_step_adjustment == G1.max_step_adjustment == 0.2
    assert {"talos", "g1", "romeo"} <= set(ROBOTS)
    assert all(name == description.name for name, description in ROBOTS.items())


def test_summaries_list_every_built_in_robot() -> None:
    summaries = {summary.name: summary for summary in robot_summaries()}
    assert set(summaries) == set(ROBOTS)
    assert summaries["talos"].mass == pytest.approx(90.272192, rel=1e-6)
    assert summaries["talos"].sole_length == pytest.approx(0.21)
    assert summaries["romeo"].repaired_links == 2
    assert "talos_reduced.urdf" in str(summaries["talos"])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("urdf_path = 'x.urdf'\n", r"unknown key 'urdf_path' \(did you mean 'urdf'\?\)"),
        (
            "[controller]\nsole_margn = 0.01\n",
            r"'controller.sole_margn' \(did you mean 'sole_margin'",
        ),
        ("[posture]\nknee = 'bent'\n", r"'posture.knee' must be a number"),
        ("[armature]\nknee = -0.01\n", r"'armature.knee' must be a finite inertia >= 0"),
        ("[armature]\nknee = nan\n", r"'armature.knee' must be a finite inertia >= 0"),
        ("repair_inertias = 1\n", r"'repair_inertias' must be true or false"),
        ("[controller]\nsole_margin = 0.06\n", r"sole margin must lie in"),
    ],
)
def test_bad_keys_are_refused_by_name(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "robot.toml"
    minimal = MINIMAL.format(urdf="talos_data/robots/talos_reduced.urdf")
    path.write_text(minimal + text if text.startswith("[") else text + minimal)  # top-level first
    with pytest.raises(RobotDescriptionError, match=message):
        load_description(path)


def test_missing_keys_are_named(tmp_path: Path) -> None:
    path = tmp_path / "robot.toml"
    path.write_text(MINIMAL.format(urdf="x.urdf").replace('torso_frame = "torso_2_link"', ""))
    with pytest.raises(RobotDescriptionError, match=f"{path}: missing key 'torso_frame'"):
        load_description(path)
    path.write_text(MINIMAL.format(urdf="x.urdf").replace("back = 0.1", ""))
    with pytest.raises(RobotDescriptionError, match=r"missing key 'sole\.back'"):
        load_description(path)


def test_a_user_description_beside_its_urdf_builds_the_model(tmp_path: Path) -> None:
    urdf = robots_directory() / TALOS.urdf
    (tmp_path / "my_robot.urdf").write_text(urdf.read_text())
    path = tmp_path / "my_robot.toml"
    path.write_text(MINIMAL.format(urdf="my_robot.urdf") + "[controller]\nsole_margin = 0.02\n")
    description = get_robot(str(path))
    assert description.name == "my_robot"
    assert description.urdf == str(tmp_path / "my_robot.urdf")
    assert description.sole_margin == 0.02
    assert get_robot(path) == description
    assert RobotModel(description).total_mass == pytest.approx(90.272192, rel=1e-6)


def test_get_robot_refuses_what_is_neither_a_name_nor_a_file(tmp_path: Path) -> None:
    with pytest.raises(UnknownRobotError, match="footfall knows g1, romeo, talos"):
        get_robot("atlas")
    with pytest.raises(RobotDescriptionError, match="cannot read"):
        get_robot(str(tmp_path / "missing.toml"))


def test_a_description_carries_its_own_whole_body_gains_below_the_scenarios(
    tmp_path: Path,
) -> None:
    from footfall.scenarios.whole_body_walk import WholeBodyWalkScenario
    from footfall.wbc import WbcGains

    package = Path(__file__).resolve().parents[1] / "footfall"
    talos = (package / "robot/data/talos.toml").read_text()  # its URDF: example-robot-data's
    path = tmp_path / "heavy_swing.toml"
    path.write_text(talos + "\n[wbc]\nswing_weight = 5e3\ntorso_weight = 20\n")
    description = get_robot(str(path))
    gains = WbcGains.for_robot(description)
    assert (gains.swing_weight, gains.torso_weight) == (5e3, 20.0)
    assert gains.stance_weight == WbcGains().stance_weight  # the rest as by default
    walk = tmp_path / "walk.toml"
    walk.write_text(
        (package / "scenarios/data/walk.toml").read_text()
        + f"\n[robots.{description.name}.wbc]\ntorso_weight = 30\n"
    )
    scenario = WholeBodyWalkScenario.from_file(walk, str(path))
    assert scenario.settings.wbc_gains.swing_weight == 5e3  # the robot's
    assert scenario.settings.wbc_gains.torso_weight == 30.0  # the scenario's, over it
    path.write_text(talos + "\n[wbc]\nswing_wieght = 5e3\n")
    with pytest.raises(RobotDescriptionError, match="did you mean 'swing_weight'"):
        WbcGains.for_robot(get_robot(str(path)))
