"""Forward kinematics of stragen.robots: hand-worked values, an independent
composition of the elementary transforms, standard vs modified tables, and
bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stragen.exceptions import InvalidParameterError, NonFiniteError, ShapeError
from stragen.robots import DHRobot, Landmark, Link, Puma560, TwoLink

DEG = math.pi / 180


# --- an independent implementation: the four elementary transforms -------


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def trans_z(d):
    m = np.eye(4)
    m[2, 3] = d
    return m


def trans_x(a):
    m = np.eye(4)
    m[0, 3] = a
    return m


def reference_frames(robot, q):
    """Frames 0..dof for one configuration, one 4x4 product at a time."""
    t = robot.base.copy()
    out = [t]
    for link, qi in zip(robot.links, q):
        theta = link.theta_offset + (qi if link.joint == "revolute" else 0.0)
        d = link.d + (qi if link.joint == "prismatic" else 0.0)
        if robot.convention == "standard":
            a_i = rot_z(theta) @ trans_z(d) @ trans_x(link.a) @ rot_x(link.alpha)
        else:
            a_i = rot_x(link.alpha) @ trans_x(link.a) @ rot_z(theta) @ trans_z(d)
        t = t @ a_i
        out.append(t)
    return np.array(out)


def random_q(robot, n, seed):
    return np.random.default_rng(seed).uniform(-math.pi, math.pi, size=(n, robot.dof))


PRESETS = {
    "two-link": lambda: TwoLink(),
    "two-link-modified": lambda: TwoLink(convention="modified"),
    "puma-thesis": lambda: Puma560.thesis(),
    "puma-thesis-modified": lambda: Puma560.thesis(convention="modified"),
    "puma-corke": lambda: Puma560.corke(),
    "puma-corke-modified": lambda: Puma560.corke(convention="modified"),
}


def odd_robot():
    """A robot with a prismatic joint, offsets, a base and a tool."""
    base = trans_x(0.3) @ rot_z(0.4) @ trans_z(-0.2)
    tool = rot_x(0.3) @ trans_z(0.25) @ trans_x(0.1)
    rows = [
        Link(0.1, 0.5, 0.3, theta_offset=0.2),
        Link(0.4, -1.2, 0.1, joint="prismatic", theta_offset=0.7, qlim=(0.0, 0.5)),
        {"a": 0.2, "alpha": 1.0, "d": -0.1, "offset": -0.3},
        (0.05, 0.0, 0.2),
    ]
    return DHRobot(rows, base=base, tool=tool, name="odd", landmarks={"mid": (2, (0.1, -0.2, 0.3))})


# --- hand-worked values --------------------------------------------------


@pytest.mark.parametrize(
    "q_deg, xy",
    [
        ((0, 0), (3.5, 0.0)),
        ((90, 0), (0.0, 3.5)),
        ((0, 90), (2.0, 1.5)),
        ((90, 90), (-1.5, 2.0)),
        ((180, 0), (-3.5, 0.0)),
        ((0, 180), (0.5, 0.0)),
        ((-90, 180), (0.0, -0.5)),
    ],
)
def test_two_link_hand_worked(q_deg, xy):
    arm = TwoLink()
    pose = arm.fk(np.deg2rad(q_deg))
    assert pose.shape == (4, 4)
    np.testing.assert_allclose(pose[:3, 3], [*xy, 0.0], atol=1e-12)
    phi = sum(q_deg) * DEG
    expected_r = [[math.cos(phi), -math.sin(phi), 0], [math.sin(phi), math.cos(phi), 0], [0, 0, 1]]
    np.testing.assert_allclose(pose[:3, :3], expected_r, atol=1e-12)
    np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])


@pytest.mark.parametrize(
    "row, q_deg, printed",
    [
        (729, (90, 307.9), (1.1836, 2.9214)),
        (2736, (357, 314.6301), (2.9937, -1.2258)),
    ],
)
def test_thesis_table_2_rows(row, q_deg, printed):
    """Rows 729 and 2736 of thesis Table 2, to the printed 4 decimals."""
    xy = TwoLink().fk(np.deg2rad(q_deg))[:2, 3]
    assert np.round(xy, 4).tolist() == list(printed), (row, xy)


def test_two_link_joint_positions_match_link_lengths():
    arm = TwoLink(a1=2.0, a2=1.5)
    q = random_q(arm, 500, 1)
    marks = arm.locate(q)
    np.testing.assert_allclose(np.linalg.norm(marks["elbow"], axis=1), 2.0, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(marks["effector"] - marks["elbow"], axis=1), 1.5, rtol=1e-12)
    np.testing.assert_allclose(marks["elbow"][:, 2], 0.0, atol=1e-15)
    jp = arm.joint_positions(q)
    assert jp.shape == (500, 3, 3)
    np.testing.assert_array_equal(jp[:, 0], 0.0)
    np.testing.assert_allclose(jp[:, 1], marks["elbow"], atol=1e-14)
    np.testing.assert_allclose(jp[:, 2], marks["effector"], atol=1e-14)


def test_puma_thesis_geometry():
    """Shoulder at height d1, upper arm a2 = 2, forearm d4 = 1.5 to the wrist;
    with d6 = 0 the effector is the wrist."""
    robot = Puma560.thesis()
    q = random_q(robot, 400, 2)
    m = robot.locate(q)
    shoulder = np.array([0.0, 0.0, 2.0])
    np.testing.assert_allclose(np.linalg.norm(m["elbow"] - shoulder, axis=1), 2.0, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(m["wrist"] - m["elbow"], axis=1), 1.5, rtol=1e-12)
    np.testing.assert_allclose(m["effector"], m["wrist"], atol=1e-12)
    jp = robot.joint_positions(q)
    np.testing.assert_allclose(jp[:, 1], np.broadcast_to(shoulder, (400, 3)), atol=1e-15)
    np.testing.assert_array_equal(jp[:, 2], m["elbow"])
    np.testing.assert_array_equal(jp[:, 4], m["wrist"])
    # zero pose: arm stretched along x at the shoulder's height
    np.testing.assert_allclose(robot.fk(np.zeros(6))[:3, 3], [3.5, 0.0, 2.0], atol=1e-12)


# Reference poses of roboticstoolbox-python 1.5.0 (rtb.models.DH.Puma560().fkine(q)).
CORKE_REFERENCE = {
    "qz": ([0, 0, 0, 0, 0, 0], [[1.0, 0.0, 0.0, 0.4521], [0.0, 1.0, 0.0, -0.15005], [0.0, 0.0, 1.0, 1.10363]]),
    "qr": (
        [0.0, math.pi / 2, -math.pi / 2, 0.0, 0.0, 0.0],
        [[1.0, 0.0, 0.0, 0.0203], [0.0, 1.0, 0.0, -0.15005], [0.0, 0.0, 1.0, 1.53543]],
    ),
    "qn": (
        [0.0, math.pi / 4, -math.pi, 0.0, math.pi / 4, 0.0],
        [[0.0, 0.0, 1.0, 0.596303148574616], [0.0, 1.0, 0.0, -0.15005], [-1.0, 0.0, 0.0, 0.657475732341913]],
    ),
    "q1": (
        [0.1, -0.4, 0.7, 1.1, -0.9, 2.3],
        [
            [-0.960684058362694, 0.26422440190323, 0.085273709000281, 0.303035543513333],
            [-0.1274016992158, -0.692409249456344, 0.710167753635878, -0.120398416917342],
            [0.246687954802643, 0.671382824256164, 0.698849165592338, 0.922192515990787],
        ],
    ),
}


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("name", sorted(CORKE_REFERENCE))
def test_puma_corke_matches_robotics_toolbox(name, convention):
    q, pose = CORKE_REFERENCE[name]
    got = Puma560.corke(convention=convention).fk(q)
    np.testing.assert_allclose(got[:3], pose, atol=1e-12)


def test_puma_corke_parameters():
    robot = Puma560.corke()
    assert [link.a for link in robot.links] == [0, 0.4318, 0.0203, 0, 0, 0]
    assert [link.d for link in robot.links] == pytest.approx([0.67183, 0, 0.15005, 0.4318, 0, 0])
    assert [round(link.alpha / DEG) for link in robot.links] == [90, 0, -90, 90, -90, 0]
    np.testing.assert_allclose(
        robot.qlim / DEG, [[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266]]
    )
    assert robot.unit == "m"


# --- against the independent composition -----------------------------------


@pytest.mark.parametrize("make", [*PRESETS.values(), odd_robot], ids=[*PRESETS, "odd"])
def test_fk_matches_elementary_transforms(make):
    robot = make()
    q = random_q(robot, 40, 3)
    frames = robot.frames(q)
    fk = robot.fk(q)
    assert frames.shape == (40, robot.dof + 1, 4, 4)
    assert fk.shape == (40, 4, 4)
    for k in range(q.shape[0]):
        ref = reference_frames(robot, q[k])
        np.testing.assert_allclose(frames[k], ref, atol=1e-12)
        np.testing.assert_allclose(fk[k], ref[-1] @ robot.tool, atol=1e-12)
    np.testing.assert_array_equal(robot.joint_positions(q), frames[..., :3, 3])
    np.testing.assert_allclose(frames[:, 0], np.broadcast_to(robot.base, (40, 4, 4)))


def test_many_configurations_cross_blocks():
    """More configurations than one internal block: same as one at a time."""
    robot = Puma560.corke()
    q = random_q(robot, 20_000, 4)
    fk = robot.fk(q)
    for k in (0, 8191, 8192, 8193, 19_999):
        np.testing.assert_allclose(fk[k], robot.fk(q[k]), atol=0)
        np.testing.assert_allclose(fk[k], reference_frames(robot, q[k])[-1], atol=1e-12)


# --- standard vs modified tables -------------------------------------------


@pytest.mark.parametrize(
    "make",
    [TwoLink, Puma560.thesis, Puma560.corke, odd_robot],
    ids=["two-link", "puma-thesis", "puma-corke", "odd"],
)
def test_standard_and_modified_tables_agree(make):
    std = make()
    mod = std.to_modified()
    assert mod.convention == "modified"
    q = random_q(std, 300, 5)
    np.testing.assert_allclose(mod.fk(q), std.fk(q), atol=1e-12)
    a, b = std.locate(q), mod.locate(q)
    assert list(a) == list(b)
    for name in a:
        np.testing.assert_allclose(b[name], a[name], atol=1e-12)
    back = mod.to_standard()
    # the round trip keeps every frame but the last, whose Tx(a_n) Rx(alpha_n)
    # now sits in the tool
    np.testing.assert_allclose(back.frames(q)[:, :-1], std.frames(q)[:, :-1], atol=1e-12)
    np.testing.assert_allclose(back.fk(q), std.fk(q), atol=1e-12)
    np.testing.assert_array_equal(mod.qlim, std.qlim)


def test_modified_tables_of_the_presets():
    """The presets' modified tables: same landmarks as the standard ones, and
    the thesis table shifted by one row (a_{i-1}, alpha_{i-1})."""
    mod = Puma560.thesis(convention="modified")
    assert [link.a for link in mod.links] == [0, 0, 2, 0, 0, 0]
    assert [round(link.alpha / DEG) for link in mod.links] == [0, 90, 0, 90, -90, 90]
    assert [link.d for link in mod.links] == [2, 0, 0, 1.5, 0, 0]
    for make in (TwoLink, Puma560.thesis, Puma560.corke):
        std, mod = make(), make(convention="modified")
        q = random_q(std, 50, 6)
        np.testing.assert_allclose(mod.fk(q), std.fk(q), atol=1e-12)
        for name, pos in std.locate(q).items():
            np.testing.assert_allclose(mod.locate(q)[name], pos, atol=1e-12)
    modified_arm = TwoLink(convention="modified")
    q = random_q(modified_arm, 50, 7)
    np.testing.assert_allclose(modified_arm.to_standard().fk(q), TwoLink().fk(q), atol=1e-12)


def test_with_convention():
    robot = Puma560.thesis()
    assert robot.with_convention("standard") is robot
    assert robot.with_convention("modified").convention == "modified"
    with pytest.raises(InvalidParameterError, match="convention"):
        robot.with_convention("craig")


# --- shapes, limits, landmarks ----------------------------------------------


def test_one_dimensional_q_drops_the_leading_axis():
    robot = Puma560.thesis()
    q = np.full(6, 0.3)
    assert robot.fk(q).shape == (4, 4)
    assert robot.frames(q).shape == (7, 4, 4)
    assert robot.joint_positions(q).shape == (7, 3)
    assert robot.locate(q)["wrist"].shape == (3,)
    np.testing.assert_array_equal(robot.fk(q), robot.fk(q[None, :])[0])
    assert robot.fk(np.empty((0, 6))).shape == (0, 4, 4)
    assert robot.fk([[0.0] * 6] * 3).shape == (3, 4, 4)


def test_qlim_defaults_and_overrides():
    np.testing.assert_allclose(TwoLink().qlim, [[-math.pi, math.pi]] * 2)
    r = DHRobot([Link(1, 0, 0), Link(0, 0, 0, joint="prismatic"), Link(1, 0, 0, qlim=(-1, 2))])
    assert r.qlim[0].tolist() == [-math.pi, math.pi]
    assert r.qlim[1].tolist() == [-np.inf, np.inf]
    assert r.qlim[2].tolist() == [-1, 2]
    r2 = DHRobot([Link(1, 0, 0)] * 2, qlim=[[-1, 1], [0, 3]])
    assert r2.qlim.tolist() == [[-1, 1], [0, 3]]
    with pytest.raises(ValueError):
        r2.qlim[0, 0] = 5  # read-only


def test_prismatic_joint_moves_along_z():
    r = DHRobot([Link(0.0, 0.0, 0.5, joint="prismatic")])
    np.testing.assert_allclose(r.fk([[0.2], [1.0]])[:, :3, 3], [[0, 0, 0.7], [0, 0, 1.5]])


def test_landmarks():
    robot = odd_robot()
    assert list(robot.landmarks) == ["mid", "effector"]
    q = random_q(robot, 20, 8)
    mid = robot.locate(q, ["mid"])["mid"]
    frames = robot.frames(q)
    np.testing.assert_allclose(mid, (frames[:, 2] @ np.array([0.1, -0.2, 0.3, 1.0]))[:, :3], atol=1e-12)
    np.testing.assert_allclose(robot.locate(q)["effector"], robot.fk(q)[:, :3, 3], atol=1e-12)
    with pytest.raises(InvalidParameterError, match="unknown landmark"):
        robot.locate(q, ["elbow"])
    with pytest.raises(InvalidParameterError, match="frame"):
        DHRobot([Link(1, 0, 0)], landmarks={"far": (3, (0, 0, 0))})
    with pytest.raises(ShapeError):
        Landmark(1, (0.0, 1.0))


# --- bad input ---------------------------------------------------------------


@pytest.mark.parametrize(
    "q, error, match",
    [
        (np.zeros((5, 5)), ShapeError, r"q must have shape \(N, 6\)"),
        (np.zeros(7), ShapeError, "q must have shape"),
        (np.zeros((2, 3, 6)), ShapeError, "q must have shape"),
        (np.float64(0.0), ShapeError, "q must have shape"),
        (np.array([[0.0, np.nan, 0, 0, 0, 0]]), NonFiniteError, "non-finite.*row 0, joint 2"),
        (np.array([[0.0] * 5 + [np.inf]]), NonFiniteError, "non-finite"),
        ([["a"] * 6], InvalidParameterError, "numeric"),
    ],
)
def test_bad_q(q, error, match):
    robot = Puma560.thesis()
    for method in (robot.fk, robot.frames, robot.joint_positions, robot.locate):
        with pytest.raises(error, match=match):
            method(q)
    assert issubclass(error, ValueError)


def test_fk_and_frames_name_the_first_non_finite_row_and_joint():
    # fk and frames leave the finiteness check to the core (one pass over q,
    # not two); the error is the one the numpy check gives.
    robot = Puma560.corke()
    q = np.zeros((5000, 6))
    q[3001, 3] = np.inf
    q[4000, 0] = np.nan
    want = r"^q holds a non-finite joint value \(inf\) at row 3001, joint 4$"
    for method in (robot.fk, robot.frames):
        for arr in (q, np.asfortranarray(q), q[::-1][::-1]):
            with pytest.raises(NonFiniteError, match=want):
                method(arr)
    with pytest.raises(NonFiniteError, match=r"\(nan\) at row 0, joint 6$"):
        robot.fk([0.0] * 5 + [np.nan])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"convention": "craig"}, "convention"),
        ({"base": np.eye(3)}, "base"),
        ({"tool": np.full((4, 4), np.nan)}, "tool"),
        ({"tool": 2 * np.eye(4)}, "tool"),
        ({"qlim": [[0, 1]]}, "qlim"),
        ({"qlim": [[1, 0], [0, 1]]}, "qlim"),
        ({"axes": "xz"}, "axes"),
    ],
)
def test_bad_robot_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        DHRobot([(1.0, 0.0, 0.0), (1.0, 0.0, 0.0)], **kwargs)


@pytest.mark.parametrize(
    "row, match",
    [
        ((1.0, 0.0), "sequence"),
        ((1.0, "x", 0.0), "alpha"),
        ((1.0, 0.0, np.nan), "link d = nan"),
        ({"a": 1, "alpha": 0, "d": 0, "twist": 1}, "unknown link field"),
        ({"a": 1, "alpha": 0}, "missing"),
        ("abc", "link row"),
        (3.0, "link row"),
        (Link, "link row"),
    ],
)
def test_bad_link_rows(row, match):
    with pytest.raises(InvalidParameterError, match=match):
        DHRobot([row])


def test_bad_link_fields():
    with pytest.raises(InvalidParameterError, match="joint"):
        Link(1, 0, 0, joint="spherical")
    with pytest.raises(InvalidParameterError, match="low < high"):
        Link(1, 0, 0, qlim=(1.0, -1.0))
    with pytest.raises(InvalidParameterError, match="invalid parameter link a = True"):
        Link(True, 0, 0)
    with pytest.raises(InvalidParameterError, match="at least one"):
        DHRobot([])
    with pytest.raises(InvalidParameterError, match="a1 = -1.0: a finite number > 0"):
        TwoLink(a1=-1.0)
    with pytest.raises(InvalidParameterError, match="convention"):
        TwoLink(convention="craig")
    with pytest.raises(InvalidParameterError, match="convention"):
        Puma560.thesis(convention="dh")


# --- property: any table, both conventions ------------------------------------

finite = st.floats(-2.0, 2.0, allow_nan=False)
link_rows = st.lists(
    st.tuples(finite, st.floats(-math.pi, math.pi), finite, finite, st.sampled_from(["revolute", "prismatic"])),
    min_size=1,
    max_size=7,
)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(rows=link_rows, convention=st.sampled_from(["standard", "modified"]), seed=st.integers(0, 2**32 - 1))
def test_any_table_matches_the_reference_and_its_conversion(rows, convention, seed):
    robot = DHRobot([Link(a, al, d, off, joint) for a, al, d, off, joint in rows], convention=convention)
    q = np.random.default_rng(seed).uniform(-3, 3, size=(7, robot.dof))
    frames = robot.frames(q)
    for k in range(len(q)):
        np.testing.assert_allclose(frames[k], reference_frames(robot, q[k]), atol=1e-9)
    other = robot.with_convention("modified" if convention == "standard" else "standard")
    np.testing.assert_allclose(other.fk(q), robot.fk(q), atol=1e-9)
    np.testing.assert_allclose(other.locate(q)["effector"], robot.locate(q)["effector"], atol=1e-9)
