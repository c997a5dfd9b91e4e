"""The one assembly pipeline every dataset generator uses.

A generator draws joint configurations (two_link, puma560 and uniform each
their own way) and hands them to :func:`assemble`, which runs the same steps
for all: **check** the shared options (:func:`check`: robot, angle unit,
torques, masses, obstacles), **filter** (configurations in collision, then
the generator's own filter such as PUMA's minimum distance), **lay out** the
columns (:func:`layout`: landmarks, joints, torques; with their units) and
**fill** them (forward kinematics, joint values, gravity torques). The
:class:`~stragen.datasets.Dataset` it returns records the generator, seed,
parameters, robot and extras in ``meta``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from stragen import checks
from stragen.datasets.table import Dataset
from stragen.exceptions import InvalidParameterError
from stragen.obstacles import Obstacle, Scene, as_obstacles, check_robot, collides
from stragen.robots import DHRobot, UrdfRobot

__all__ = ["Options", "check", "layout", "assemble"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Options:
    """The validated options every generator shares."""

    robot: Any  # a DHRobot, or a UrdfRobot (then without torques or obstacles)
    degrees: bool
    torques: bool
    masses: list[float] | None
    obstacles: tuple[Obstacle, ...]
    #: The scene's padding (a Scene brings its own; plain obstacles have 0).
    padding: float = 0.0


def check(robot: Any, degrees: Any, torques: Any, masses: Any, obstacles: Any) -> Options:
    """Step 1: the shared options, validated (see the generators' docstrings).

    A :class:`~stragen.robots.UrdfRobot` makes joint-space datasets
    (landmarks and joints) without torques (it has no masses yet); with
    obstacles, a configuration collides as in
    :meth:`~stragen.robots.UrdfRobot.collides` (the scene or itself).
    """
    degrees = checks.boolean("degrees", degrees)
    padding = obstacles.padding if isinstance(obstacles, Scene) else 0.0
    if isinstance(robot, UrdfRobot):
        if checks.boolean("torques", torques) or masses is not None:
            raise InvalidParameterError(
                f"torques need link masses, which URDF robots do not have yet; {robot.name!r} is a URDF robot"
            )
        return Options(robot, degrees, False, None, as_obstacles(obstacles, robot), padding)
    robot = check_robot(robot)
    torques, masses_list, shapes = _check_extras(robot, torques, masses, obstacles)
    return Options(robot, degrees, torques, masses_list, shapes, padding)


def assemble(
    opts: Options,
    blocks: Iterable[FloatArray],
    capacity: int,
    *,
    source_degrees: bool,
    generator: str,
    seed: int,
    parameters: dict[str, Any],
    select: Callable[[FloatArray], npt.NDArray[np.int64]] | None = None,
    extra_meta: dict[str, Any] | None = None,
) -> Dataset:
    """Steps 2-4: filter, lay out and fill blocks of configurations.

    Parameters
    ----------
    opts : Options
        From :func:`check`.
    blocks : iterable of (n, dof) arrays
        The configurations in generation order, in degrees when
        ``source_degrees`` (revolute and prismatic columns alike, as the
        thesis's generators draw them) else radians.
    capacity : int
        At most how many rows the blocks hold in all (the output is
        allocated once; rows left out are trimmed).
    source_degrees : bool
        The unit of ``blocks``. With ``opts.degrees`` the angle columns then
        hold the generated degrees exactly (no round trip through radians).
    generator, seed, parameters
        Recorded in ``meta``.
    select : callable, optional
        The generator's own filter, after the collision filter: takes a
        block (radians) and returns the indices of the rows to keep. A
        filter over the whole set (PUMA's minimum distance) needs a single
        block.
    extra_meta : dict, optional
        More ``meta`` keys of the generator's own (last).
    """
    robot = opts.robot
    columns, groups, units = layout(robot, opts.degrees)
    width = len(columns)
    if opts.torques:
        _add_torque_layout(robot, columns, groups, units)
    revolute = np.array([j == "revolute" for j in robot.joint_types])
    data = np.empty((capacity, len(columns)))
    rows = 0  # rows written so far
    removed = 0  # configurations in collision
    for source in blocks:
        q = np.deg2rad(source) if source_degrees else source
        if opts.obstacles:
            free = ~collides(robot, q, opts.obstacles, padding=opts.padding)
            removed += int(free.size - np.count_nonzero(free))
            q, source = q[free], source[free]
        if select is not None:
            keep = select(q)
            q, source = q[keep], source[keep]
        # Written through views that end here: none outlives the loop, so
        # numpy can shrink `data` in place below.
        block = slice(rows, rows + q.shape[0])
        _fill(robot, q, data[block, :width], opts.degrees)
        if opts.torques:
            data[block, width:] = robot.gravity_torques(q, opts.masses)
        if opts.degrees and source_degrees:
            data[block, groups["angles"]] = source[:, revolute]  # the generated degrees, exactly
        rows += q.shape[0]
    if rows < capacity:
        # Shrunk in place (no second array of the full size); numpy refuses
        # when something else holds the array, and it is copied then.
        try:
            data.resize((rows, data.shape[1]))
        except ValueError:
            data = data[:rows].copy()
    meta = {
        "generator": generator,
        "seed": seed,
        "degrees": opts.degrees,
        "parameters": parameters,
        "rows": rows,
        **_robot_meta(robot),
        **_extras_meta(robot, opts.torques, opts.masses, opts.obstacles, removed, opts.padding),
        **(extra_meta or {}),
    }
    return Dataset(data, columns, groups, units, meta, _periods(robot, columns, groups, opts.degrees))


def _periods(robot: Any, columns: list[str], groups: dict[str, list[int]], degrees: bool) -> dict[str, float]:
    """The angle columns of full-circle revolute joints (limits spanning
    ``2 pi`` within 1e-9) with their period; a limited joint is linear,
    whatever its range."""
    period = 360.0 if degrees else 2 * np.pi
    revolute = [k for k, j in enumerate(robot.joint_types) if j == "revolute"]
    out: dict[str, float] = {}
    for k, c in zip(revolute, groups.get("angles", []), strict=False):
        lo, hi = (float(v) for v in robot.qlim[k])
        if abs((hi - lo) - 2 * np.pi) <= 1e-9:
            out[columns[c]] = period
    return out


def layout(robot: DHRobot | UrdfRobot, degrees: bool) -> tuple[list[str], dict[str, list[int]], dict[str, str]]:
    """Columns, groups and units of a robot's dataset: landmarks, then joints."""
    columns: list[str] = []
    groups: dict[str, list[int]] = {}
    units: dict[str, str] = {}
    for name in robot.landmarks:
        groups[name] = list(range(len(columns), len(columns) + len(robot.axes)))
        columns += [f"{name}_{a}" for a in robot.axes]
        units[name] = robot.unit
    for i, joint in enumerate(robot.joint_types):
        key = "angles" if joint == "revolute" else "displacements"
        groups.setdefault(key, []).append(len(columns))
        columns.append(f"theta{i + 1}" if joint == "revolute" else f"d{i + 1}")
    if "angles" in groups:
        units["angles"] = "deg" if degrees else "rad"
    if "displacements" in groups:
        units["displacements"] = robot.unit
    return columns, groups, units


def _fill(robot: DHRobot | UrdfRobot, q: FloatArray, out: FloatArray, degrees: bool) -> None:
    """Write the landmark positions and joint variables of ``q`` (radians)
    into ``out`` (``(n, D)``, laid out by :func:`layout`)."""
    axes = [" xyz".index(a) - 1 for a in robot.axes]
    width = len(axes)
    positions = robot.locate(q, list(robot.landmarks)) if q.shape[0] else {}
    for k, name in enumerate(positions):
        out[:, k * width : (k + 1) * width] = positions[name][:, axes]
    joints = out[:, len(robot.landmarks) * width :]
    joints[:] = q
    if degrees:
        revolute = np.array([j == "revolute" for j in robot.joint_types])
        joints[:, revolute] = np.rad2deg(q[:, revolute])


def _robot_meta(robot: DHRobot | UrdfRobot) -> dict[str, Any]:
    if isinstance(robot, UrdfRobot):
        return {
            "robot": robot.name,
            "urdf": str(robot.path),
            "base": robot.base,
            "tip": robot.tip,
            "frozen": robot.frozen,
            "unit": robot.unit,
            "table": robot.table(),
        }
    return {
        "robot": robot.name,
        "convention": robot.convention,
        "unit": robot.unit,
        "table": robot.table(),
    }


def _check_extras(
    robot: DHRobot, torques: Any, masses: Any, obstacles: Any
) -> tuple[bool, list[float] | None, tuple[Obstacle, ...]]:
    """Validated ``torques`` flag, masses (as a list, or None) and obstacles."""
    torques = checks.boolean("torques", torques)
    masses_list: list[float] | None = None
    if masses is not None:
        if not torques:
            raise InvalidParameterError("masses are only used with torques=True")
        robot.gravity_torques(np.zeros((0, robot.dof)), masses)  # validates them
        masses_list = [float(v) for v in np.asarray(masses, dtype=np.float64)]
    return torques, masses_list, as_obstacles(obstacles, robot)


def _add_torque_layout(
    robot: DHRobot, columns: list[str], groups: dict[str, list[int]], units: dict[str, str]
) -> None:
    """Append the ``tau1..tau<dof>`` columns and the ``torques`` group, in place."""
    groups["torques"] = list(range(len(columns), len(columns) + robot.dof))
    columns += [f"tau{i + 1}" for i in range(robot.dof)]
    units["torques"] = f"N·{robot.unit}"


def _extras_meta(
    robot: DHRobot,
    torques: bool,
    masses: list[float] | None,
    obstacles: tuple[Obstacle, ...],
    removed: int,
    padding: float = 0.0,
) -> dict[str, Any]:
    """The metadata of torques and obstacles: only the keys of features in use."""
    meta: dict[str, Any] = {}
    if torques:
        meta["torques"] = {
            "masses": masses if masses is not None else [1.0] * robot.dof,
            "g": 9.81,
            "gravity": robot.default_gravity.tolist(),
            "mass_points": "link midpoints (DHRobot.link_midpoints)",
        }
    if obstacles:
        meta["obstacles"] = [o.to_dict() for o in obstacles]
        meta["in_collision"] = int(removed)
        if padding:
            meta["padding"] = padding
    return meta

