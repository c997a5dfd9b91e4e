"""The thesis's datasets, uniform joint-space sampling, and :class:`Dataset`.

A dataset is a raw ``(L, D)`` float64 array whose columns are named and
gathered into **groups** (``elbow``, ``wrist``, ``effector``, ``angles``): the
positions of a robot's landmarks (see :mod:`stragen.robots`) followed by its
joint variables. Lengths are in the robot's unit; angles in radians unless
``degrees=True``.

Every generator can also record static gravity torques (``torques=True``:
columns ``tau1..tau<dof>`` in a ``torques`` group, see
:meth:`stragen.robots.DHRobot.gravity_torques`) and leave out the
configurations whose links touch workspace obstacles (``obstacles=``, see
:mod:`stragen.obstacles`). Neither changes the random draws: the other
columns of the remaining rows are the same as without them.

Every generator takes an explicit ``seed`` and draws from
``numpy.random.default_rng(seed)``: the same seed gives the same rows on the
same machine and library versions. Nothing loops over samples in Python.
"""

from __future__ import annotations

import errno
import json
import math
import operator
import os
import tempfile
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from stragen import _core
from stragen.exceptions import (
    FileFormatError,
    InvalidParameterError,
    LayoutError,
    NonFiniteError,
    ShapeError,
    UnknownGroupError,
)
from stragen.obstacles import Obstacle, _as_obstacles, collides
from stragen.robots import DHRobot, Puma560, TwoLink

__all__ = ["Dataset", "two_link", "puma560", "uniform", "FORMAT", "FORMAT_VERSION"]

FORMAT = "stragen.dataset"
"""The ``format`` field of a saved dataset's header."""

FORMAT_VERSION = 1
"""The newest file version this module reads and the one it writes."""

FloatArray = npt.NDArray[np.float64]
PathLike = str | os.PathLike[str]

_UNIFORM_BLOCK = 1 << 16
"""Rows per block in :func:`uniform` (bounds the working memory)."""


# ----------------------------------------------------------------- Dataset


def _json_ready(value: Any, what: str) -> Any:
    """``value`` after a JSON round trip, or an error naming ``what``."""
    try:
        return json.loads(json.dumps(value, allow_nan=False))
    except (TypeError, ValueError) as err:
        raise InvalidParameterError(f"{what} must be JSON-serialisable: {err}") from None


