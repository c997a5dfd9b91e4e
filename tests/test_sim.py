"""Executing trajectories in PyBullet (stragen.sim, stragen simulate): free
runs track closely and touch nothing, obstacles and self-collisions in the
way are reported, every scene shape is built where it is, the animation
has its frames, the command line runs end to end, and bad input is refused."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

pybullet = pytest.importorskip("pybullet")
pybullet_data = pytest.importorskip("pybullet_data")
pytest.importorskip("toppra")

from stragen import export, sim  # noqa: E402
from stragen.cli import main  # noqa: E402
from stragen.exceptions import FileFormatError, InvalidParameterError, NonFiniteError, ParameterTypeError, ShapeError  # noqa: E402
from stragen.obstacles import Box, Sphere  # noqa: E402
from stragen.robots import TwoLink, load_robot  # noqa: E402
from stragen.timing import from_samples, time_parameterize  # noqa: E402

PANDA = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
FRANKA_AMAX = [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]  # rad/s^2, Franka's datasheet
READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
FLOOR = {"type": "plane", "normal": [0, 0, 1], "offset": 0.0}
FINGERS = ("panda_leftfinger", "panda_rightfinger")


@pytest.fixture(scope="module")
def panda():
    # Fingers a little open: closed, the two finger meshes overlap by 2 mm.
    return load_robot(PANDA, tip="panda_hand", frozen={"panda_finger_joint1": 0.02}).with_limits(amax=FRANKA_AMAX)


def timed(robot, goal, start=READY, scale=0.5):
    """A rest-to-rest trajectory at ``scale`` of the robot's limits."""
    q = np.linspace(start, goal, 4)
    return time_parameterize(q, robot.vmax * scale, robot.amax * scale, joint_names=robot.joint_names)


@pytest.fixture(scope="module")
def swing(panda):
    return timed(panda, READY + np.array([0.6, 0.3, -0.4, 0.5, 0.5, -0.4, 0.6]), scale=0.25)


def test_a_free_run_tracks_closely_and_touches_nothing(panda, swing):
    report = sim.execute(panda, swing, [FLOOR])
    assert 1.0 < swing.duration < 2.0
    assert report.steps == math.ceil(swing.duration * 240 - 1e-9)
    assert report.penetrating == 0 and report.contacts == () and report.collision_free
    assert 0 < report.max_tracking_error < 1e-3
    assert report.max_tracking_error == max(report.tracking_error)
    assert max(report.final_error) < 1e-3
    assert report.limits_held is True
    checked = {(c.source, c.quantity): c for c in report.limits}
    assert set(checked) == {(s, q) for s in ("reference", "measured") for q in ("position", "velocity", "acceleration")}
    assert all(c.held for c in checked.values())
    assert 0.2 < max(checked[("measured", "velocity")].worst) <= 1.0 + sim.RATE_TOLERANCE  # timed at 0.25
    assert max(report.effort) < 1
    assert ("panda_hand", "panda_link7") in report.disabled_pairs  # each pair sorted
    text = report.summary()
    assert "contacts: none" in text and "limits held" in text
    json.dumps(report.to_dict(), allow_nan=False)


def test_the_same_run_gives_the_same_report(panda, swing):
    a = sim.execute(panda, swing, [FLOOR])
    b = sim.execute(panda, swing, [FLOOR])
    assert a.to_dict() == b.to_dict()


def test_hold_simulates_past_the_end_with_the_goal_held(panda):
    short = timed(panda, READY + 0.1)
    run_steps = math.ceil(short.duration * 240 - 1e-9)
    report = sim.execute(panda, short, hold=0.2)
    assert report.steps == run_steps + 48 and report.simulated == pytest.approx(report.steps / 240)
    assert max(report.final_error) < 1e-4 and report.contacts == ()


def test_a_box_in_the_way_is_reported(panda):
    # The arm turns about its first joint; a box stands where the hand is half-way.
    sweep = timed(panda, READY + [1.2, 0, 0, 0, 0, 0, 0])
    mid = panda.fk(sweep.sample(sweep.duration / 2)[0])[:3, 3]
    box = Box(mid - 0.04, mid + 0.04)
    clear = sim.execute(panda, sweep, [FLOOR, Box(mid + [0, 0, 0.3] - 0.04, mid + [0, 0, 0.3] + 0.04)])
    assert clear.contacts == () and clear.max_tracking_error < 1e-3
    report = sim.execute(panda, sweep, [FLOOR, box])
    hits = [c for c in report.contacts if c.other == "scene[1]"]
    assert report.penetrating > 0 and not report.collision_free
    assert any(c.penetrating for c in hits) and all(c.other_link == "box" for c in hits)
    first = min(c.time for c in hits)
    assert 0 < first < sweep.duration / 2
    assert report.max_depth == max(c.depth for c in report.contacts)
    assert report.max_tracking_error > 0.01  # the box stops the arm
    assert "scene[1]" in report.summary()


