"""Trajectories over a trained map: :class:`Path` (the planned nodes and
states), :class:`Trajectory` (a densified joint-space trajectory a controller
can follow) and :func:`plan_many` (its :class:`PathBatch` in
``path_batch.py``).

Planning itself runs in the Rust core (energy diffusion, Dijkstra, A*, BFS);
this module turns its node lists into states and joint trajectories in numpy.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from stragen.exceptions import InvalidParameterError, UnknownGroupError
from stragen.path_batch import PathBatch

__all__ = ["Path", "PathBatch", "Trajectory", "plan_many", "METHODS"]

#: Planning methods: energy diffusion (thesis 6.2.3, fewest hops), Dijkstra
#: (6.3.2, least cost), A* (least cost, group criteria only), BFS (fewest hops).
METHODS = ("diffusion", "dijkstra", "astar", "bfs")

MAX_TRAJECTORY_ROWS = 10_000_000
"""Most rows :meth:`Path.trajectory` makes (80 MB a joint); a smaller
``max_step`` than this allows is refused rather than allocated."""

TargetLike = int | Sequence[float] | np.ndarray | Mapping[str, Sequence[float]]


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """A densified joint-space trajectory.

    Attributes
    ----------
    q : ndarray, (K, n_joints)
        Joint angles, in the dataset's angle units, from start to goal:
        continuous and unwrapped (a joint that goes round past the seam of
        its circle keeps counting, with no jump of a full turn), starting at
        the first node's values; no two consecutive rows differ by more than
        ``max_step`` in any joint. Row ``node_rows[i]`` equals node ``i``'s
        angles modulo the joint's period (exactly, on a joint that does not
        wrap).
    node_rows : ndarray of int, (k,)
        Row of ``q`` at which each path node is reached.
    effector : ndarray or None, (K, 2 or 3)
        Effector positions by forward kinematics (when a robot was given).
    max_jump : float
        Largest effector displacement between consecutive rows (robot given),
        else between consecutive path nodes on the effector group.
    collisions : ndarray of bool or None, (K,)
        Rows in collision with the given obstacles.
    """

    q: np.ndarray
    node_rows: np.ndarray
    effector: np.ndarray | None
    max_jump: float
    collisions: np.ndarray | None = None

    @property
    def collides(self) -> bool:
        """Whether any row of the trajectory touches an obstacle."""
        return bool(self.collisions is not None and self.collisions.any())


@dataclasses.dataclass(frozen=True)
class Path:
    """A planned path over a trained map.

    Attributes
    ----------
    nodes : ndarray of int64, (k,)
        Node indices from start to goal through the via-points.
    states : ndarray, (k, D)
        The nodes' full states, raw units: joint angles of an effector-space
        request come out here (inverse kinematics by lookup).
    length : float
        Length in criterion units (sum of edge costs; hops for ``"hops"``).
    method, criterion : str
        How it was planned.
    energies : ndarray or None
        Diffusion energies of the path nodes (normalised per sweep; thesis
        Figures 28-29), ``None`` for other methods.
    groups : dict
        Column groups of the states.
    periods : list of float or None
        The period of each column of the states (``None`` on a line), from
        the map (:attr:`column_periods`): which joints are full circles.
        Empty means no column is periodic.
    """

    nodes: np.ndarray
    states: np.ndarray
    length: float
    method: str
    criterion: str
    energies: np.ndarray | None
    groups: dict[str, list[int]]
    periods: list[float | None] = dataclasses.field(default_factory=list)

    def __len__(self) -> int:
        return int(self.nodes.size)

    def group(self, name: str) -> np.ndarray:
        """The path's states on one group, ``(k, len(group))``."""
        if name not in self.groups:
            raise UnknownGroupError(f"unknown group {name!r}; the map has {sorted(self.groups)}")
        return self.states[:, self.groups[name]]

    @property
    def max_jump(self) -> float:
        """Largest effector displacement between consecutive path nodes."""
        key = "effector" if "effector" in self.groups else next(iter(self.groups), None)
        if key is None or len(self) < 2:
            return 0.0
        return float(np.linalg.norm(np.diff(self.group(key), axis=0), axis=1).max())

    def trajectory(
        self,
        robot: Any = None,
        *,
        max_step: float | None = None,
        kind: str = "linear",
        degrees: bool = False,
        wrap: Sequence[bool] | None = None,
        obstacles: Sequence[Any] = (),
    ) -> Trajectory:
        """Densify the path in joint space.

        A joint whose column is periodic in the map (a full-circle joint:
        :attr:`periods`, which comes from the robot's limits through the
        dataset) goes the shorter way round between consecutive nodes, as
        the map measured its edges; every other joint is interpolated
        straight. The result is continuous: ``q`` is unwrapped, starting at
        the first node's values, so a joint that crosses the seam of its
        circle runs past it (say from 350 to 370 degrees) instead of jumping
        back a full turn; every row is within ``max_step`` of the previous
        in every joint.

        Parameters
        ----------
        robot : DHRobot, optional
            Computes effector positions (and so ``max_jump``) and collision
            checks. It must be a robot of this map: at least as many joints
            as the map has angles (the others stay at 0) and an effector of
            the map's dimension.
        max_step : float, optional
            Largest change of any joint between consecutive rows (the angle
            units of the data). Default: 2 degrees. A step that would need more
            than :data:`MAX_TRAJECTORY_ROWS` rows is refused.
        kind : {"linear", "cubic"}
            Linear interpolation, or a smooth cubic (Catmull-Rom) through the
            nodes.
        degrees : bool
            Whether the data's angles are in degrees.
        wrap : sequence of bool, optional
            Per joint, whether it goes the shorter way round its circle
            (period: the column's, else a full turn, 360 with ``degrees``
            and 2 pi otherwise). Default: the joints whose columns are
            periodic in the map; pass it to override, say, for a map learned
            from a plain array, which has no periods.
        obstacles : sequence of obstacles
            Checked along the densified trajectory (needs ``robot``).
        """
        if "angles" not in self.groups:
            raise UnknownGroupError("the map has no 'angles' group: no joint trajectory")
        if kind not in ("linear", "cubic"):
            raise InvalidParameterError(f"invalid parameter kind = {kind!r}: 'linear' or 'cubic'")
        full = 360.0 if degrees else 2 * np.pi
        step = (2.0 if degrees else np.radians(2.0)) if max_step is None else float(max_step)
        if not (np.isfinite(step) and step > 0):
            raise InvalidParameterError(f"invalid parameter max_step = {max_step}: a finite number > 0")
        q_nodes = self.group("angles")
        n_joints = q_nodes.shape[1]
        if robot is not None:
            from stragen.obstacles import check_robot

            robot = check_robot(robot)
            eff_dims = len(self.groups.get("effector", robot.axes))
            if n_joints > robot.dof or eff_dims != len(robot.axes):
                raise InvalidParameterError(
                    f"invalid parameter robot = {robot!r}: a robot of this map, with at least "
                    f"{n_joints} joints and a {eff_dims}-D effector ({robot.dof} joints, {len(robot.axes)}-D given)"
                )
        # Per joint, its period on the map (NaN: a line).
        cols = self.groups["angles"]
        known = [self.periods[c] if c < len(self.periods) else None for c in cols]
        periods = np.array([np.nan if p is None else float(p) for p in known])
        if wrap is not None:
            wrap_mask = np.asarray(wrap, dtype=bool)
            if wrap_mask.shape != (n_joints,):
                raise InvalidParameterError(f"wrap has {wrap_mask.size} entries, the map has {n_joints} joints")
            periods = np.where(wrap_mask, np.where(np.isnan(periods), full, periods), np.nan)
        q = _unwrap(q_nodes, periods)
        # No re-wrapping: q stays continuous (see the docstring).
        dense, node_rows = _densify(q, step, kind)
        effector = None
        collisions = None
        if robot is not None:
            q_rad = np.radians(dense) if degrees else dense
            pose = robot.fk(_full_q(q_rad, robot.dof))
            dims = 2 if len(self.groups.get("effector", [0, 0, 0])) == 2 else 3
            effector = pose[:, :dims, 3]
            jumps = np.linalg.norm(np.diff(effector, axis=0), axis=1)
            max_jump = float(jumps.max()) if jumps.size else 0.0
            if obstacles:
                from stragen.obstacles import collides

                collisions = collides(robot, _full_q(q_rad, robot.dof), list(obstacles))
        else:
            if obstacles:
                raise InvalidParameterError("obstacles need a robot to check the trajectory against")
            max_jump = self.max_jump
        return Trajectory(dense, node_rows, effector, max_jump, collisions)