@dataclass(frozen=True, eq=False)
class Dataset:
    """A table of robot states: raw values, column names, groups, units, origin.

    Parameters
    ----------
    data : (L, D) array_like
        The rows, converted to a C-contiguous float64 array (no copy when it
        already is one). ``L`` may be 0.
    columns : sequence of str
        ``D`` distinct, non-empty column names.
    groups : mapping of str to sequence of int
        Named groups of column indices (each non-empty, without repeats).
    units : mapping of str to str, optional
        Unit of each group (``"cm"``, ``"m"``, ``"rad"``, ``"deg"``...); keys
        must be group names.
    meta : mapping, optional
        How the data were made (robot, generator, seed, parameters, rows);
        must be JSON-serialisable.

    Raises
    ------
    ShapeError
        ``data`` not 2-D, or ``columns`` of another length than ``D``.
    NonFiniteError
        NaN or infinite values in ``data``.
    LayoutError
        Duplicate or empty column names, empty groups, repeated or
        out-of-range group columns.
    UnknownGroupError
        A unit given for a group that does not exist.
    InvalidParameterError
        Non-numeric data, or metadata that JSON cannot hold.

    Examples
    --------
    >>> import numpy as np
    >>> from stragen.datasets import Dataset
    >>> ds = Dataset.from_array(np.zeros((4, 2)), columns=["x", "y"], groups={"p": ["x", "y"]})
    >>> ds.group("p").shape
    (4, 2)
    """

    data: FloatArray
    columns: list[str]
    groups: dict[str, list[int]]
    units: dict[str, str] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        try:
            data = np.ascontiguousarray(self.data, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidParameterError("data must be a numeric (L, D) array") from None
        if data.ndim != 2:
            raise ShapeError(f"data must be a 2-D (L, D) array, got shape {data.shape}")
        bad = ~np.isfinite(data)
        if bad.any():
            r, c = np.argwhere(bad)[0]
            raise NonFiniteError(
                f"data holds a non-finite value ({data[r, c]}) at row {int(r)}, column {int(c)}"
            )
        if isinstance(self.columns, str):
            raise LayoutError("columns must be a sequence of names, not one string")
        columns = [c for c in self.columns]
        if len(columns) != data.shape[1]:
            raise ShapeError(f"data has {data.shape[1]} columns but {len(columns)} names were given")
        for c in columns:
            if not isinstance(c, str) or not c:
                raise LayoutError(f"column names must be non-empty strings, got {c!r}")
        dupes = sorted({c for c in columns if columns.count(c) > 1})
        if dupes:
            raise LayoutError(f"duplicate column names {dupes}")
        groups: dict[str, list[int]] = {}
        if not isinstance(self.groups, Mapping):
            raise LayoutError("groups must be a mapping of group name to column indices")
        for name, cols in self.groups.items():
            if not isinstance(name, str) or not name:
                raise LayoutError(f"group names must be non-empty strings, got {name!r}")
            if isinstance(cols, (str, bytes)) or not isinstance(cols, Sequence | np.ndarray):
                raise LayoutError(f"group {name!r} must be a sequence of column indices")
            idx = []
            for c in cols:
                if isinstance(c, (bool, np.bool_)) or not isinstance(c, (int, np.integer)):
                    raise LayoutError(f"group {name!r} holds {c!r}, not a column index")
                if not 0 <= int(c) < data.shape[1]:
                    raise LayoutError(
                        f"group {name!r} refers to column {int(c)}; columns are 0..{data.shape[1] - 1}"
                    )
                idx.append(int(c))
            if not idx:
                raise LayoutError(f"group {name!r} is empty")
            if len(set(idx)) != len(idx):
                raise LayoutError(f"group {name!r} repeats a column: {idx}")
            groups[name] = idx
        units: dict[str, str] = {}
        for name, unit in dict(self.units).items():
            if name not in groups:
                raise UnknownGroupError(f"unit given for unknown group {name!r}; groups: {list(groups)}")
            if not isinstance(unit, str):
                raise InvalidParameterError(f"unit of group {name!r} must be a string, got {unit!r}")
            units[name] = unit
        meta = _json_ready(dict(self.meta), "meta")
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "columns", columns)
        object.__setattr__(self, "groups", groups)
        object.__setattr__(self, "units", units)
        object.__setattr__(self, "meta", meta)

    # ------------------------------------------------------------ queries

    def __len__(self) -> int:
        return int(self.data.shape[0])

    @property
    def n_rows(self) -> int:
        """Number of rows ``L``."""
        return int(self.data.shape[0])

    @property
    def n_columns(self) -> int:
        """Number of columns ``D``."""
        return int(self.data.shape[1])

    def __repr__(self) -> str:
        name = self.meta.get("generator", "data")
        return (
            f"Dataset({name}: {self.n_rows} rows x {self.n_columns} columns, "
            f"groups={ {k: len(v) for k, v in self.groups.items()} })"
        )

    def group(self, name: str) -> FloatArray:
        """The columns of group ``name``, an ``(L, k)`` array (a copy).

        Raises
        ------
        UnknownGroupError
            ``name`` is not a group of this dataset.
        """
        if name not in self.groups:
            raise UnknownGroupError(f"unknown group {name!r}; groups: {list(self.groups)}")
        return self.data[:, self.groups[name]]

    def column(self, name: str) -> FloatArray:
        """The column called ``name``, an ``(L,)`` view.

        Raises
        ------
        LayoutError
            No column has that name.
        """
        try:
            j = self.columns.index(name)
        except ValueError:
            raise LayoutError(f"unknown column {name!r}; columns: {self.columns}") from None
        return self.data[:, j]

    # ------------------------------------------------------- construction

    @classmethod
    def from_array(
        cls,
        data: npt.ArrayLike,
        columns: Sequence[str] | None = None,
        groups: Mapping[str, Sequence[int | str]] | None = None,
        units: Mapping[str, str] | None = None,
        meta: Mapping[str, Any] | None = None,
    ) -> Dataset:
        """A dataset from a user's own array.

        Parameters
        ----------
        data : (L, D) array_like
            The rows.
        columns : sequence of str, optional
            Column names; ``x0, x1, ...`` by default.
        groups : mapping of str to sequence of int or str, optional
            Groups as column indices or column names; by default one group
            ``all`` with every column.
        units, meta : mapping, optional
            As in :class:`Dataset`.

        Returns
        -------
        Dataset

        Raises
        ------
        ShapeError, NonFiniteError, LayoutError, UnknownGroupError
            As the constructor; ``LayoutError`` also for an unknown column name
            in ``groups``.
        """
        try:
            arr = np.asarray(data, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidParameterError("data must be a numeric (L, D) array") from None
        if arr.ndim != 2:
            raise ShapeError(f"data must be a 2-D (L, D) array, got shape {arr.shape}")
        names = [f"x{j}" for j in range(arr.shape[1])] if columns is None else list(columns)
        if groups is None:
            resolved: dict[str, list[int]] = {"all": list(range(arr.shape[1]))} if arr.shape[1] else {}
        else:
            resolved = {}
            for g, cols in groups.items():
                if isinstance(cols, (str, bytes)):
                    cols = [cols]
                idx = []
                for c in cols:
                    if isinstance(c, str):
                        if c not in names:
                            raise LayoutError(f"group {g!r} names unknown column {c!r}; columns: {names}")
                        idx.append(names.index(c))
                    else:
                        idx.append(c)
                resolved[g] = idx
        meta = {"generator": "from_array", "rows": int(arr.shape[0]), **(meta or {})}
        return cls(arr, names, resolved, dict(units or {}), meta)

    # -------------------------------------------------------- persistence

    def save(self, path: PathLike) -> None:
        """Write the dataset to ``path`` as an ``.npz`` archive.

        The archive holds ``data`` (float64) and ``header``, a JSON string
        with the format name and version, columns, groups, units and meta.
        No pickle is involved. The path is used as given (no ``.npz`` is
        appended); the file is written to a temporary name and renamed, so a
        failed write never leaves a half-written file.

        Parameters
        ----------
        path : str or os.PathLike
            Destination file.
        """
        header = json.dumps(
            {
                "format": FORMAT,
                "version": FORMAT_VERSION,
                "columns": self.columns,
                "groups": self.groups,
                "units": self.units,
                "meta": self.meta,
            },
            allow_nan=False,
        )
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            raise FileNotFoundError(errno.ENOENT, "no such directory", folder)
        fd, tmp = tempfile.mkstemp(prefix=".stragen-", suffix=".npz", dir=folder)
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, data=self.data, header=np.array(header))
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    @classmethod
    def load(cls, path: PathLike) -> Dataset:
        """Read a dataset written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            An ``.npz`` file.

        Returns
        -------
        Dataset

        Raises
        ------
        FileNotFoundError
            ``path`` does not exist.
        FileFormatError
            The file is not an ``.npz`` archive, is truncated or corrupt, is
            not a stragen dataset, comes from a newer version, or holds
            inconsistent contents.
        """
        path = os.fspath(path)
        if not os.path.exists(path):
            raise FileNotFoundError(errno.ENOENT, "no such file", path)
        try:
            loaded = np.load(path, allow_pickle=False)
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as err:
            raise FileFormatError(f"{path}: not an .npz archive ({err})") from None
        if not isinstance(loaded, np.lib.npyio.NpzFile):
            raise FileFormatError(f"{path}: a single .npy array, not a stragen .npz dataset")
        try:
            with loaded:
                missing = {"data", "header"} - set(loaded.files)
                if missing:
                    raise FileFormatError(
                        f"{path}: not a stragen dataset (missing {sorted(missing)}; has {loaded.files})"
                    )
                header_arr = loaded["header"]
                data = loaded["data"]
        except FileFormatError:
            raise
        except Exception as err:  # zlib, zipfile, numpy format errors of a damaged member
            raise FileFormatError(f"{path}: truncated or corrupt archive ({type(err).__name__}: {err})") from None
        if header_arr.shape != () or header_arr.dtype.kind != "U":
            raise FileFormatError(f"{path}: the header is not a JSON string")
        try:
            header = json.loads(str(header_arr))
        except json.JSONDecodeError as err:
            raise FileFormatError(f"{path}: the header is not valid JSON ({err})") from None
        if not isinstance(header, dict) or header.get("format") != FORMAT:
            raise FileFormatError(f"{path}: not a stragen dataset (format is not {FORMAT!r})")
        version = header.get("version")
        if not isinstance(version, int) or isinstance(version, bool) or version < 1:
            raise FileFormatError(f"{path}: invalid format version {version!r}")
        if version > FORMAT_VERSION:
            raise FileFormatError(
                f"{path}: format version {version} is newer than this stragen reads ({FORMAT_VERSION})"
            )
        if data.dtype != np.float64:
            raise FileFormatError(f"{path}: data must be float64, found {data.dtype}")
        try:
            return cls(
                data,
                header["columns"],
                header["groups"],
                header.get("units", {}),
                header.get("meta", {}),
            )
        except KeyError as err:
            raise FileFormatError(f"{path}: the header lacks {err}") from None
        except (ValueError, TypeError) as err:
            raise FileFormatError(f"{path}: inconsistent contents ({err})") from None


