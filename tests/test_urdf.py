"""URDF robots: forward kinematics of every link frame against PyBullet on
the Panda, the KUKA iiwa and the xArm6 shipped in ``pybullet_data``; the
robot's surface; what refuses a URDF robot (collision, planning) and what
takes one (datasets, the command line); bad files.

PyBullet computes and returns link states in single precision
(``getLinkState`` gives ``0.800000011920929`` for a link at x = 0.8): its
frames agree with the core's double-precision ones to about 6e-7, so the
comparison holds to 1e-6, the issue's target.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from stragen import datasets
from stragen.cli import main
from stragen.exceptions import FileFormatError, InvalidParameterError, NonFiniteError, ShapeError
from stragen.robots import UrdfRobot, load_robot

pybullet = pytest.importorskip("pybullet")
pybullet_data = pytest.importorskip("pybullet_data")

DATA = Path(pybullet_data.getDataPath())
ROBOTS = {
    "panda": (DATA / "franka_panda" / "panda.urdf", "panda_hand"),
    "iiwa": (DATA / "kuka_iiwa" / "model.urdf", None),
    "xarm6": (DATA / "xarm" / "xarm6_robot.urdf", None),
}
PYBULLET_TOL = 1e-6
N_CONFIGS = 300


@pytest.fixture(scope="module")
def client():
    cid = pybullet.connect(pybullet.DIRECT)
    yield cid
    pybullet.disconnect(cid)


def within_limits(robot, n, seed):
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    return lo + (hi - lo) * np.random.default_rng(seed).random((n, robot.dof))


def pybullet_frames(client, path, robot, q, joint_values=None):
    """Every link frame of ``robot`` (but the base) from PyBullet, in link order,
    with the chain's joints at ``q`` and others at ``joint_values``."""
    body = pybullet.loadURDF(str(path), useFixedBase=True, physicsClientId=client)
    info = [pybullet.getJointInfo(body, j, physicsClientId=client) for j in range(pybullet.getNumJoints(body, physicsClientId=client))]
    joint = {i[1].decode(): i[0] for i in info}
    link = {i[12].decode(): i[0] for i in info}
    out = np.zeros((q.shape[0], len(robot.link_names), 4, 4))
    out[:, 0] = np.eye(4)
    for n, row in enumerate(q):
        for name, value in [*zip(robot.joint_names, row), *(joint_values or {}).items()]:
            pybullet.resetJointState(body, joint[name], value, physicsClientId=client)
        for k, name in enumerate(robot.link_names[1:], start=1):
            state = pybullet.getLinkState(body, link[name], computeForwardKinematics=True, physicsClientId=client)
            # Entries 4 and 5: the URDF link frame (0 and 1 are the inertial frame).
            out[n, k, :3, :3] = np.reshape(pybullet.getMatrixFromQuaternion(state[5]), (3, 3))
            out[n, k, :3, 3] = state[4]
            out[n, k, 3, 3] = 1.0
    pybullet.removeBody(body, physicsClientId=client)
    return out


@pytest.mark.parametrize("name", list(ROBOTS))
def test_every_link_frame_equals_pybullets(client, name):
    path, tip = ROBOTS[name]
    robot = load_robot(path, tip=tip)
    q = within_limits(robot, N_CONFIGS, seed=1)
    ours = robot.frames(q)
    theirs = pybullet_frames(client, path, robot, q, robot.frozen)
    err = np.abs(ours - theirs).max()
    assert err < PYBULLET_TOL, f"{name}: largest difference {err:.3g}"
    # The tip's pose is the tip link's frame.
    tip_frame = robot.link_names.index(robot.tip)
    np.testing.assert_array_equal(robot.fk(q), ours[:, tip_frame])


def test_frozen_fingers_and_their_mimic_follow_the_users_value(client):
    path, _ = ROBOTS["panda"]
    robot = UrdfRobot(path, tip="panda_hand", frozen={"panda_finger_joint1": 0.03})
    assert robot.frozen == {"panda_finger_joint1": 0.03}
    q = within_limits(robot, 20, seed=2)
    # PyBullet ignores <mimic>: set the second finger to what it follows.
    fingers = {"panda_finger_joint1": 0.03, "panda_finger_joint2": 0.03}
    theirs = pybullet_frames(client, path, robot, q, fingers)
    ours = robot.frames(q)
    assert np.abs(ours - theirs).max() < PYBULLET_TOL
    # The fingers moved apart: 3 cm each along the hand's +y and -y.
    left, right = (robot.link_names.index(k) for k in ("panda_leftfinger", "panda_rightfinger"))
    gap = np.linalg.norm(ours[:, left, :3, 3] - ours[:, right, :3, 3], axis=1)
    np.testing.assert_allclose(gap, 0.06, atol=1e-12)


