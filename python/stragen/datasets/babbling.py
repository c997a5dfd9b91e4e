"""Motor babbling for any URDF robot: collision-free random configurations.

:func:`babble` draws configurations uniformly within the joint limits, as
:func:`~stragen.datasets.uniform` does (the same stream of draws,
:mod:`~stragen.datasets.draws`), and keeps the first ``n`` that collide
neither with the robot itself nor with a scene
(:meth:`stragen.robots.UrdfRobot.collides`). The rows go through the one
assembly pipeline of :mod:`~stragen.datasets.assembly`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from stragen import checks
from stragen.datasets.assembly import assemble, check
from stragen.datasets.draws import draw, joint_limits
from stragen.datasets.table import Dataset
from stragen.exceptions import EmptyDataError, InvalidParameterError
from stragen.obstacles import Scene, as_obstacles, as_scene
from stragen.robots import DHRobot, UrdfRobot

__all__ = ["babble", "DRAWS_PER_ROW"]

FloatArray = npt.NDArray[np.float64]

DRAWS_PER_ROW = 100
""":func:`babble` gives up after ``DRAWS_PER_ROW * n`` draws (a free fraction below 1 %)."""

BLOCK = 1 << 14
"""At most this many candidates are checked at once (bounds the working memory)."""

MIN_BLOCK = 256
"""At least this many candidates are checked at once (a block is one parallel call)."""

_RESERVED = ("effector", "angles", "displacements")


def babble(
    robot: UrdfRobot,
    n: int,
    scene: Any = None,
    links: Sequence[str] | None = None,
    seed: int = 0,
) -> Dataset:
    """Random configurations within the limits that collide neither with the
    robot itself nor with a scene, with link positions, effector and angles.

    Candidates are drawn as in :func:`~stragen.datasets.uniform` (each joint
    variable ``low + (high - low) * rng.random()``, row by row from
    ``numpy.random.default_rng(seed)``) and checked in blocks with
    :meth:`stragen.robots.UrdfRobot.collides` (two links not disabled touch,
    or a link comes within the scene's padding of a shape); the dataset is
    the first ``n`` free candidates of that stream. The block sizes adapt to
    the free fraction seen but never change the stream, so the rows are the
    same, bit for bit, whatever the block size or thread count.

    DH robots are refused: they have no self-collision geometry; for rows
    clear of a scene use ``uniform(robot, n, obstacles=scene)``.

    Parameters
    ----------
    robot : UrdfRobot
        The robot (its joints need finite limits; a continuous joint is
        drawn on ``[-pi, pi)``).
    n : int
        Number of rows (``>= 1``).
    scene : Scene, Obstacle or sequence of Obstacle, optional
        The workspace obstacles, in the base link's frame (a
        :class:`~stragen.obstacles.Scene` brings its padding); None:
        self-collision only.
    links : sequence of str, optional
        Links whose frame origins get columns (a group per link, named by
        the link: ``<link>_x, <link>_y, <link>_z``, metres), before
        ``effector``. None keeps the robot's own landmarks (the columns of
        :func:`~stragen.datasets.uniform`).
    seed : int, default 0
        Seed of the generator (non-negative).

    Returns
    -------
    Dataset
        ``n`` rows: the link groups (or the robot's landmarks), ``effector``
        (the tip's origin), ``angles`` (rad; the columns of continuous
        joints are periodic, ``2 pi``) and ``displacements`` for prismatic
        joints (m). ``meta`` records the generator, seed, joint limits
        (``parameters["qlim"]``), the links, the scene (``"scene"``, as
        :meth:`~stragen.obstacles.Scene.to_dict`; also ``"obstacles"`` and
        ``"padding"``), the disabled link pairs, how many candidates were
        drawn up to the last row kept (``"draws"``) and how many of them
        collided (``"in_collision"``).

    Raises
    ------
    InvalidParameterError
        A robot that is not a UrdfRobot (a DH robot is pointed to
        ``uniform``), ``n`` not an integer ``>= 1``, a bad seed, a scene that
        is not obstacles (or a 2-D shape), links that are not link names of
        the robot (the message lists them), repeated or named ``effector``,
        ``angles`` or ``displacements``.
    EmptyDataError
        Fewer than ``n`` free configurations in ``DRAWS_PER_ROW * n``
        (100 n) draws; the message gives the free fraction seen.

    Examples
    --------
    >>> import pybullet_data  # doctest: +SKIP
    >>> from stragen.obstacles import Box, Plane, Scene
    >>> panda = UrdfRobot(pybullet_data.getDataPath() + "/franka_panda/panda.urdf",
    ...                   tip="panda_hand")  # doctest: +SKIP
    >>> scene = Scene((Plane((0, 0, 1), -0.01), Box((0.3, -0.2, 0), (0.6, 0.2, 0.3))))
    >>> ds = babble(panda, 1000, scene, links=["panda_link4"], seed=1)  # doctest: +SKIP
    >>> list(ds.groups)  # doctest: +SKIP
    ['panda_link4', 'effector', 'angles']
    """
    robot = _check_robot(robot)
    n = checks.integer("n", n, low=1)
    seed = checks.seed(seed)
    scene = _check_scene(scene, robot)
    names = _check_links(links, robot)
    marked = robot if names is None else robot.with_landmarks({name: name for name in names})
    opts = check(marked, False, False, None, ())
    low, high = joint_limits(robot)
    parameters = {"n": n, "qlim": robot.qlim.tolist(), "links": names, "draws_per_row": DRAWS_PER_ROW}
    extra: dict[str, Any] = {
        "scene": scene.to_dict(),
        "obstacles": [s.to_dict() for s in scene.shapes],
        "padding": scene.padding,
        "disabled_pairs": [list(p) for p in robot.disabled_pairs],
        "draws": None,  # set by _free_draws once every block is drawn
        "in_collision": None,
    }
    # Block by block into the output: no array of every configuration.
    blocks = _free_draws(robot, scene, n, low, high, np.random.default_rng(seed), extra)
    return assemble(
        opts, blocks, n, source_degrees=False, generator="babble", seed=seed, parameters=parameters, extra_meta=extra
    )


def _free_draws(
    robot: UrdfRobot,
    scene: Scene,
    n: int,
    low: FloatArray,
    high: FloatArray,
    rng: np.random.Generator,
    meta: dict[str, Any],
) -> Iterator[FloatArray]:
    """The first ``n`` free configurations of the stream, block by block;
    once they are all drawn, how many candidates they took (up to the
    ``n``-th free one) goes into ``meta["draws"]`` and
    ``meta["in_collision"]``."""
    budget = DRAWS_PER_ROW * n
    found = drawn = 0
    used = 0  # candidates up to the last one kept
    while found < n and drawn < budget:
        # Enough for the rows still missing at the free fraction seen (10 % more).
        fraction = max(found / drawn if drawn else 1.0, 1.0 / DRAWS_PER_ROW)
        rows = min(max(math.ceil(1.1 * (n - found) / fraction), MIN_BLOCK), BLOCK, budget - drawn)
        q = draw(rng, low, high, rows)
        free = np.flatnonzero(~robot.collides(q, scene))[: n - found]
        if free.size:
            used = drawn + int(free[-1]) + 1
        yield q[free]
        found += free.size
        drawn += rows
    if found < n:
        raise EmptyDataError(
            f"babble found {found} collision-free configurations of {robot.name!r} in {drawn} draws "
            f"(free fraction {found / drawn:.2%}); {n} rows need a free fraction of at least "
            f"1/{DRAWS_PER_ROW}: clear the scene, lower its padding or ask fewer rows"
        )
    meta["draws"] = used
    meta["in_collision"] = used - n


def _check_robot(robot: Any) -> UrdfRobot:
    if isinstance(robot, DHRobot):
        raise InvalidParameterError(
            f"babble needs a URDF robot (it checks self-collision with the robot's collision geometry); "
            f"{robot.name!r} is a DH robot, which has none: use stragen.datasets.uniform(robot, n, "
            "obstacles=scene) for configurations clear of a scene"
        )
    if not isinstance(robot, UrdfRobot):
        raise checks.invalid("robot", type(robot).__name__, "a stragen.robots.UrdfRobot")
    return robot


def _check_scene(scene: Any, robot: UrdfRobot) -> Scene:
    try:
        out = as_scene(scene)
        as_obstacles(out.shapes, robot)  # refuses 2-D shapes
    except InvalidParameterError as exc:
        raise InvalidParameterError(f"scene: {exc}") from None
    return out


def _check_links(links: Any, robot: UrdfRobot) -> list[str] | None:
    if links is None:
        return None
    if isinstance(links, str) or not isinstance(links, Sequence):
        raise checks.invalid("links", links, "a sequence of link names (e.g. ['panda_link4']) or None")
    names: list[str] = []
    for k, name in enumerate(links):
        if not isinstance(name, str):
            raise checks.invalid(f"links[{k}]", name, "a link name (str)")
        if name in names:
            raise InvalidParameterError(f"links: {name!r} is given twice")
        if name in _RESERVED:
            raise InvalidParameterError(f"links: {name!r} would clash with the dataset's own group of that name")
        robot.frame_index(name)  # names the robot's links when unknown
        names.append(name)
    return names
