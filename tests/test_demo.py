"""The end-to-end demo (stragen demo): the Panda plans around a box on a
table with 1 cm padding and executes the motions in PyBullet; a small
version for CI time (a smaller map, two queries)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pybullet")
pytest.importorskip("toppra")

from stragen import demo  # noqa: E402
from stragen.cli import main  # noqa: E402
from stragen.exceptions import InvalidParameterError  # noqa: E402


def test_the_demo_plans_times_and_executes_without_contact(tmp_path):
    lines: list[str] = []
    path = demo.run(tmp_path / "out", queries=2, samples=4000, iterations=15_000, nodes=400, log=lines.append)
    text = path.read_text()
    assert "Planned 2 of 2 queries; penetrating contacts in execution: 0;" in text
    assert "limits held in 2 of 2 runs" in text
    assert (tmp_path / "out" / "run.gif").stat().st_size > 0
    rows = [line for line in text.splitlines() if line.startswith("| 0 ") or line.startswith("| 1 ")]
    assert len(rows) == 2 and all("| yes |" in row for row in rows)
    tracking = [float(row.split("|")[7]) for row in rows]
    assert max(tracking) <= 0.01


def test_the_query_poses_lie_above_the_table_on_either_side_of_the_box():
    robot = demo.panda()
    assert robot.amax.tolist() == [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]  # Franka's, from the shipped file
    rng = np.random.default_rng(0)
    q = robot.qlim[:, 0] + rng.random((4000, robot.dof)) * np.diff(robot.qlim).ravel()
    right, left = demo._sides(robot, q)
    assert len(right) and len(left)
    for side, sign in ((right, -1), (left, 1)):
        tip = robot.fk(side)[:, :3, 3]
        assert np.all(sign * tip[:, 1] > demo.SIDE)
        assert np.all((tip[:, 2] > demo.ABOVE_Z[0]) & (tip[:, 0] > demo.ABOVE_X[0]))


def test_bad_demo_arguments(tmp_path, capsys):
    with pytest.raises(InvalidParameterError, match="queries"):
        demo.run(tmp_path, queries=0)
    assert main(["demo", "--out", str(tmp_path / "no" / "such" / "dir")]) == 2
    assert "stragen: error:" in capsys.readouterr().err