def test_the_robot_surface():
    path, tip = ROBOTS["panda"]
    panda = load_robot(path, tip=tip)
    assert isinstance(panda, UrdfRobot)
    assert (panda.dof, panda.axes, panda.unit, panda.base, panda.tip) == (7, "xyz", "m", "panda_link0", "panda_hand")
    assert panda.joint_names == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert panda.joint_types == ("revolute",) * 7
    assert panda.qlim.shape == (7, 2) and panda.qlim[3].tolist() == [-3.1416, 0.0]
    np.testing.assert_array_equal(panda.vmax, [2.175] * 4 + [2.61] * 3)
    np.testing.assert_array_equal(panda.effort, [87.0] * 4 + [12.0] * 3)
    assert panda.amax.tolist() == [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]  # the shipped limits file
    assert panda.with_limits(amax=5.0).amax.tolist() == [5.0] * 7
    assert panda.chain_links[-1] == "panda_hand" and panda.chain_links[0] == "panda_link0"
    assert set(panda.link_names) >= {"panda_leftfinger", "panda_rightfinger", "panda_grasptarget"}
    assert panda.frozen == {"panda_finger_joint1": 0.0}
    meshes = panda.meshes
    assert meshes["panda_link0"] == [DATA / "franka_panda" / "meshes" / "collision" / "link0.obj"]
    assert all(p.is_file() for ps in meshes.values() for p in ps)
    xarm = load_robot(ROBOTS["xarm6"][0])
    assert all(p.is_file() for ps in xarm.meshes.values() for p in ps)
    # One configuration in, one pose out; landmarks locate the tip.
    q = np.zeros(7)
    assert panda.fk(q).shape == (4, 4) and panda.frames(q).shape == (len(panda.link_names), 4, 4)
    np.testing.assert_array_equal(panda.locate(q)["effector"], panda.fk(q)[:3, 3])
    elbow = UrdfRobot(path, tip="panda_hand", landmarks={"elbow": "panda_link4", "pad": ("panda_hand", (0, 0, 0.1))})
    marks = elbow.locate(q)
    assert list(marks) == ["elbow", "pad", "effector"]
    np.testing.assert_allclose(marks["pad"], panda.fk(q)[:3, :3] @ [0, 0, 0.1] + panda.fk(q)[:3, 3], atol=1e-15)
    np.testing.assert_array_equal(marks["elbow"], panda.frames(q)[panda.link_names.index("panda_link4"), :3, 3])


TOY = """<robot name="toy">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit effort="1" velocity="2"/></joint>
  <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="0.3"/></joint>
  <joint name="follow" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1"/>
    <mimic joint="spin" multiplier="2" offset="0.5"/></joint>
</robot>
"""


def write(tmp_path, text, name="toy.urdf"):
    path = tmp_path / name
    path.write_text(text)
    return path


def rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def ry(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def tr(x, y, z):
    out = np.eye(4)
    out[:3, 3] = (x, y, z)
    return out


def test_continuous_prismatic_and_mimic_joints_by_hand(tmp_path):
    robot = load_robot(write(tmp_path, TOY))
    assert robot.joint_names == ("spin", "slide") and robot.urdf_joint_types == ("continuous", "prismatic")
    assert robot.joint_types == ("revolute", "prismatic")
    np.testing.assert_array_equal(robot.qlim, [[-np.pi, np.pi], [0.0, 0.5]])
    np.testing.assert_array_equal(robot.vmax, [2.0, 0.3])
    for spin, slide in [(0.3, 0.1), (-2.5, 0.45)]:
        want = tr(0, 0, 0.1) @ rz(spin) @ tr(0.2, 0, 0) @ ry(np.pi / 2) @ tr(slide, 0, 0) @ tr(0, 0, 0.3) @ ry(2 * spin + 0.5)
        np.testing.assert_allclose(robot.fk([spin, slide]), want, atol=1e-14)
    # A continuous joint is periodic in datasets.
    ds = datasets.uniform(robot, 50, seed=0)
    assert ds.periods == {"theta1": 2 * np.pi}


def test_datasets_and_the_command_line_take_a_urdf_robot(tmp_path):
    path, tip = ROBOTS["panda"]
    panda = load_robot(path, tip=tip)
    ds = datasets.uniform(panda, 200, seed=3)
    assert ds.columns[:3] == ["effector_x", "effector_y", "effector_z"] and ds.columns[3:] == [f"theta{i}" for i in range(1, 8)]
    q = ds.data[:, 3:]
    np.testing.assert_array_equal(ds.data[:, :3], panda.fk(q)[:, :3, 3])
    assert ds.meta["urdf"] == str(path) and ds.meta["tip"] == "panda_hand"
    out = tmp_path / "panda.npz"
    argv = ["dataset", "file", "--robot", str(path), "--tip", "panda_hand", "--n", "100", "--out", str(out), "--quiet"]
    assert main(argv) == 0
    assert out.is_file()


def test_what_a_urdf_robot_lacks_is_refused_clearly(capsys):
    # Planning and obstacles work with URDF robots (tests/test_motion_urdf.py).
    panda = load_robot(ROBOTS["panda"][0], tip="panda_hand")
    with pytest.raises(InvalidParameterError, match="torques need link masses"):
        datasets.uniform(panda, 10, torques=True)
    with pytest.raises(InvalidParameterError, match="URDF robot"):
        panda._standard_form()
    # Without --tip, the Panda's three leaves make the tip ambiguous.
    assert main(["dataset", "file", "--robot", str(ROBOTS["panda"][0]), "--out", "x.npz"]) == 2
    assert "panda_leftfinger" in capsys.readouterr().err


@pytest.mark.parametrize(
    "edit, error, match",
    [
        (lambda t: t.replace("</robot>", ""), FileFormatError, "not a valid URDF"),
        (lambda t: t.replace('lower="0" upper="0.5"', 'lower="0.5" upper="0"'), InvalidParameterError, 'joint "slide" limit'),
        (lambda t: t.replace('<mimic joint="spin"', '<mimic joint="spun"'), InvalidParameterError, 'joint "follow" mimic'),
        (lambda t: t.replace('xyz="0.2 0 0"', 'xyz="0.2 NaN 0"'), InvalidParameterError, 'joint "slide" origin xyz'),
        (lambda t: t.replace('type="continuous"', 'type="floating"'), InvalidParameterError, "floating"),
        (lambda t: t.replace('<child link="c"/>', '<child link="b"/>'), InvalidParameterError, "kinematic loop"),
    ],
)
def test_bad_files_name_the_file_and_the_element(tmp_path, edit, error, match):
    path = write(tmp_path, edit(TOY), "bad.urdf")
    with pytest.raises(error, match=match) as info:
        load_robot(path)
    assert "bad.urdf" in str(info.value)


def test_bad_choices_are_refused(tmp_path):
    path = write(tmp_path, TOY)
    with pytest.raises(FileNotFoundError):
        load_robot(tmp_path / "missing.urdf")
    with pytest.raises(InvalidParameterError, match='tip link = "nowhere"'):
        load_robot(path, tip="nowhere")
    with pytest.raises(InvalidParameterError, match='base link = "nowhere"'):
        load_robot(path, base="nowhere")
    with pytest.raises(InvalidParameterError, match="no path joins them"):
        load_robot(path, base="c", tip="a")
    with pytest.raises(InvalidParameterError, match="a variable of the chain"):
        load_robot(path, frozen={"spin": 0.0})
    with pytest.raises(InvalidParameterError, match="frozen"):
        load_robot(path, frozen={"spin": "x"})
    with pytest.raises(InvalidParameterError, match="apply to URDF files"):
        load_robot(write(tmp_path, '{"links": [{"a": 1, "alpha": 0, "d": 0}]}', "arm.json"), tip="x")
    robot = load_robot(path)
    with pytest.raises(ShapeError):
        robot.fk(np.zeros((3, 5)))
    with pytest.raises(NonFiniteError, match=r"^q holds a non-finite joint value \(nan\) at row 0, joint 1$"):
        robot.frames([np.nan, 0.0])
    with pytest.raises(NonFiniteError, match=r"\(-inf\) at row 2, joint 2$"):
        robot.fk([[0.0, 0.0], [0.0, 0.0], [0.0, -np.inf]])
    with pytest.raises(InvalidParameterError, match="not a link"):
        UrdfRobot(path, landmarks={"x": "nowhere"})