# -------------------------------------------------------------- validation


def _check_seed(seed: Any) -> int:
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise InvalidParameterError(f"seed must be a non-negative integer, got {seed!r}")
    if seed < 0:
        raise InvalidParameterError(f"seed must be a non-negative integer, got {seed}")
    return int(seed)


def _check_robot(robot: Any, what: str) -> DHRobot:
    if not isinstance(robot, DHRobot):
        raise InvalidParameterError(f"{what} must be a stragen.robots.DHRobot, got {type(robot).__name__}")
    return robot


# ---------------------------------------------------------------- assembly


def _layout(robot: DHRobot, degrees: bool) -> tuple[list[str], dict[str, list[int]], dict[str, str]]:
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


def _fill(robot: DHRobot, q: FloatArray, out: FloatArray, degrees: bool) -> None:
    """Write the landmark positions and joint variables of ``q`` (radians)
    into ``out`` (``(n, D)``, laid out by :func:`_layout`), block by block."""
    axes = [" xyz".index(a) - 1 for a in robot.axes]
    names = list(robot.landmarks)
    width = len(axes)
    revolute = np.array([j == "revolute" for j in robot.joint_types])
    for rows in robot._blocks(q.shape[0]):
        block = q[rows]
        positions = robot._locate_block(block, names)
        for k, name in enumerate(names):
            out[rows, k * width : (k + 1) * width] = positions[name][axes].T
        joints = out[rows, len(names) * width :]
        joints[:] = block
        if degrees:
            joints[:, revolute] = np.rad2deg(block[:, revolute])


