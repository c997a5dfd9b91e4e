"""The end-to-end demo of a real arm (``stragen demo --out DIR``): the
Franka Emika Panda of ``pybullet_data``, a floor, a table and a box on it;
a map learned from collision-free configurations; queries between
collision-free poses above the table on either side of the box, planned
with 1 cm padding, timed within the Panda's limits and executed in
PyBullet. It writes ``report.md`` (every query: planning time, joint and
effector path length, duration, tracking error, contacts, limits) and a
GIF of the first execution. ``docs/simulation.md``, "The demo", says what
each step is.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["scene", "panda", "run", "Query"]

#: Tip positions of the query poses: above the table, x in this range, z in
#: this range, |y| beyond ``SIDE`` on either side of the box (metres).
ABOVE_X = (0.4, 0.8)
ABOVE_Z = (0.35, 0.6)
SIDE = 0.15

#: Share of the velocity and acceleration limits the motions are timed
#: within (MoveIt's scaling factors): the tracking controller needs a
#: margin. Timed at the limits themselves, the executed Panda's measured
#: accelerations pass them by up to 32 % in short transients; at 0.9 by up
#: to 16 %; at 0.8 they stay below 0.88 of the limits (20 queries, seed 0).
SCALING = 0.8


def scene() -> Any:
    """The floor (``z = 0``, the plane the Panda stands on), a table
    ``0.35 <= x <= 0.85``, ``|y| <= 0.5``, 0.3 m high, and a box
    ``0.15 x 0.16 x 0.25`` m on it, between the two sides; padding 1 cm."""
    from stragen import obstacles as ob

    table = ob.Box((0.35, -0.5, 0.0), (0.85, 0.5, 0.3))
    box = ob.Box((0.5, -0.08, 0.3), (0.65, 0.08, 0.55))
    return ob.Scene((ob.Plane((0.0, 0.0, 1.0), 0.0), table, box), padding=0.01)


def panda() -> Any:
    """The Panda of ``pybullet_data`` (tip ``panda_hand``, fingers frozen
    closed), with the acceleration limits stragen ships for it
    (``stragen/robots/limits/panda.toml``, Franka's figures)."""
    import pybullet_data

    from stragen.robots import load_robot

    return load_robot(Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf", tip="panda_hand")


@dataclasses.dataclass(frozen=True)
class Query:
    """One query of the demo and what became of it."""

    start: np.ndarray
    goal: np.ndarray
    planned: bool
    plan_seconds: float
    joint_length: float = float("nan")
    effector_length: float = float("nan")
    duration: float = float("nan")
    max_tracking_error: float = float("nan")
    penetrating: int = 0
    limits_held: bool | None = None
    reason: str = ""


def _sides(robot: Any, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The configurations whose tip is above the table on the box's right
    (y < 0) and left (y > 0) side."""
    tip = robot.fk(q)[:, :3, 3]
    above = (tip[:, 0] > ABOVE_X[0]) & (tip[:, 0] < ABOVE_X[1]) & (tip[:, 2] > ABOVE_Z[0]) & (tip[:, 2] < ABOVE_Z[1])
    return q[above & (tip[:, 1] < -SIDE)], q[above & (tip[:, 1] > SIDE)]


def run(
    out: str | Path,
    *,
    queries: int = 20,
    samples: int = 13_000,
    iterations: int = 40_000,
    nodes: int = 2000,
    animate: bool = True,
    scaling: float = SCALING,
    seed: int = 0,
    log: Callable[[str], None] = print,
) -> Path:
    """Run the demo and write ``out/report.md`` (and ``out/run.gif`` when
    ``animate > 0``). Returns the report's path.

    Parameters
    ----------
    out : path
        Output folder (created if missing; its parent must exist).
    queries : int, default 20
        Queries, each from a random free pose on one side of the box to one
        on the other.
    samples : int, default 13 000
        Collision-free configurations (with the scene, padding included,
        and with the arm itself) the map learns from, drawn uniformly
        within the limits (:func:`stragen.datasets.babble`).
    iterations, nodes : int
        Training iterations of the map and its largest number of nodes.
    animate : bool, default True
        Write ``run.gif``, the first execution as PyBullet renders it.
    scaling : float, default :data:`SCALING`
        The motions are timed within this share of the joints' velocity and
        acceleration limits, in ``(0, 1]``; the execution is checked against
        the full limits.
    seed : int, default 0
        Seed of the data, the map and the queries.

    Raises
    ------
    InvalidParameterError
        A count below 1.
    ImportError
        pybullet or toppra missing (``pip install "stragen[sim,motion]"``).
    """
    from stragen import checks, datasets, sim
    from stragen.exceptions import UnreachableError
    from stragen.files import check_folder
    from stragen.motion import MotionPlanner, motion_map

    queries = checks.integer("queries", queries, low=1)
    samples = checks.integer("samples", samples, low=1)
    iterations = checks.integer("iterations", iterations, low=1)
    nodes = checks.integer("nodes", nodes, low=3)
    animate = checks.boolean("animate", animate)
    scaling = checks.real("scaling", scaling, low=0.0, high=1.0, strict=True)
    seed = checks.seed(seed)
    folder = Path(check_folder(out))
    folder.mkdir(exist_ok=True)

    robot, world = panda(), scene()
    clock = time.perf_counter()
    data = datasets.babble(robot, samples, scene=world, seed=seed)
    data_seconds = time.perf_counter() - clock
    log(f"{len(data)} free configurations of {data.meta['draws']} drawn in {data_seconds:.2f} s")
    clock = time.perf_counter()
    net = motion_map(data, robot, iterations, seed=seed, max_nodes=nodes)
    planner = MotionPlanner(net, robot, world)
    map_seconds = time.perf_counter() - clock
    log(f"map of {net.n_nodes} nodes and {net.n_edges} edges in {map_seconds:.2f} s")

    right, left = _sides(robot, data.data[:, data.groups["angles"]])
    if len(right) == 0 or len(left) == 0:
        raise UnreachableError("no free pose above the table on one side of the box: draw more samples")
    rng = np.random.default_rng(seed)
    results: list[Query] = []
    gif: Path | None = None
    for k in range(queries):
        a, b = right[rng.integers(len(right))], left[rng.integers(len(left))]
        if k % 2:
            a, b = b, a
        clock = time.perf_counter()
        try:
            motion = planner.plan(a, b)
        except UnreachableError as exc:
            results.append(Query(a, b, False, time.perf_counter() - clock, reason=str(exc)))
            continue
        seconds = time.perf_counter() - clock
        timed = planner.time(motion, scaling=scaling)
        if animate and gif is None:
            gif = folder / "run.gif"
            report = sim.execute(robot, timed, world, gif=gif)
        else:
            report = sim.execute(robot, timed, world)
        results.append(
            Query(
                a, b, True, seconds, motion.length, motion.effector_length(robot), float(timed.duration),
                report.max_tracking_error, report.penetrating, report.limits_held,
            )
        )
        log(f"query {k}: planned in {seconds:.2f} s, {report.summary().splitlines()[1]}")
    path = folder / "report.md"
    path.write_text(
        _report(results, len(data), data.meta["draws"], data_seconds, net, map_seconds, gif, scaling), encoding="utf-8"
    )
    return path


def _report(
    results: list[Query],
    free: int,
    samples: int,
    data_seconds: float,
    net: Any,
    map_seconds: float,
    gif: Path | None,
    scaling: float,
) -> str:
    done = [r for r in results if r.planned]
    lines = [
        "# stragen demo: the Panda over a table, around a box",
        "",
        f"Data: {free} free configurations of {samples} drawn ({data_seconds:.2f} s). "
        f"Map: {net.n_nodes} nodes, {net.n_edges} edges ({map_seconds:.2f} s). Padding 1 cm. "
        f"Timed within {scaling:g} of the velocity and acceleration limits, checked against the full limits.",
        "",
        f"Planned {len(done)} of {len(results)} queries; "
        f"penetrating contacts in execution: {sum(r.penetrating for r in done)}; "
        f"largest tracking error {max((r.max_tracking_error for r in done), default=float('nan')):.2e} rad; "
        f"limits held in {sum(r.limits_held is True for r in done)} of {len(done)} runs.",
        "",
        "| query | planned | plan (s) | joint path (rad) | effector path (m) | duration (s) | tracking (rad) | contacts | limits |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for k, r in enumerate(results):
        if r.planned:
            lines.append(
                f"| {k} | yes | {r.plan_seconds:.3f} | {r.joint_length:.3f} | {r.effector_length:.3f} | "
                f"{r.duration:.2f} | {r.max_tracking_error:.1e} | {r.penetrating} | {'held' if r.limits_held else r.limits_held} |"
            )
        else:
            lines.append(f"| {k} | no: {r.reason} | {r.plan_seconds:.3f} | | | | | | |")
    if gif is not None:
        lines += ["", f"![the first execution]({gif.name})"]
    return "\n".join(lines) + "\n"