def _full_q(q: np.ndarray, dof: int) -> np.ndarray:
    """Pad joint rows with zeros up to the robot's dof (wrist joints at 0)."""
    if q.shape[1] >= dof:
        return q[:, :dof]
    return np.hstack([q, np.zeros((q.shape[0], dof - q.shape[1]))])


def _unwrap(q: np.ndarray, periods: np.ndarray) -> np.ndarray:
    """Node angles made continuous: on each joint of finite period,
    consecutive nodes differ by their shorter arc (in ``[-period/2,
    period/2)``), counted on from the first node's value; other joints as
    given. Each node keeps its own value plus a whole number of periods, so
    a path that never crosses the seam comes back unchanged."""
    out = q.astype(float, copy=True)
    wrap = ~np.isnan(periods)
    if len(q) < 2 or not wrap.any():
        return out
    p = periods[wrap]
    d = np.diff(out[:, wrap], axis=0)
    d = d - p * np.floor((d + p / 2) / p)
    along = out[0, wrap] + np.cumsum(d, axis=0)
    turns = np.round((along - out[1:, wrap]) / p)
    out[1:, wrap] = out[1:, wrap] + turns * p
    return out


def _densify(q: np.ndarray, step: float, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """Rows between consecutive nodes so no joint moves more than ``step``."""
    if len(q) < 2:
        return q.copy(), np.zeros(len(q), dtype=np.int64)
    seg = np.abs(np.diff(q, axis=0)).max(axis=1)
    n_rows = float(np.sum(np.maximum(np.ceil(seg / step), 1.0))) + 1
    if n_rows > MAX_TRAJECTORY_ROWS:
        raise InvalidParameterError(
            f"invalid parameter max_step = {step!r}: large enough for at most {MAX_TRAJECTORY_ROWS} rows "
            f"(this path would need {n_rows:.3g}; at least {step * n_rows / MAX_TRAJECTORY_ROWS:.3g})"
        )
    pieces = np.maximum(np.ceil(seg / step).astype(np.int64), 1)
    node_rows = np.concatenate([[0], np.cumsum(pieces)])
    seg_of = np.repeat(np.arange(len(pieces)), pieces)
    t = (np.arange(pieces.sum()) - node_rows[seg_of]) / pieces[seg_of]
    p0, p1 = q[seg_of], q[seg_of + 1]
    if kind == "linear":
        inner = p0 + (p1 - p0) * t[:, None]
    else:
        # Catmull-Rom tangents (end tangents one-sided): passes through the nodes.
        m = np.empty_like(q)
        m[1:-1] = (q[2:] - q[:-2]) / 2
        m[0], m[-1] = q[1] - q[0], q[-1] - q[-2]
        t1 = t[:, None]
        h00, h10 = 2 * t1**3 - 3 * t1**2 + 1, t1**3 - 2 * t1**2 + t1
        h01, h11 = -2 * t1**3 + 3 * t1**2, t1**3 - t1**2
        inner = h00 * p0 + h10 * m[seg_of] + h01 * p1 + h11 * m[seg_of + 1]
        # A cubic may overshoot the step bound slightly: refine where it does.
        over = np.abs(np.diff(np.vstack([inner, q[-1:]]), axis=0)).max() > step * (1 + 1e-9)
        if over:
            finer, rows = _densify(np.vstack([inner, q[-1:]]), step, "linear")
            return finer, rows[node_rows]
    return np.vstack([inner, q[-1:]]), node_rows


def plan_many(
    net: Any,
    starts: Any,
    goals: Any,
    *,
    method: str | None = None,
    criterion: str | None = None,
    errors: str = "raise",
) -> PathBatch:
    """Plan many start/goal pairs at once, in parallel (the GIL is released).

    ``starts`` and ``goals`` are ``(n, D)`` arrays of states or lists of
    targets (node ids, states, ``{group: values}`` dicts). Returns a
    :class:`~stragen.path_batch.PathBatch`: a sequence of one
    :class:`Path` a pair, held as flat arrays (``nodes``, ``offsets``,
    ``lengths``, ``states``) and made into a ``Path`` when indexed. With
    ``errors="none"`` a failed pair (e.g. start and goal in different
    components) gives ``None`` (its length NaN, its error in ``failures``);
    with ``"raise"`` (default) the first failed pair raises its own error
    (``UnreachableError``, ``UnknownNodeError``, ...), its message prefixed
    with the pair's index. ``method`` and ``criterion`` as in :meth:`plan`.
    """
    if errors not in ("raise", "none"):
        raise InvalidParameterError(f"invalid parameter errors = {errors!r}: 'raise' or 'none'")
    # A 2-D array of states or any sequence of targets: one target per item.
    raw = net._model.plan_batch(list(starts), list(goals), method, criterion)
    if raw["failures"] and errors == "raise":
        k, error = raw["failures"][0]
        raise type(error)(f"pair {k}: {error}") from None
    return PathBatch(raw, net._parts_of_paths())