def _robot_meta(robot: DHRobot) -> dict[str, Any]:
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
    if not isinstance(torques, (bool, np.bool_)):
        raise InvalidParameterError(f"torques must be True or False, got {torques!r}")
    torques = bool(torques)
    masses_list: list[float] | None = None
    if masses is not None:
        if not torques:
            raise InvalidParameterError("masses are only used with torques=True")
        robot.gravity_torques(np.zeros((0, robot.dof)), masses)  # validates them
        masses_list = [float(v) for v in np.asarray(masses, dtype=np.float64)]
    return torques, masses_list, _as_obstacles(obstacles, robot)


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
    return meta


def _growing(
    rng: np.random.Generator, n_series: int, step: float, limit: float, block: int
) -> tuple[npt.NDArray[np.int64], FloatArray]:
    """Series that start at 0 and grow by ``rng.random() * step`` while ``<= limit``.

    Series ``s`` takes increments from row ``s`` of ``(n_series, block)``
    blocks of draws (another block is drawn for all series in the rare case
    one has not passed ``limit`` yet). Returns, in generation order (series
    by series, values increasing), the series index and the value of every
    point.
    """
    cum = np.cumsum(rng.random((n_series, block)) * step, axis=1)
    while n_series and np.any(cum[:, -1] <= limit):
        more = np.cumsum(rng.random((n_series, block)) * step, axis=1)
        cum = np.concatenate([cum, cum[:, -1:] + more], axis=1)
    values = np.concatenate([np.zeros((n_series, 1)), cum], axis=1)
    series, _ = np.nonzero(values <= limit)
    return series.astype(np.int64), values[values <= limit]