def test_a_self_collision_is_reported_unless_the_pair_is_disabled(panda):
    # Straightening joint 6 folds the wrist (link 7) onto link 5.
    folded = READY.copy()
    folded[5] = 0.0
    trajectory = timed(panda, folded)
    report = sim.execute(panda, trajectory)
    pairs = report.contact_pairs()
    assert ("panda_link5", "panda_link7") in pairs or ("panda_link7", "panda_link5") in pairs
    assert report.penetrating > 0 and all(c.other == "robot" for c in report.contacts)
    pair = ("panda_link5", "panda_link7")
    allowed = sim.execute(panda, trajectory, disabled_pairs=[*sim.adjacent_pairs(panda), pair])
    assert not any(set(c.pair) == set(pair) for c in allowed.contacts)
    assert tuple(sorted(pair)) in allowed.disabled_pairs


def test_the_default_pairs_are_the_links_joined_by_a_joint(panda):
    pairs = {frozenset(p) for p in sim.adjacent_pairs(panda)}
    chain = [f"panda_link{k}" for k in range(8)]
    assert {frozenset(p) for p in zip(chain, chain[1:])} <= pairs
    assert frozenset(("panda_link7", "panda_hand")) in pairs  # through panda_link8, which has no geometry
    assert frozenset(("panda_hand", "panda_leftfinger")) in pairs
    assert frozenset(FINGERS) not in pairs
    assert len(pairs) == 10


def test_closed_fingers_touch_from_the_start(panda):
    closed = load_robot(PANDA, tip="panda_hand")
    still = time_parameterize([READY, READY], 1.0, 1.0, joint_names=closed.joint_names)
    # The robot's own list disables the fingers ("Always": frozen closed they overlap).
    assert sim.execute(closed, still).contacts == ()
    report = sim.execute(closed, still, disabled_pairs=sim.adjacent_pairs(closed))
    assert report.steps == 0
    assert {c.pair for c in report.contacts} == {FINGERS}
    assert "already at the start state" in report.summary()


def _pybullet_frames(world, robot, q):
    world.reset(q)
    out = {}
    for link in robot.link_names:
        j = world.links[link]
        if j == -1:
            pos, orn = pybullet.getBasePositionAndOrientation(world.body, physicsClientId=world.client)
            # The base's pose is its inertial frame's; the URDF frame is what fk gives.
            inertial = pybullet.getDynamicsInfo(world.body, -1, physicsClientId=world.client)[3:5]
            pos, orn = pybullet.multiplyTransforms(pos, orn, *pybullet.invertTransform(*inertial))
        else:
            state = pybullet.getLinkState(world.body, j, computeForwardKinematics=True, physicsClientId=world.client)
            pos, orn = state[4], state[5]
        out[link] = np.array(pos), np.reshape(pybullet.getMatrixFromQuaternion(orn), (3, 3))
    return out


@pytest.mark.parametrize("base", [None, "panda_link2"])
def test_the_model_in_pybullet_is_the_robots(panda, base):
    # Frozen fingers and the mimic finger where the robot has them; a base
    # that is not the root placed at the origin.
    robot = load_robot(PANDA, base=base, tip="panda_hand", frozen={"panda_finger_joint1": 0.03})
    q = np.random.default_rng(0).uniform(robot.qlim[:, 0], robot.qlim[:, 1], (5, robot.dof))
    with sim._World(pybullet, robot, (), sim.GRAVITY, 1 / 240) as world:
        for row in q:
            ours = robot.frames(row)
            theirs = _pybullet_frames(world, robot, row)
            for k, link in enumerate(robot.link_names):
                np.testing.assert_allclose(theirs[link][0], ours[k, :3, 3], atol=2e-6, err_msg=link)
                np.testing.assert_allclose(theirs[link][1], ours[k, :3, :3], atol=2e-6, err_msg=link)
    assert robot.frozen == {"panda_finger_joint1": 0.03}


