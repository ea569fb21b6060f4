import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pytest

from footfall.errors import InertiaError
from footfall.robot import ROBOTS, RobotModel, inertia_problems, load_description, repair_inertias
from footfall.robot.inertia import MIN_MASS, MJ_EPS
from footfall.sim.mujoco_world import build_mujoco_model

COMPILER = (
    '<mujoco><compiler fusestatic="false" inertiafromgeom="false" balanceinertia="false"/></mujoco>'
)
LINK = (
    '<link name="{name}"><inertial><origin xyz="0.01 0 0.02" rpy="0.1 0.2 0.3"/>'
    '<mass value="{mass}"/><inertia ixx="{t[0]}" iyy="{t[1]}" izz="{t[2]}" ixy="{t[3]}" '
    'ixz="{t[4]}" iyz="{t[5]}"/></inertial></link>'
)
JOINT = (
    '<joint name="{child}_joint" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
    '<origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>'
    '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>'
)
GOOD = (0.01, 0.02, 0.025, 0.0, 0.0, 0.0)


def robot_urdf(kind: str, mass: float, tensor: tuple[float, ...], fixed_mass: float = 0.0) -> str:
    """Base (free) → arm (joint ``kind``, the link under test) → tip (fixed)."""
    links = (
        LINK.format(name="base", mass=2.0, t=(0.1, 0.1, 0.1, 0, 0, 0))
        + LINK.format(name="arm", mass=mass, t=tensor)
        + LINK.format(name="tip", mass=fixed_mass, t=GOOD if fixed_mass else (0,) * 6)
    )
    joints = JOINT.format(child="arm", parent="base", kind=kind) + JOINT.format(
        child="tip", parent="arm", kind="fixed"
    )
    return f'<robot name="r">{links}{joints}</robot>'


def mujoco_accepts(urdf: str) -> bool:
    text = urdf.replace('<robot name="r">', '<robot name="r">' + COMPILER, 1)
    try:
        spec = mujoco.MjSpec.from_string(text)
        spec.worldbody.first_body().add_freejoint()
        spec.compile()
    except ValueError:
        return False
    return True


CASES = {
    "valid": ("revolute", 1.0, GOOD, 0.0),
    "triangle broken": ("revolute", 1.0, (0.01, 0.01, 0.03, 0, 0, 0), 0.0),
    "triangle on the edge": ("revolute", 1.0, (0.01, 0.01, 0.02, 0, 0, 0), 0.0),
    "rotated, triangle broken": ("revolute", 1.0, (0.02, 0.01, 0.01, 0.009, 0, 0), 0.0),
    "negative moment": ("revolute", 1.0, (-0.01, 0.02, 0.02, 0, 0, 0), 0.0),
    "moment below mjEPS": ("revolute", 1.0, (1e-15, 0.02, 0.02, 0, 0, 0), 0.0),
    "not positive definite": ("fixed", 1.0, (0.01, 0.01, 0.01, 0.02, 0, 0), 0.0),
    "moving, no mass": ("revolute", 0.0, GOOD, 0.0),
    "moving, no tensor": ("revolute", 1.0, (0,) * 6, 0.0),
    "moving, no mass, a massive fixed child": ("revolute", 0.0, (0,) * 6, 0.5),
    "fixed, no mass": ("fixed", 0.0, (0,) * 6, 0.0),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_check_refuses_what_mujoco_refuses_and_the_repair_mends_it(case: str) -> None:
    urdf = robot_urdf(*CASES[case])
    root = ET.fromstring(urdf)
    problems = inertia_problems(root)
    assert (not problems) == mujoco_accepts(urdf)
    assert all(problem.startswith("arm: ") for problem in problems)  # names the link
    repairs = repair_inertias(root)
    assert [repair.link for repair in repairs] == (["arm"] if problems else [])
    repaired = ET.tostring(root, encoding="unicode")
    assert not inertia_problems(ET.fromstring(repaired))
    assert mujoco_accepts(repaired)


def test_the_triangle_repair_is_the_smallest_and_keeps_axes_and_trace() -> None:
    root = ET.fromstring(robot_urdf(*CASES["rotated, triangle broken"]))
    (repair,) = repair_inertias(root)
    before, after = np.array(repair.moments_before), np.array(repair.moments_after)
    change = after - before  # along the normal of the plane A + B = C: the shortest way
    np.testing.assert_allclose(change / change[0], [1.0, 1.0, -1.0], rtol=1e-9)
    assert after[0] + after[1] - after[2] == pytest.approx(0.0, abs=1e-6 * after.sum())
    assert after[0] + after[1] >= after[2]
    assert repair.mass_after == repair.mass_before == 1.0
    tensor = root.find("link[@name='arm']/inertial/inertia")
    assert tensor is not None
    matrix = np.array(
        [
            [float(tensor.get(a, "nan")) for a in row]
            for row in (("ixx", "ixy", "ixz"), ("ixy", "iyy", "iyz"), ("ixz", "iyz", "izz"))
        ]
    )
    original = np.array([[0.02, 0.009, 0], [0.009, 0.01, 0], [0, 0, 0.01]])
    moments, axes = np.linalg.eigh(matrix)
    _, original_axes = np.linalg.eigh(original)
    np.testing.assert_allclose(np.abs(axes.T @ original_axes), np.eye(3), atol=1e-9)
    assert moments.min() > MJ_EPS


def test_a_massless_moving_link_gets_the_floor_mass() -> None:
    root = ET.fromstring(robot_urdf(*CASES["moving, no mass"]))
    (repair,) = repair_inertias(root)
    assert repair.mass_after == MIN_MASS
    assert "moving link" in str(repair)


def test_a_robot_with_a_bad_inertia_names_it_and_the_option(tmp_path: Path) -> None:
    (tmp_path / "r.urdf").write_text(
        robot_urdf(*CASES["triangle broken"]).replace(
            "</robot>",
            '<link name="l_sole"/><link name="r_sole"/>'
            + JOINT.format(child="l_sole", parent="base", kind="fixed")
            + JOINT.format(child="r_sole", parent="base", kind="fixed")
            + "</robot>",
        )
    )
    path = tmp_path / "r.toml"
    path.write_text(
        'urdf = "r.urdf"\ntorso_frame = "base"\n[left_foot]\nparent_frame = "l_sole"\n'
        '[right_foot]\nparent_frame = "r_sole"\n[sole]\nfront = 0.1\nback = 0.1\n'
        "half_width = 0.05\n"
    )
    description = load_description(path)
    with pytest.raises(
        InertiaError,
        match=r"(?s)arm: principal moments break A \+ B ≥ C.*"
        "repair_inertias = true",
    ):
        RobotModel(description)
    repaired = replace(description, repair_inertias=True)
    robot = RobotModel(repaired)
    assert [repair.link for repair in robot.inertia_repairs] == ["arm"]
    assert build_mujoco_model(repaired).body_mass.sum() == pytest.approx(robot.total_mass)


def test_romeo_needs_the_repair_of_its_right_arm() -> None:
    with pytest.raises(InertiaError, match="RShoulderYawLink") as error:
        RobotModel(replace(ROBOTS["romeo"], repair_inertias=False))
    assert "RElbowYawLink" in str(error.value)
    repairs = RobotModel(ROBOTS["romeo"]).inertia_repairs
    assert [repair.link for repair in repairs] == ["RShoulderYawLink", "RElbowYawLink"]