# --------------------------------------------------------------- generators


def two_link(
    seed: int = 0,
    degrees: bool = False,
    robot: DHRobot | None = None,
    *,
    torques: bool = False,
    masses: npt.ArrayLike | None = None,
    obstacles: Obstacle | Sequence[Obstacle] = (),
) -> Dataset:
    """The two-link arm's dataset of thesis section 2.2.3.

    For ``theta1 = 0, 3, ..., 357`` degrees, ``theta2`` starts at 0 and grows
    by ``rand * 30`` degrees while it stays ``<= 330``; every ``(theta1,
    theta2)`` is a row, in that order. Each ``theta1`` takes its increments
    from one row of a ``(120, 64)`` block of ``rng.random()`` draws
    (``rng = numpy.random.default_rng(seed)``).

    The expected row count is about 2720 (120 series of 22.7 points on
    average; standard deviation about 30); the thesis's 2736 is one draw.

    Parameters
    ----------
    seed : int, default 0
        Seed of the generator (non-negative).
    degrees : bool, default False
        Record the angles in degrees (as the thesis did) instead of radians.
    robot : DHRobot, optional
        The arm; :class:`stragen.robots.TwoLink` ``(a1=2, a2=1.5)`` by
        default. It needs two joints and ``elbow`` and ``effector``
        landmarks.
    torques : bool, default False
        Append the static gravity torques ``tau1, tau2`` (group
        ``torques``): :meth:`stragen.robots.DHRobot.gravity_torques` with
        point masses at the link midpoints, ``g = 9.81`` and gravity along
        ``-y`` (the arm moves in a vertical plane). With masses in kg, the
        unit is ``N·<robot unit>`` (``N·cm`` for the thesis arm).
    masses : (2,) array_like, optional
        Link masses for the torques (1 each by default); only with
        ``torques=True``.
    obstacles : Obstacle or sequence of Obstacle, default ()
        Workspace obstacles (:mod:`stragen.obstacles`): every generated
        configuration whose links touch one is left out. The other rows are
        unchanged. ``meta`` records the shapes (``"obstacles"``, as
        :meth:`~stragen.obstacles.Obstacle.to_dict`) and how many rows were
        left out (``"in_collision"``).

    Returns
    -------
    Dataset
        Columns ``elbow_x, elbow_y, effector_x, effector_y, theta1, theta2``
        (then ``tau1, tau2`` with ``torques=True``); groups ``elbow``,
        ``effector``, ``angles`` (and ``torques``).

    Raises
    ------
    InvalidParameterError
        A negative or non-integer seed, an unsuitable robot, masses without
        ``torques=True``, or invalid obstacles (a 3-D robot with 2-D shapes).
    ShapeError, NonFiniteError
        Masses of the wrong length or non-finite.
    """
    seed = _check_seed(seed)
    robot = TwoLink() if robot is None else _check_robot(robot, "robot")
    if robot.dof != 2 or not {"elbow", "effector"} <= set(robot.landmarks):
        raise InvalidParameterError(
            "two_link needs a two-joint robot with 'elbow' and 'effector' landmarks, "
            f"got {robot!r} with landmarks {list(robot.landmarks)}"
        )
    torques, masses, shapes = _check_extras(robot, torques, masses, obstacles)
    rng = np.random.default_rng(seed)
    theta1 = np.arange(0.0, 358.0, 3.0)
    series, theta2 = _growing(rng, theta1.size, 30.0, 330.0, block=64)
    q_deg = np.column_stack([theta1[series], theta2])
    removed = 0
    if shapes:
        free = ~collides(robot, np.deg2rad(q_deg), shapes)
        removed = int(free.size - np.count_nonzero(free))
        q_deg = q_deg[free]
    q = np.deg2rad(q_deg)
    columns, groups, units = _layout(robot, degrees)
    width = len(columns)
    if torques:
        _add_torque_layout(robot, columns, groups, units)
    data = np.empty((q_deg.shape[0], len(columns)))
    _fill(robot, q, data[:, :width], degrees)
    if torques:
        data[:, width:] = robot.gravity_torques(q, masses)
    if degrees:
        data[:, groups["angles"]] = q_deg  # the generated degrees, exactly
    meta = {
        "generator": "two_link",
        "seed": seed,
        "degrees": bool(degrees),
        "parameters": {"theta1_step_deg": 3, "theta1_max_deg": 357, "theta2_step_deg": 30, "theta2_max_deg": 330},
        "rows": int(data.shape[0]),
        **_robot_meta(robot),
        **_extras_meta(robot, torques, masses, shapes, removed),
    }
    return Dataset(data, columns, groups, units, meta)