# ------------------------------------------------------------ every shape


def _start_contacts(robot, shapes, folder=None):
    """Contacts of the start state only (a trajectory that stays in place)."""
    still = time_parameterize([READY, READY], 1.0, 1.0, joint_names=robot.joint_names)
    report = sim.execute(robot, still, shapes, scene_dir=folder)
    return {c.other for c in report.contacts}


def test_every_shape_type_is_built_where_it_is(panda, tmp_path):
    hand = panda.fk(READY)[:3, 3]
    (tmp_path / "cube.obj").write_text(
        "\n".join(f"v {x} {y} {z}" for x in (-1, 1) for y in (-1, 1) for z in (-1, 1))
        + "\nf 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n"
    )
    at = hand.tolist()
    away = (hand + [0.0, 0.6, 0.0]).tolist()
    # A long thin bar beside the hand along x; turned 90 degrees about z it crosses it.
    bar = {"type": "box", "lo": [at[0] - 0.3, at[1] + 0.15, at[2] - 0.02], "hi": [at[0] + 0.3, at[1] + 0.19, at[2] + 0.02]}
    touching = [
        {"type": "sphere", "center": at, "radius": 0.04},
        Box(hand - 0.03, hand + 0.03),
        {"type": "cylinder", "center": at, "radius": 0.03, "length": 0.1, "rpy": [0.0, 1.5708, 0.0]},
        {"type": "plane", "normal": [0, 0, 2], "offset": at[2] * 2},  # normalised: z <= hand height
        {"type": "mesh", "file": "cube.obj", "xyz": at, "scale": [0.03, 0.03, 0.03]},
        {**bar, "lo": [at[0] - 0.02, at[1] - 0.3, at[2] - 0.02], "hi": [at[0] + 0.02, at[1] + 0.3, at[2] + 0.02]},
    ]
    clear = [
        {"type": "sphere", "center": away, "radius": 0.04},
        Box(hand + [0.0, 0.6, 0.0] - 0.03, hand + [0.0, 0.6, 0.0] + 0.03),
        {"type": "cylinder", "center": away, "radius": 0.03, "length": 0.1},
        {"type": "plane", "normal": [0, 0, 1], "offset": -0.05},
        {"type": "mesh", "file": "cube.obj", "xyz": away, "scale": [0.03, 0.03, 0.03]},
        bar,
    ]
    assert _start_contacts(panda, {"shapes": touching}, tmp_path) == {f"scene[{k}]" for k in range(len(touching))}
    assert _start_contacts(panda, clear, tmp_path) == set()
    # The bar turned a quarter about its centre crosses the hand.
    turned = {**bar, "rpy": [0.0, 0.0, math.pi / 2]}
    centre = (np.array(bar["lo"]) + np.array(bar["hi"])) / 2
    assert centre[1] - hand[1] == pytest.approx(0.17)
    shifted = {**turned, "lo": (np.array(bar["lo"]) - [0, 0.17, 0]).tolist(), "hi": (np.array(bar["hi"]) - [0, 0.17, 0]).tolist()}
    assert _start_contacts(panda, [shifted]) == {"scene[0]"}


