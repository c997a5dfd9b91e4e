"""Joint limits files (``stragen.robots.joint_limits``): the shipped files of
the ``pybullet_data`` arms, a user's file overriding them, the default for
joints no file covers, and every malformed file refused by name."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from stragen.cli import main
from stragen.exceptions import FileFormatError, InvalidParameterError
from stragen.robots import load_robot
from stragen.robots.joint_limits import DEFAULT_AMAX, SHIPPED

pybullet_data = pytest.importorskip("pybullet_data")

DATA = Path(pybullet_data.getDataPath())
PANDA = DATA / "franka_panda" / "panda.urdf"
IIWA = DATA / "kuka_iiwa" / "model.urdf"
XARM6 = DATA / "xarm" / "xarm6_robot.urdf"
FRANKA_AMAX = [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]


def test_the_shipped_files_give_the_makers_figures():
    panda = load_robot(PANDA, tip="panda_hand")
    assert panda.limits_file == SHIPPED / "panda.toml"
    assert panda.amax.tolist() == FRANKA_AMAX
    assert panda.vmax.tolist() == [2.175] * 4 + [2.61] * 3  # equal to the URDF's
    iiwa = load_robot(IIWA)
    assert iiwa.limits_file == SHIPPED / "lbr_iiwa.toml"
    # KUKA's datasheet speeds replace the URDF's placeholder 10 rad/s.
    np.testing.assert_allclose(np.degrees(iiwa.vmax), [85, 85, 100, 75, 130, 135, 135])
    assert iiwa.amax.tolist() == [DEFAULT_AMAX] * 7  # KUKA publishes none


def test_a_robot_without_a_file_keeps_its_urdf_velocities_and_the_default_acceleration():
    xarm = load_robot(XARM6)
    assert xarm.limits_file is None
    assert xarm.vmax.tolist() == [3.14] * 6 and xarm.amax.tolist() == [1.0] * 6
    assert not xarm.amax.flags.writeable


def test_a_users_file_overrides_the_shipped_one_joint_by_joint(tmp_path):
    file = tmp_path / "panda.toml"
    file.write_text(
        'robot = "panda"\n'
        "[joint_limits.panda_joint2]\nmax_velocity = 1.0\nmax_acceleration = 3.0\n"
        "[joint_limits.panda_finger_joint1]\nmax_velocity = 0.1\n"  # frozen here: checked, then dropped
    )
    panda = load_robot(PANDA, tip="panda_hand", limits=file)
    assert panda.limits_file == file
    assert panda.vmax.tolist() == [2.175, 1.0, 2.175, 2.175, 2.61, 2.61, 2.61]
    assert panda.amax.tolist() == [1.0, 3.0, 1.0, 1.0, 1.0, 1.0, 1.0]  # not the shipped file's


def test_the_limits_time_a_motion(tmp_path):
    """The planner times with the robot's limits: halving every acceleration
    limit must not leave the timed accelerations above the new limits."""
    panda = load_robot(PANDA, tip="panda_hand")
    slow = tmp_path / "slow.toml"
    slow.write_text("".join(f"[joint_limits.{j}]\nmax_acceleration = {a / 2}\n" for j, a in zip(panda.joint_names, FRANKA_AMAX)))
    from stragen.timing import time_parameterize

    q = np.linspace(panda.qlim[:, 0] * 0.3, panda.qlim[:, 1] * 0.3, 5)
    for robot in (panda, load_robot(PANDA, tip="panda_hand", limits=slow)):
        timed = time_parameterize(q, robot.vmax, robot.amax)
        assert np.max(np.abs(timed.qdd) / robot.amax) <= 1 + 1e-6
        assert np.max(np.abs(timed.qdd) / robot.amax) > 0.9  # the limit is what binds
    assert time_parameterize(q, panda.vmax, np.array(FRANKA_AMAX) / 2).duration > time_parameterize(
        q, panda.vmax, FRANKA_AMAX
    ).duration


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("robot = 'panda'\nlimits = 1\n", r"unknown keys \['limits'\]"),
        ("robot = 'kuka'\n", "limits file for robot 'kuka', not 'panda'"),
        ("robot = 3\n", "robot must be a string"),
        ("[joint_limits.joint9]\nmax_velocity = 1.0\n", r"joint_limits\.joint9 is not a joint of 'panda'"),
        ("[joint_limits.panda_joint1]\nmax_jerk = 1.0\n", r"joint_limits\.panda_joint1 has unknown keys \['max_jerk'\]"),
        ("[joint_limits.panda_joint1]\nmax_acceleration = -1.0\n", r"panda_joint1\.max_acceleration must be positive"),
        ("[joint_limits.panda_joint1]\nmax_acceleration = 0\n", r"panda_joint1\.max_acceleration must be positive"),
        ("[joint_limits.panda_joint1]\nmax_velocity = nan\n", r"panda_joint1\.max_velocity must be positive and finite"),
        ("[joint_limits.panda_joint1]\nmax_velocity = inf\n", r"panda_joint1\.max_velocity must be positive and finite"),
        ("[joint_limits.panda_joint1]\nmax_velocity = true\n", r"panda_joint1\.max_velocity must be a number"),
        ("[joint_limits.panda_joint1]\nmax_velocity = '2'\n", r"panda_joint1\.max_velocity must be a number"),
        ("joint_limits = 3\n", "joint_limits must be a table"),
        ("[joint_limits]\npanda_joint1 = 3\n", r"joint_limits\.panda_joint1 must be a table"),
    ],
)
def test_a_bad_limits_file_is_refused_naming_the_file_and_the_entry(tmp_path, text, match):
    file = tmp_path / "limits.toml"
    file.write_text(text)
    with pytest.raises(InvalidParameterError, match=match) as info:
        load_robot(PANDA, tip="panda_hand", limits=file)
    assert str(file) in str(info.value)


def test_a_corrupt_or_missing_file_is_refused(tmp_path):
    file = tmp_path / "limits.toml"
    file.write_text("[joint_limits.panda_joint1\n")
    with pytest.raises(FileFormatError, match="corrupt limits file"):
        load_robot(PANDA, tip="panda_hand", limits=file)
    file.write_bytes(b"\xff\xfe")
    with pytest.raises(FileFormatError, match="corrupt limits file"):
        load_robot(PANDA, tip="panda_hand", limits=file)
    with pytest.raises(FileNotFoundError):
        load_robot(PANDA, tip="panda_hand", limits=tmp_path / "none.toml")


def test_a_dh_table_takes_no_limits_file(tmp_path):
    table = tmp_path / "arm.toml"
    table.write_text("[[links]]\na = 1.0\nalpha = 0.0\nd = 0.0\n")
    with pytest.raises(InvalidParameterError, match=r"\['limits'\] apply to URDF files"):
        load_robot(table, limits=tmp_path / "x.toml")


def test_every_shipped_file_reads_and_names_its_robot():
    import tomllib

    from stragen.robots.joint_limits import read_limits

    for file in sorted(SHIPPED.glob("*.toml")):
        raw = tomllib.loads(file.read_text())
        assert raw["robot"] == file.stem and raw["source"]
        joints = list(raw["joint_limits"])
        limits = read_limits(file, file.stem, joints)
        assert all(math.isfinite(v) and v > 0 for v in [*limits.max_velocity.values(), *limits.max_acceleration.values()])


def test_simulate_takes_a_limits_file(tmp_path, capsys):
    pytest.importorskip("pybullet")
    from stragen import export
    from stragen.timing import time_parameterize

    panda = load_robot(PANDA, tip="panda_hand")
    q = np.linspace(np.zeros(7) + [0, 0, 0, -1.5, 0, 1.5, 0], np.array([0.3, 0.2, 0, -1.3, 0, 1.6, 0.2]), 4)
    traj = time_parameterize(q, panda.vmax, panda.amax * 0.5, joint_names=panda.joint_names)
    path = tmp_path / "t.json"
    export.save_json(traj, path)
    slow = tmp_path / "slow.toml"
    slow.write_text("".join(f"[joint_limits.{j}]\nmax_acceleration = 0.01\n" for j in panda.joint_names))
    report = tmp_path / "r.json"
    assert main(["simulate", "--robot", str(PANDA), "--tip", "panda_hand", "--trajectory", str(path), "--report", str(report), "--quiet"]) == 0
    import json

    assert json.loads(report.read_text())["limits_held"] is True
    # Acceleration limits far below the trajectory's: the run is reported as not holding them.
    code = main(
        ["simulate", "--robot", str(PANDA), "--tip", "panda_hand", "--trajectory", str(path), "--limits", str(slow), "--report", str(report), "--quiet"]
    )
    assert json.loads(report.read_text())["limits_held"] is False
    assert code in (0, 1)


def test_datasets_record_the_limits_the_robot_has():
    from stragen import datasets

    panda = load_robot(PANDA, tip="panda_hand")
    table = datasets.uniform(panda, 10, seed=0).meta["table"]
    assert [row["amax"] for row in table] == FRANKA_AMAX
    assert [row["vmax"] for row in table] == panda.vmax.tolist()
    iiwa = datasets.uniform(load_robot(IIWA), 10, seed=0).meta["table"]
    np.testing.assert_allclose(np.degrees([row["vmax"] for row in iiwa]), [85, 85, 100, 75, 130, 135, 135])