def _puma_candidates(seed: int, dof: int) -> FloatArray:
    """The PUMA dataset's candidate configurations in generation order, degrees."""
    rng = np.random.default_rng(seed)
    theta1 = np.arange(0.0, 321.0, 3.0)
    theta2 = np.arange(0.0, 251.0, 3.0)
    pair1 = np.repeat(theta1, theta2.size)
    pair2 = np.tile(theta2, theta1.size)
    series, theta3 = _growing(rng, pair1.size, 90.0, 270.0, block=16)
    q_deg = np.zeros((series.size, dof))
    q_deg[:, 0] = pair1[series]
    q_deg[:, 1] = pair2[series]
    q_deg[:, 2] = theta3
    return q_deg


def puma560(
    seed: int = 0,
    robot: DHRobot | None = None,
    min_dist: float = 0.15,
    degrees: bool = False,
    *,
    torques: bool = False,
    masses: npt.ArrayLike | None = None,
    obstacles: Obstacle | Sequence[Obstacle] = (),
) -> Dataset:
    """The PUMA 560 dataset of thesis section 2.3.3.

    ``theta1 = 0, 3, ..., 318`` (``<= 320``) and ``theta2 = 0, 3, ..., 249``
    (``<= 250``) degrees; for each pair, ``theta3`` starts at 0 and grows by
    ``rand * 90`` while ``<= 270``; the wrist angles are 0. In that
    generation order, a point is kept only if its effector position
    (x, y, z: the thesis says XY, but the arm is 3-D) lies more than
    ``min_dist`` from every point kept so far
    (:func:`stragen._core.min_dist_filter`, a grid search). Each pair takes
    its ``theta3`` increments from one row of a ``(8988, 16)`` block of
    ``rng.random()`` draws.

    Read literally, this keeps about 16400 points with the thesis robot, not
    the 15257 the thesis prints; this function keeps the literal reading.
    The angles recorded are the joint variables, before joint 3's +90 degree
    offset. The grid is the thesis's whatever the robot's joint limits.

    Parameters
    ----------
    seed : int, default 0
        Seed of the generator (non-negative).
    robot : DHRobot, optional
        :meth:`stragen.robots.Puma560.thesis` by default; any robot with at
        least three revolute joints first and an ``effector`` landmark.
    min_dist : float, default 0.15
        Minimum effector distance between kept points, in the robot's unit.
    degrees : bool, default False
        Record the angles in degrees instead of radians.
    torques : bool, default False
        Append the static gravity torques ``tau1..tau<dof>`` (group
        ``torques``): :meth:`stragen.robots.DHRobot.gravity_torques` with
        point masses at the link midpoints, ``g = 9.81`` and gravity along
        ``-z``. With masses in kg, the unit is ``N·<robot unit>`` (``N·cm``
        for the thesis robot, ``N·m`` for :meth:`~stragen.robots.Puma560.corke`).
    masses : (dof,) array_like, optional
        Link masses for the torques (1 each by default); only with
        ``torques=True``.
    obstacles : Obstacle or sequence of Obstacle, default ()
        3-D workspace obstacles (:class:`~stragen.obstacles.Sphere`,
        :class:`~stragen.obstacles.Box`): candidates whose links touch one
        are removed *before* the min-distance filter, so the filter only
        sees free points (a free point may then be kept where, without the
        obstacles, a colliding neighbour would have shadowed it). ``meta``
        records the shapes and how many candidates collided
        (``"in_collision"``).

    Returns
    -------
    Dataset
        Columns ``elbow_x/y/z, wrist_x/y/z, effector_x/y/z, theta1..theta6``
        (for the PUMA presets; then ``tau1..tau6`` with ``torques=True``);
        groups ``elbow``, ``wrist``, ``effector``, ``angles`` (and
        ``torques``).

    Raises
    ------
    InvalidParameterError
        A bad seed, a negative or non-finite ``min_dist``, an unsuitable
        robot, masses without ``torques=True``, or invalid obstacles (2-D
        shapes with this 3-D robot).
    ShapeError, NonFiniteError
        Masses of the wrong length or non-finite.
    """
    seed = _check_seed(seed)
    robot = Puma560.thesis() if robot is None else _check_robot(robot, "robot")
    if isinstance(min_dist, (bool, np.bool_)) or not isinstance(min_dist, (int, float, np.integer, np.floating)):
        raise InvalidParameterError(f"min_dist must be a number, got {min_dist!r}")
    min_dist = float(min_dist)
    if not math.isfinite(min_dist) or min_dist < 0:
        raise InvalidParameterError(f"min_dist must be a finite number >= 0, got {min_dist}")
    if robot.dof < 3 or robot.joint_types[:3] != ("revolute",) * 3 or "effector" not in robot.landmarks:
        raise InvalidParameterError(
            "puma560 needs a robot whose first three joints are revolute and that has an "
            f"'effector' landmark, got {robot!r}"
        )
    torques, masses, shapes = _check_extras(robot, torques, masses, obstacles)
    q_deg = _puma_candidates(seed, robot.dof)
    candidates = int(q_deg.shape[0])
    removed = 0
    if shapes:
        free = ~collides(robot, np.deg2rad(q_deg), shapes)
        removed = int(free.size - np.count_nonzero(free))
        q_deg = q_deg[free]
    q = np.deg2rad(q_deg)
    effector = robot.locate(q, ["effector"])["effector"]
    keep = _core.min_dist_filter(effector, min_dist)
    columns, groups, units = _layout(robot, degrees)
    width = len(columns)
    if torques:
        _add_torque_layout(robot, columns, groups, units)
    data = np.empty((keep.size, len(columns)))
    _fill(robot, q[keep], data[:, :width], degrees)
    if torques:
        data[:, width:] = robot.gravity_torques(q[keep], masses)
    if degrees:
        data[:, groups["angles"]] = q_deg[keep][:, [i for i, j in enumerate(robot.joint_types) if j == "revolute"]]
    meta = {
        "generator": "puma560",
        "seed": seed,
        "degrees": bool(degrees),
        "parameters": {
            "theta1_step_deg": 3,
            "theta1_max_deg": 320,
            "theta2_step_deg": 3,
            "theta2_max_deg": 250,
            "theta3_step_deg": 90,
            "theta3_max_deg": 270,
            "min_dist": min_dist,
            "candidates": candidates,
        },
        "rows": int(data.shape[0]),
        **_robot_meta(robot),
        **_extras_meta(robot, torques, masses, shapes, removed),
    }
    return Dataset(data, columns, groups, units, meta)