def test_scene_shapes_validates_every_field(tmp_path):
    shapes, padding = sim.scene_shapes({"padding": 0.01, "shapes": [Sphere((0, 0, 1), 0.5), {"type": "plane", "normal": [0, 0, 3], "offset": 3}]})
    assert padding == 0.01
    assert shapes[0] == {"type": "sphere", "center": (0.0, 0.0, 1.0), "radius": 0.5}
    assert shapes[1]["normal"] == (0.0, 0.0, 1.0) and shapes[1]["offset"] == 3.0  # a distance along the unit normal
    box = sim.scene_shapes([{"type": "box", "lo": [0, 0, 0], "hi": [1, 1, 1]}])[0][0]
    assert box["rpy"] == (0.0, 0.0, 0.0)
    bad = [
        ({"type": "torus", "center": [0, 0, 0]}, InvalidParameterError, "scene shape 0: obstacle type must be one of"),
        ({"type": "sphere", "center": [0, 0, 0], "radius": -0.1}, InvalidParameterError, "radius"),
        ({"type": "sphere", "center": [0, float("nan"), 0], "radius": 0.1}, NonFiniteError, "center"),
        ({"type": "sphere", "center": [0, 0], "radius": 0.1}, ShapeError, "center"),
        ({"type": "cylinder", "center": [0, 0, 0], "radius": 0.1}, InvalidParameterError, "'length'"),
        ({"type": "cylinder", "center": [0, 0, 0], "radius": 0.1, "length": 0.0}, InvalidParameterError, "length"),
        ({"type": "box", "lo": [0, 0, 1], "hi": [1, 1, 0]}, InvalidParameterError, "axis z"),
        ({"type": "box", "lo": [0, 0, 0], "hi": [1, 1, 1], "colour": "red"}, InvalidParameterError, "'colour'"),
        ({"type": "plane", "normal": [0, 0, 0], "offset": 0}, InvalidParameterError, "non-zero"),
        ({"type": "mesh", "file": "part.dae"}, InvalidParameterError, "dae"),
        ({"type": "mesh", "file": "cube.obj", "scale": [1, 0, 1]}, InvalidParameterError, "scale"),
        ({"type": "mesh", "file": "missing.obj"}, InvalidParameterError, "missing.obj"),
        ({"type": "disc", "center": [0, 0], "radius": 1}, InvalidParameterError, "planar"),
        ("box", InvalidParameterError, "must be a mapping"),
    ]
    (tmp_path / "cube.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
    (tmp_path / "part.dae").write_text("<COLLADA/>")
    for shape, error, match in bad:
        with pytest.raises(error, match=match):
            sim.scene_shapes([shape], base=tmp_path)
    with pytest.raises(InvalidParameterError, match="shapes"):
        sim.scene_shapes({"obstacles": []})
    with pytest.raises(InvalidParameterError, match="padding"):
        sim.scene_shapes({"shapes": [], "padding": -1})


# ------------------------------------------------------------ animation


def test_the_animation_has_a_frame_every_k_steps(panda, swing, tmp_path):
    from PIL import Image

    out = tmp_path / "run.gif"
    report = sim.execute(panda, swing, [FLOOR], gif=out, fps=4, camera={"width": 96, "height": 64})
    every = round(240 / 4)
    expected = len(set(range(0, report.steps + 1, every)) | {report.steps})
    assert report.frames == expected and report.animation == str(out)
    with Image.open(out) as im:
        assert im.n_frames == expected and im.size == (96, 64)
        first = np.asarray(im.convert("RGB"))
        im.seek(expected - 1)
        last = np.asarray(im.convert("RGB"))
    assert first.std() > 10 and np.abs(first.astype(int) - last).sum() > 0  # a picture, and the arm moved
    assert [p.name for p in tmp_path.iterdir()] == ["run.gif"]  # no temporary left


def test_an_mp4_when_imageio_ffmpeg_is_installed(panda, tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "run.mp4"
    short = timed(panda, READY + 0.1)
    report = sim.execute(panda, short, gif=out, fps=5, camera=sim.Camera(width=65, height=49, yaw=0))
    assert report.frames >= 2 and out.stat().st_size > 0


def test_a_bad_animation_request_fails_before_running(panda, swing, tmp_path):
    with pytest.raises(InvalidParameterError, match=".gif or .mp4"):
        sim.execute(panda, swing, gif=tmp_path / "run.png")
    with pytest.raises(FileNotFoundError):
        sim.execute(panda, swing, gif=tmp_path / "missing" / "run.gif")
    with pytest.raises(InvalidParameterError, match="camera width"):
        sim.execute(panda, swing, gif=tmp_path / "run.gif", camera={"width": 4})
    with pytest.raises(InvalidParameterError, match="unknown camera fields"):
        sim.execute(panda, swing, gif=tmp_path / "run.gif", camera={"zoom": 2})
    assert not list(tmp_path.iterdir())


# ------------------------------------------------------------ bad input


def test_bad_input_is_refused_with_a_clear_error(panda, swing):
    renamed = from_samples(swing.t, swing.q, swing.qd, swing.qdd, [f"j{k}" for k in range(7)])
    with pytest.raises(InvalidParameterError, match="lacks \\['panda_joint1'"):
        sim.execute(panda, renamed)
    with pytest.raises(ShapeError, match="6 joints"):
        sim.execute(panda, from_samples(swing.t, swing.q[:, :6], swing.qd[:, :6], swing.qdd[:, :6]))
    with pytest.raises(NonFiniteError):
        from_samples(swing.t, np.where(swing.q == swing.q[3, 2], np.nan, swing.q), swing.qd, swing.qdd)
    with pytest.raises(ParameterTypeError, match="time it first"):
        from stragen.motion import Motion

        sim.execute(panda, Motion(swing.q, np.zeros(0, np.int64), 0.0, 0.0, 0, 0, 0))
    with pytest.raises(ParameterTypeError, match="TimedTrajectory"):
        sim.execute(panda, swing.q)
    with pytest.raises(InvalidParameterError, match="UrdfRobot"):
        sim.execute(TwoLink(), swing)
    with pytest.raises(InvalidParameterError, match="type must be one of"):
        sim.execute(panda, swing, [{"type": "cone"}])
    with pytest.raises(InvalidParameterError, match="radius"):
        sim.execute(panda, swing, [{"type": "sphere", "center": [1, 1, 1], "radius": -1}])
    with pytest.raises(InvalidParameterError, match="'panda_link9' is not a link"):
        sim.execute(panda, swing, disabled_pairs=[("panda_link0", "panda_link9")])
    with pytest.raises(InvalidParameterError, match="two link names"):
        sim.execute(panda, swing, disabled_pairs=[("panda_link0",)])
    with pytest.raises(InvalidParameterError, match="rate"):
        sim.execute(panda, swing, rate=0)
    with pytest.raises(InvalidParameterError, match="position_gain"):
        sim.execute(panda, swing, position_gain=2.0)
    with pytest.raises(ShapeError, match="forces"):
        sim.execute(panda, swing, forces=[1.0, 2.0])


def test_default_joint_names_are_taken_in_the_robots_order(panda, swing):
    plain = from_samples(swing.t, swing.q, swing.qd, swing.qdd)  # joint1 ... joint7
    shuffled = from_samples(swing.t, swing.q[:, ::-1], swing.qd[:, ::-1], swing.qdd[:, ::-1], panda.joint_names[::-1])
    a, b = sim.execute(panda, plain), sim.execute(panda, shuffled)
    assert a.max_tracking_error < 1e-3 and a.to_dict() == b.to_dict()


def test_missing_velocity_limits_are_said_not_checked(swing, tmp_path):
    """A URDF joint without a velocity limit, and a limits file that gives
    none: the robot has no vmax, so the run's velocities are not checked."""
    text = PANDA.read_text().replace('velocity="2.1750"', 'velocity="0"', 1)  # panda_joint1: 0 is none
    (tmp_path / "meshes").symlink_to(PANDA.parent / "meshes")
    urdf = tmp_path / "panda.urdf"
    urdf.write_text(text)
    (tmp_path / "none.toml").write_text("")
    robot = load_robot(urdf, tip="panda_hand", frozen={"panda_finger_joint1": 0.02}, limits=tmp_path / "none.toml")
    assert robot.vmax is None and robot.amax is not None
    plain = from_samples(swing.t, swing.q, swing.qd, swing.qdd, robot.joint_names)  # a file records none
    report = sim.execute(robot.with_limits(amax=FRANKA_AMAX), plain)
    unchecked = [c for c in report.limits if c.held is None]
    assert {c.quantity for c in unchecked} == {"velocity"} and report.limits_held is None
    assert "velocity not checked" in report.summary()
    # The limits the trajectory was timed with are used when the robot has none.
    assert sim.execute(robot.with_limits(amax=FRANKA_AMAX), swing).limits_held is True


def test_without_pybullet_the_error_says_what_to_install(panda, swing, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pybullet", None)
    with pytest.raises(ImportError, match=r"stragen\[sim\]"):
        sim.execute(panda, swing)


# ------------------------------------------------------------ command line


def test_simulate_end_to_end(panda, swing, tmp_path, capsys):
    for suffix, save in ((".json", export.save_json), (".csv", export.save_csv)):
        trajectory = tmp_path / f"traj{suffix}"
        save(swing, trajectory)
        scene = tmp_path / "scene.json"
        scene.write_text(json.dumps({"padding": 0.0, "shapes": [FLOOR]}))
        out, report = tmp_path / "run.gif", tmp_path / "report.json"
        argv = [
            "simulate", "--robot", str(PANDA), "--tip", "panda_hand", "--trajectory", str(trajectory),
            "--obstacles", str(scene), "--out", str(out), "--report", str(report), "--fps", "3",
            "--amax", ",".join(map(str, np.asarray(FRANKA_AMAX) * 0.6)), "--disable", ",".join(FINGERS),
        ]  # fmt: skip
        assert main(argv) == 0
        printed = capsys.readouterr().out
        data = json.loads(report.read_text())
        assert data["penetrating"] == 0 and data["max_tracking_error"] < 1e-3 and data["frames"] >= 3
        assert ["panda_leftfinger", "panda_rightfinger"] in data["disabled_pairs"]
        assert ["panda_hand", "panda_link7"] in data["disabled_pairs"]
        assert data["limits_held"] is True, printed
        assert "contacts: none" in printed and str(report) in printed and out.exists()


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda a, tmp: a.__setitem__(a.index("--robot") + 1, "two-link"), "URDF file"),
        (lambda a, tmp: a.__setitem__(a.index("--trajectory") + 1, str(tmp / "traj.txt")), ".json or .csv"),
        (lambda a, tmp: a.__setitem__(a.index("--trajectory") + 1, str(tmp / "nan.json")), "not a finite number"),
        (lambda a, tmp: a.__setitem__(a.index("--trajectory") + 1, str(tmp / "names.json")), "lacks"),
        (lambda a, tmp: a.__setitem__(a.index("--obstacles") + 1, str(tmp / "cone.json")), "type must be one of"),
        (lambda a, tmp: a.__setitem__(a.index("--obstacles") + 1, str(tmp / "negative.json")), "radius"),
        (lambda a, tmp: a.extend(["--out", str(tmp / "run.png")]), ".gif or .mp4"),
        (lambda a, tmp: a.extend(["--disable", "panda_link0"]), "two link names"),
    ],
)
def test_simulate_user_errors_exit_2_with_one_line(panda, swing, tmp_path, capsys, edit, match):
    export.save_json(swing, tmp_path / "traj.json")
    doc = export.to_joint_trajectory(swing)
    doc["points"][3]["positions"][2] = "NaN"
    (tmp_path / "nan.json").write_text(json.dumps(doc).replace('"NaN"', "NaN"))
    doc = export.to_joint_trajectory(swing)
    doc["joint_names"][0] = "shoulder"
    (tmp_path / "names.json").write_text(json.dumps(doc))
    (tmp_path / "scene.json").write_text(json.dumps([FLOOR]))
    (tmp_path / "cone.json").write_text(json.dumps([{"type": "cone"}]))
    (tmp_path / "negative.json").write_text(json.dumps([{"type": "sphere", "center": [1, 1, 1], "radius": -0.5}]))
    argv = ["simulate", "--robot", str(PANDA), "--tip", "panda_hand", "--trajectory", str(tmp_path / "traj.json"),
            "--obstacles", str(tmp_path / "scene.json"), "--quiet"]  # fmt: skip
    edit(argv, tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("stragen: error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert match in err


def test_trajectory_csv_files_read_back_and_bad_ones_are_refused(swing, tmp_path):
    path = tmp_path / "traj.csv"
    export.save_csv(swing, path)
    back = export.load(path)
    same = export.load_json(_json(swing, tmp_path))
    assert back.joint_names == swing.joint_names
    np.testing.assert_array_equal(back.t, same.t)
    np.testing.assert_array_equal(back.q, swing.q)
    np.testing.assert_array_equal(back.qdd, swing.qdd)
    lines = path.read_text().splitlines()
    cases = {
        "header": ["time,q_a", *lines[1:]],
        "groups": [lines[0].replace("qd_panda_joint1", "qd_other"), *lines[1:]],
        "short row": [lines[0], lines[1], lines[2].rsplit(",", 1)[0]],
        "nan": [lines[0], lines[1], lines[2].replace(lines[2].split(",")[3], "nan")],
        "word": [lines[0], lines[1], lines[2].replace(lines[2].split(",")[3], "x")],
        "time": [lines[0], lines[1].replace("0.000000000", "-1")],
        "late start": [lines[0], lines[2]],
        "decreasing": [lines[0], lines[1], lines[3], lines[2]],
        "empty": [lines[0]],
    }
    for name, rows in cases.items():
        bad = tmp_path / f"{name}.csv"
        bad.write_text("\n".join(rows) + "\n")
        with pytest.raises(FileFormatError):
            export.load_csv(bad)
    with pytest.raises(InvalidParameterError, match=".json or .csv"):
        export.load(tmp_path / "traj.txt")


def _json(trajectory, folder):
    path = folder / "traj.json"
    export.save_json(trajectory, path)
    return path