def uniform(
    robot: DHRobot,
    n: int,
    seed: int = 0,
    degrees: bool = False,
    *,
    torques: bool = False,
    masses: npt.ArrayLike | None = None,
    obstacles: Obstacle | Sequence[Obstacle] = (),
) -> Dataset:
    """Random configurations drawn uniformly within the robot's joint limits.

    Each joint variable is ``low + (high - low) * rng.random()`` with
    ``(low, high)`` from :attr:`DHRobot.qlim` (the full circle ``[-pi, pi)``
    for a revolute joint without limits), drawn row by row from
    ``numpy.random.default_rng(seed)``. Rows are computed in blocks of 65536,
    so millions of rows need only the output array and a few megabytes.

    Parameters
    ----------
    robot : DHRobot
        The robot. Prismatic joints need finite limits.
    n : int
        Number of rows (``>= 0``).
    seed : int, default 0
        Seed of the generator (non-negative).
    degrees : bool, default False
        Record revolute joint variables in degrees.
    torques : bool, default False
        Append the static gravity torques ``tau1..tau<dof>`` (group
        ``torques``, unit ``N·<robot unit>`` with masses in kg):
        :meth:`stragen.robots.DHRobot.gravity_torques` with ``g = 9.81``
        and the robot's :attr:`~stragen.robots.DHRobot.default_gravity`
        (``-y`` for a planar arm, ``-z`` otherwise).
    masses : (dof,) array_like, optional
        Link masses for the torques (1 each by default); only with
        ``torques=True``.
    obstacles : Obstacle or sequence of Obstacle, default ()
        Workspace obstacles (:mod:`stragen.obstacles`): the ``n`` draws are
        made as without obstacles and those whose links touch one are left
        out, so the dataset has at most ``n`` rows. ``meta`` records the
        shapes and how many draws collided (``"in_collision"``).

    Returns
    -------
    Dataset
        The robot's landmarks (e.g. ``elbow``, ``wrist``, ``effector``) then
        its joint variables (``theta1...``; ``d<i>`` for prismatic joints, in
        a ``displacements`` group), then ``tau1...`` with ``torques=True``.

    Raises
    ------
    InvalidParameterError
        ``n`` negative or not an integer, a bad seed, a robot that is not a
        DHRobot, a prismatic joint without limits, masses without
        ``torques=True``, or invalid obstacles.
    ShapeError, NonFiniteError
        Masses of the wrong length or non-finite.
    """
    robot = _check_robot(robot, "robot")
    if isinstance(n, (bool, np.bool_)):
        raise InvalidParameterError(f"n must be a non-negative integer, got {n!r}")
    try:
        n = operator.index(n)
    except TypeError:
        raise InvalidParameterError(f"n must be a non-negative integer, got {n!r}") from None
    if n < 0:
        raise InvalidParameterError(f"n must be a non-negative integer, got {n}")
    seed = _check_seed(seed)
    low, high = robot.qlim[:, 0], robot.qlim[:, 1]
    unbounded = np.flatnonzero(~np.isfinite(robot.qlim).all(axis=1))
    if unbounded.size:
        raise InvalidParameterError(
            f"joint {int(unbounded[0]) + 1} has no finite limits; give qlim to sample it uniformly"
        )
    torques, masses, shapes = _check_extras(robot, torques, masses, obstacles)
    rng = np.random.default_rng(seed)
    columns, groups, units = _layout(robot, degrees)
    width = len(columns)
    if torques:
        _add_torque_layout(robot, columns, groups, units)
    data = np.empty((n, len(columns)))
    span = high - low
    rows = 0  # rows written so far (fewer than drawn when obstacles remove some)
    for start in range(0, n, _UNIFORM_BLOCK):
        stop = min(start + _UNIFORM_BLOCK, n)
        q = rng.random((stop - start, robot.dof))
        q *= span
        q += low
        if shapes:
            q = q[~collides(robot, q, shapes)]
        out = data[rows : rows + q.shape[0]]
        _fill(robot, q, out[:, :width], degrees)
        if torques:
            out[:, width:] = robot.gravity_torques(q, masses)
        rows += q.shape[0]
    if rows < n:
        data = data[:rows].copy()
    meta = {
        "generator": "uniform",
        "seed": seed,
        "degrees": bool(degrees),
        "parameters": {"n": n, "qlim": robot.qlim.tolist()},
        "rows": rows,
        **_robot_meta(robot),
        **_extras_meta(robot, torques, masses, shapes, n - rows),
    }
    return Dataset(data, columns, groups, units, meta)
