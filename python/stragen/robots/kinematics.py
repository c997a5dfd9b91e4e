"""A serial arm described by a DH table (:class:`DHRobot`).

The forward kinematics run in the core (``stragen._core.Chain``, the Rust
``robot`` module, see ``docs/robots.md``): batched over configurations, in
parallel, with the GIL released. This module validates and converts, and
derives landmarks and the skeleton from the frames the core returns. Statics
live in :mod:`stragen.robots.statics`, the change of convention in
:mod:`stragen.robots.conventions`.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from stragen import _core, checks
from stragen.exceptions import InvalidParameterError, NonFiniteError, ShapeError
from stragen.robots import conventions, statics
from stragen.robots.links import CONVENTIONS, FULL_CIRCLE, Landmark, Link
from stragen.robots.solves_ik import SolvesIk

__all__ = ["DHRobot", "as_configurations", "core_checked", "BLOCK"]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]


def as_configurations(q: ArrayLike, dof: int, finite: bool = True) -> tuple[FloatArray, bool]:
    """Validate joint variables ``q``; return them as ``(N, dof)`` and whether ``q`` was 1-D.

    ``finite=False`` leaves the finiteness to the caller (see
    :func:`core_checked`).

    Raises
    ------
    ShapeError, NonFiniteError, InvalidParameterError
        ``q`` of the wrong shape or number of joints, non-finite or not numeric.
    """
    try:
        arr = np.asarray(q, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError("q must be a numeric array of joint variables") from None
    single = arr.ndim == 1
    if single:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != dof:
        raise ShapeError(
            f"q must have shape (N, {dof}) or ({dof},) for this {dof}-joint "
            f"robot, got {np.shape(q)}"
        )
    if finite and not np.all(np.isfinite(arr)):
        rows, cols = np.nonzero(~np.isfinite(arr))
        raise NonFiniteError(
            f"q holds a non-finite joint value ({arr[rows[0], cols[0]]}) at row {int(rows[0])}, "
            f"joint {int(cols[0]) + 1}"
        )
    return arr, single


def core_checked(call: Callable[[FloatArray], FloatArray], arr: FloatArray) -> FloatArray:
    """``call(arr)``, a core method that checks ``arr`` is finite, on ``(N, dof)`` configurations.

    The core's check replaces the numpy pass of :func:`as_configurations`
    (one pass over ``q``, not two; docs/design.md, "Robots"); its
    ``NonFiniteError`` is raised again with the message naming the row and
    joint that the other methods give.
    """
    try:
        return call(arr)
    except NonFiniteError:
        as_configurations(arr, arr.shape[1])
        raise


def _transform(value: ArrayLike | None, what: str) -> FloatArray:
    """A validated homogeneous 4x4 transform (identity for None)."""
    if value is None:
        return np.eye(4)
    try:
        t = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{what} must be a 4x4 numeric array") from None
    if t.shape != (4, 4):
        raise ShapeError(f"{what} must be a 4x4 homogeneous transform, got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise NonFiniteError(f"{what} holds NaN or infinite values")
    if not np.array_equal(t[3], [0.0, 0.0, 0.0, 1.0]):
        raise InvalidParameterError(f"{what} must have last row [0, 0, 0, 1], got {t[3].tolist()}")
    r = t[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-9) or np.linalg.det(r) < 0:
        raise InvalidParameterError(f"{what} must have a rotation (orthonormal, det +1) block")
    t.setflags(write=False)
    return t


BLOCK = 8192
"""Configurations per block where only part of the frames is kept
(landmarks, skeleton, statics): bounds the working memory."""


class DHRobot(SolvesIk):
    """A serial arm described by a Denavit-Hartenberg table.

    Parameters
    ----------
    rows : sequence of Link, mapping or sequence
        The table, one row per joint, base to tip (see :meth:`Link.coerce`).
    convention : {"standard", "modified"}, default "standard"
        How the rows are read (see the module docstring).
    base : (4, 4) array_like, optional
        Pose of frame 0 in the world frame (identity by default).
    tool : (4, 4) array_like, optional
        Pose of the effector in the last link frame (identity by default).
    qlim : (dof, 2) array_like, optional
        Joint limits ``(low, high)`` per joint, overriding the links' own
        ``qlim``; ``-inf``/``inf`` mean unbounded.
    name : str, default "robot"
        A name, recorded in datasets' metadata.
    unit : str, default "m"
        The length unit of ``a``, ``d`` and the positions.
    landmarks : mapping of str to Landmark or (frame, point), optional
        Named points that make the dataset columns, in order. An
        ``effector`` landmark (the tool point) is always present and comes
        last unless given explicitly.
    axes : {"xyz", "xy"}, default "xyz"
        The coordinates of the landmarks that datasets record (a planar arm
        records ``x`` and ``y``).
    vmax, amax : float or (dof,) array_like, optional
        Joint velocity and acceleration limits (rad/s and rad/s^2 for a
        revolute joint, unit/s and unit/s^2 for a prismatic one), positive
        and finite; a scalar applies to every joint. They time trajectories
        (:mod:`stragen.timing`). None: unknown (timing then needs them as
        arguments). :meth:`with_limits` gives a copy with other limits.

    Raises
    ------
    InvalidParameterError
        An empty table, an unknown convention or axes, or invalid rows.
    ShapeError
        ``qlim``, ``base``, ``tool``, ``vmax`` or ``amax`` of the wrong shape.
    NonFiniteError
        Non-finite ``base``, ``tool``, ``vmax`` or ``amax``.

    Examples
    --------
    >>> import numpy as np
    >>> from stragen.robots import DHRobot
    >>> arm = DHRobot([(1.0, 0.0, 0.0), (1.0, 0.0, 0.0)])
    >>> arm.fk([0.0, np.pi / 2])[:3, 3].round(12)
    array([1., 1., 0.])
    """

    def __init__(
        self,
        rows: Iterable[Link | Mapping[str, Any] | Sequence[Any]],
        convention: str = "standard",
        base: ArrayLike | None = None,
        tool: ArrayLike | None = None,
        qlim: ArrayLike | None = None,
        name: str = "robot",
        unit: str = "m",
        landmarks: Mapping[str, Landmark | tuple[int, Sequence[float]]] | None = None,
        axes: str = "xyz",
        vmax: ArrayLike | None = None,
        amax: ArrayLike | None = None,
    ) -> None:
        if convention not in CONVENTIONS:
            raise InvalidParameterError(
                f"convention must be one of {CONVENTIONS}, got {convention!r}"
            )
        if isinstance(rows, (str, bytes, Mapping)):
            raise InvalidParameterError("rows must be a sequence of link rows")
        links = tuple(Link.coerce(r) for r in rows)
        if not links:
            raise InvalidParameterError("a robot needs at least one link row")
        if axes not in ("xyz", "xy"):
            raise InvalidParameterError(f"axes must be 'xyz' or 'xy', got {axes!r}")
        self._links = links
        self._convention = convention
        self._base = _transform(base, "base")
        self._tool = _transform(tool, "tool")
        self._name = str(name)
        self._unit = str(unit)
        self._axes = axes
        self._qlim = self._make_qlim(qlim)
        self._landmarks = self._make_landmarks(landmarks)
        self._vmax = None if vmax is None else checks.per_joint("vmax", vmax, len(links))
        self._amax = None if amax is None else checks.per_joint("amax", amax, len(links))
        # The core's chain: it runs the kinematics (and checks the table again).
        self._chain = _core.Chain(
            [(l.a, l.alpha, l.d, l.theta_offset, l.joint) for l in links],
            convention,
            self._base,
            self._tool,
            [(float(lo), float(hi)) for lo, hi in self._qlim],
        )

    # ----------------------------------------------------------------- setup

    def _make_qlim(self, qlim: ArrayLike | None) -> FloatArray:
        dof = len(self._links)
        if qlim is None:
            out = np.empty((dof, 2))
            for i, link in enumerate(self._links):
                if link.qlim is not None:
                    out[i] = link.qlim
                elif link.is_revolute:
                    out[i] = FULL_CIRCLE
                else:
                    out[i] = (-np.inf, np.inf)
        else:
            try:
                out = np.array(qlim, dtype=np.float64)
            except (TypeError, ValueError):
                raise InvalidParameterError("qlim must be a numeric (dof, 2) array") from None
            if out.shape != (dof, 2):
                raise ShapeError(f"qlim must have shape ({dof}, 2), got {out.shape}")
            if np.any(np.isnan(out)):
                raise NonFiniteError("qlim holds NaN")
            bad = np.flatnonzero(out[:, 0] >= out[:, 1])
            if bad.size:
                raise InvalidParameterError(
                    f"qlim must have low < high; joint {int(bad[0]) + 1} has {out[bad[0]].tolist()}"
                )
        out.setflags(write=False)
        return out

    def _make_landmarks(
        self, landmarks: Mapping[str, Landmark | tuple[int, Sequence[float]]] | None
    ) -> dict[str, Landmark]:
        out: dict[str, Landmark] = {}
        for key, value in (landmarks or {}).items():
            if not isinstance(key, str) or not key:
                raise InvalidParameterError(f"landmark names must be non-empty strings, got {key!r}")
            if isinstance(value, Landmark):
                mark = value
            elif isinstance(value, (tuple, list)) and len(value) in (1, 2):
                mark = Landmark(*value)
            else:
                raise InvalidParameterError(
                    f"landmark {key!r} must be a Landmark or (frame, point), got {value!r}"
                )
            if not 0 <= mark.frame <= self.dof:
                raise InvalidParameterError(
                    f"landmark {key!r} is in frame {mark.frame}; frames are 0..{self.dof}"
                )
            out[key] = mark
        if "effector" not in out:
            out["effector"] = Landmark(self.dof, tuple(self._tool[:3, 3]))
        return out

    # ------------------------------------------------------------ properties

    @property
    def links(self) -> tuple[Link, ...]:
        """The table rows, base to tip."""
        return self._links

    @property
    def _planar(self) -> bool:  # type: ignore[override]
        return self._axes == "xy"

    @property
    def dof(self) -> int:
        """Number of joints."""
        return len(self._links)

    @property
    def convention(self) -> str:
        """``"standard"`` or ``"modified"``."""
        return self._convention

    @property
    def base(self) -> FloatArray:
        """Pose of frame 0 in the world frame, (4, 4), read-only."""
        return self._base

    @property
    def tool(self) -> FloatArray:
        """Pose of the effector in the last link frame, (4, 4), read-only."""
        return self._tool

    @property
    def qlim(self) -> FloatArray:
        """Joint limits, ``(dof, 2)`` read-only array of ``(low, high)``.

        A revolute joint without limits has the full circle ``[-pi, pi)``; a
        prismatic joint without limits has ``(-inf, inf)``.
        """
        return self._qlim

    @property
    def vmax(self) -> FloatArray | None:
        """Joint velocity limits, ``(dof,)`` read-only (rad/s for a revolute
        joint), or None when unknown."""
        return self._vmax

    @property
    def amax(self) -> FloatArray | None:
        """Joint acceleration limits, ``(dof,)`` read-only (rad/s^2 for a
        revolute joint), or None when unknown."""
        return self._amax

    def with_limits(self, vmax: ArrayLike | None = None, amax: ArrayLike | None = None) -> DHRobot:
        """A copy of this robot with other joint velocity or acceleration limits.

        Parameters
        ----------
        vmax, amax : float or (dof,) array_like, optional
            The new limits (positive, finite; a scalar applies to every
            joint). A limit left as None keeps this robot's.

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            A limit of the wrong length, NaN or infinite, or ``<= 0``.

        Examples
        --------
        >>> from stragen.robots import TwoLink
        >>> TwoLink().with_limits(vmax=0.5).vmax.tolist()
        [0.5, 0.5]
        """
        out = copy.copy(self)
        if vmax is not None:
            out._vmax = checks.per_joint("vmax", vmax, self.dof)
        if amax is not None:
            out._amax = checks.per_joint("amax", amax, self.dof)
        return out

    @property
    def name(self) -> str:
        """The robot's name."""
        return self._name

    @property
    def unit(self) -> str:
        """Length unit of the table and of every position."""
        return self._unit

    @property
    def axes(self) -> str:
        """Coordinates the datasets record for each landmark: ``"xyz"`` or ``"xy"``."""
        return self._axes

    @property
    def landmarks(self) -> dict[str, Landmark]:
        """Named points (``elbow``, ``wrist``, ``effector``...), in column order."""
        return dict(self._landmarks)

    @property
    def joint_types(self) -> tuple[str, ...]:
        """``"revolute"`` or ``"prismatic"`` for each joint."""
        return tuple(link.joint for link in self._links)

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(name={self._name!r}, dof={self.dof}, "
            f"convention={self._convention!r}, unit={self._unit!r})"
        )

    def table(self) -> list[dict[str, Any]]:
        """The table as a list of dicts (one per row), e.g. for printing."""
        return [
            {
                "a": link.a,
                "alpha": link.alpha,
                "d": link.d,
                "theta_offset": link.theta_offset,
                "joint": link.joint,
                "qlim": tuple(float(v) for v in self._qlim[i]),
            }
            for i, link in enumerate(self._links)
        ]

    # ------------------------------------------------------------ kinematics

    def _check_q(self, q: ArrayLike) -> tuple[FloatArray, bool]:
        return as_configurations(q, self.dof)

    def _blocks(self, n: int) -> Iterator[slice]:
        """Row slices of at most ``BLOCK`` configurations covering ``0..n``."""
        for start in range(0, n, BLOCK):
            yield slice(start, min(start + BLOCK, n))

    def frames(self, q: ArrayLike) -> FloatArray:
        """Poses of every frame, base to last link.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables (radians for revolute joints).

        Returns
        -------
        ndarray, (N, dof + 1, 4, 4) or (dof + 1, 4, 4)
            ``frames[:, 0]`` is the base pose, ``frames[:, i]`` is
            ``base @ A_1 @ ... @ A_i``. The tool is not applied:
            ``fk(q) == frames(q)[:, -1] @ tool``.

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            ``q`` of the wrong shape or number of joints, non-finite or not
            numeric.
        """
        arr, single = as_configurations(q, self.dof, finite=False)
        out = core_checked(self._chain.frames, arr)
        return out[0] if single else out

    def fk(self, q: ArrayLike) -> FloatArray:
        """Effector pose, ``base @ A_1 @ ... @ A_n @ tool``.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables (radians for revolute joints).

        Returns
        -------
        ndarray, (N, 4, 4) or (4, 4)
            Homogeneous transforms of the effector in the world frame.

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            ``q`` of the wrong shape or number of joints, non-finite or not
            numeric.

        Notes
        -----
        ``q`` is read in place, in parallel, with the GIL released: do not
        write to it from another thread during the call.
        """
        arr, single = as_configurations(q, self.dof, finite=False)
        out = core_checked(self._chain.fk, arr)
        return out[0] if single else out

    def joint_positions(self, q: ArrayLike) -> FloatArray:
        """Origins of every frame, base to last link.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables.

        Returns
        -------
        ndarray, (N, dof + 1, 3) or (dof + 1, 3)
            ``frames(q)[..., :3, 3]``. Frame origins depend on the
            convention; the landmarks (:meth:`locate`) do not.

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            As :meth:`fk`.
        """
        arr, single = self._check_q(q)
        out = np.empty((arr.shape[0], self.dof + 1, 3))
        for rows in self._blocks(arr.shape[0]):
            out[rows] = self._chain.frames(arr[rows])[:, :, :3, 3]
        return out[0] if single else out

    def locate(self, q: ArrayLike, names: Sequence[str] | None = None) -> dict[str, FloatArray]:
        """World positions of named landmarks.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables.
        names : sequence of str, optional
            Landmarks to locate (all, in order, by default).

        Returns
        -------
        dict of str to ndarray
            Each value is ``(N, 3)`` (or ``(3,)`` for a 1-D ``q``).

        Raises
        ------
        InvalidParameterError
            An unknown landmark name.
        ShapeError, NonFiniteError
            As :meth:`fk`.
        """
        arr, single = self._check_q(q)
        names = self._landmark_names(names)
        out = {k: np.empty((arr.shape[0], 3)) for k in names}
        for rows in self._blocks(arr.shape[0]):
            for k, pos in self._locate_block(arr[rows], names).items():
                out[k][rows] = pos.T
        return {k: (v[0] if single else v) for k, v in out.items()}

    def _landmark_names(self, names: Sequence[str] | None) -> list[str]:
        if names is None:
            return list(self._landmarks)
        if isinstance(names, str):
            names = [names]
        unknown = [k for k in names if k not in self._landmarks]
        if unknown:
            raise InvalidParameterError(
                f"unknown landmark(s) {unknown}; this robot has {list(self._landmarks)}"
            )
        return list(names)

    def _locate_block(self, q: FloatArray, names: Sequence[str]) -> dict[str, FloatArray]:
        """Landmark positions as fresh ``(3, n)`` arrays, for a validated block."""
        by_frame: dict[int, list[str]] = {}
        for k in names:
            by_frame.setdefault(self._landmarks[k].frame, []).append(k)
        out: dict[str, FloatArray] = {}
        last = max(by_frame, default=-1)
        if last < 0:
            return out
        frames = self._chain.frames(q)
        for f in range(last + 1):
            pose = frames[:, f, :3, :]  # (n, 3 rows, 4 columns)
            for k in by_frame.get(f, ()):
                pos = pose[:, :, 3].T.copy()
                for j, c in enumerate(self._landmarks[k].point):
                    if c:
                        pos += pose[:, :, j].T * c
                out[k] = pos
        return {k: out[k] for k in names}

    # -------------------------------------------------- skeleton and statics

    @property
    def default_gravity(self) -> FloatArray:
        """Unit direction of gravity used when none is given, ``(3,)``.

        ``(0, -1, 0)`` for a planar robot (:attr:`axes` ``"xy"``: the arm
        moves in a vertical plane, as the two-link arm does), ``(0, 0, -1)``
        otherwise (the PUMA stands on the x-y plane).
        """
        return np.array([0.0, -1.0, 0.0]) if self._axes == "xy" else np.array([0.0, 0.0, -1.0])

    def _standard_form(self) -> DHRobot:
        """:meth:`to_standard`, computed once and cached."""
        std = self.__dict__.get("_standard_cache")
        if std is None:
            std = self.to_standard()
            self.__dict__["_standard_cache"] = std
        return std

    def _skeleton_block(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Skeleton points ``(dof + 1, 3, n)`` and joint axes ``(dof, 3, n)``
        of a validated block, from the standard-DH form of the robot.

        ``points[k]`` is the origin of standard frame ``k`` for ``k < dof``
        and ``points[dof]`` the tool point; ``axes[k]`` is the z axis of
        standard frame ``k``, the axis of joint ``k + 1``, which passes
        through ``points[k]``.
        """
        std = self._standard_form()
        dof = self.dof
        frames = std._chain.frames(q)  # (n, dof + 1, 4, 4)
        points = np.empty((dof + 1, 3, q.shape[0]))
        points[:dof] = frames[:, :dof, :3, 3].transpose(1, 2, 0)
        axes = frames[:, :dof, :3, 2].transpose(1, 2, 0)
        if np.array_equal(std._tool, np.eye(4)):
            points[dof] = frames[:, dof, :3, 3].T
        else:
            points[dof] = std._chain.fk(q)[:, :3, 3].T
        return points, axes

    def skeleton(self, q: ArrayLike) -> FloatArray:
        """Points of the arm's skeleton, base to tool: the links as segments.

        The skeleton is read from the standard-DH form of the robot
        (:meth:`to_standard`, so both conventions give the same skeleton):
        ``o_0, o_1, ..., o_{dof-1}, t``, where ``o_k`` is the origin of
        standard frame ``k`` (it lies on the axis of joint ``k + 1``) and
        ``t`` is the tool point, the origin of the effector frame
        (``fk(q)[..., :3, 3]``; it equals ``o_dof`` when the tool is the
        identity). Link ``i`` (1-based) is the segment from point ``i - 1``
        to point ``i``: the common normal ``a_i`` and offset ``d_i`` between
        the axes of joints ``i`` and ``i + 1``; the last link runs to the
        tool point. A link with ``a_i = d_i = 0`` (the PUMA's wrist links)
        has zero length: both its points coincide.

        For the presets every landmark lies on the skeleton: the two-link
        arm's points are base, elbow, effector; the thesis PUMA's are base,
        shoulder ``(0, 0, d1)``, elbow (twice), wrist (four times).

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables.

        Returns
        -------
        ndarray, (N, dof + 1, 3) or (dof + 1, 3)
            World positions of the skeleton points.

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            As :meth:`fk`.
        """
        arr, single = self._check_q(q)
        out = np.empty((arr.shape[0], self.dof + 1, 3))
        for rows in self._blocks(arr.shape[0]):
            points, _ = self._skeleton_block(arr[rows])
            out[rows] = points.transpose(2, 0, 1)
        return out[0] if single else out

    def link_midpoints(self, q: ArrayLike) -> FloatArray:
        """Midpoints of the links of :meth:`skeleton`: where the point masses
        of :meth:`gravity_torques` sit.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables.

        Returns
        -------
        ndarray, (N, dof, 3) or (dof, 3)
            ``(skeleton[:, i] + skeleton[:, i + 1]) / 2`` for each link; the
            frame origin itself for a zero-length link.

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            As :meth:`fk`.
        """
        points = self.skeleton(q)
        return 0.5 * (points[..., :-1, :] + points[..., 1:, :])

    def potential_energy(
        self,
        q: ArrayLike,
        masses: ArrayLike | None = None,
        g: float = 9.81,
        gravity: ArrayLike | None = None,
    ) -> FloatArray:
        """Gravitational potential energy of the link masses,
        ``V(q) = -sum_j m_j g_vec . p_j(q)``.

        ``p_j`` are the :meth:`link_midpoints`; ``g_vec`` is ``g`` times the
        unit vector along ``gravity``. :meth:`gravity_torques` is ``dV/dq``.
        Parameters and errors as :meth:`gravity_torques`.

        Returns
        -------
        ndarray, (N,) or numpy.float64
            In ``mass unit * g unit * length unit`` (J for kg, m/s^2 and m).
        """
        arr, single = self._check_q(q)
        m, gvec = statics.loads(self.dof, self.default_gravity, masses, g, gravity)
        out = np.empty(arr.shape[0])
        for rows in self._blocks(arr.shape[0]):
            points, _ = self._skeleton_block(arr[rows])
            out[rows] = statics.potential_block(points, m, gvec)
        return out[0] if single else out

    def gravity_torques(
        self,
        q: ArrayLike,
        masses: ArrayLike | None = None,
        g: float = 9.81,
        gravity: ArrayLike | None = None,
    ) -> FloatArray:
        """Static joint torques (forces) that hold the arm still against gravity.

        Each link ``j`` is a point mass ``m_j`` at its midpoint
        (:meth:`link_midpoints`: halfway between consecutive points of
        :meth:`skeleton`, i.e. between the origins of standard frames
        ``j - 1`` and ``j``, the last link ending at the tool point; a
        zero-length link's mass sits at its frame origin). The result is
        the gravity vector ``G(q) = dV/dq = -J^T F`` of the equations of
        motion, with ``F_j = m_j g_vec`` and ``V`` of
        :meth:`potential_energy`: the torque the motors must apply. For a
        revolute joint ``i`` with axis ``z_{i-1}`` through ``o_{i-1}``
        (standard frames),
        ``tau_i = -z_{i-1} . sum_{j >= i} (p_j - o_{i-1}) x (m_j g_vec)``;
        for a prismatic joint ``tau_i = -z_{i-1} . sum_{j >= i} w_j m_j
        g_vec`` with ``w_j = 1`` for the links beyond joint ``i`` and
        ``w_i = 1/2`` for link ``i`` itself (its segment stretches with the
        joint, so its midpoint moves at half the rate).

        Both conventions give the same torques (the skeleton is taken from
        the standard form); the base transform is applied, gravity is in the
        world frame.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables (radians for revolute joints).
        masses : (dof,) array_like, optional
            Link masses (``>= 0``); 1 for every link by default.
        g : float, default 9.81
            Magnitude of the gravitational acceleration (``>= 0``).
        gravity : (3,) array_like, optional
            Direction of gravity in the world frame (normalised here; its
            length is ignored). :attr:`default_gravity` by default: ``-y``
            for a planar arm, ``-z`` otherwise.

        Returns
        -------
        ndarray, (N, dof) or (dof,)
            Joint torques in ``mass unit * g unit * length unit`` (N·m for
            kg, m/s^2 and a robot in metres; N·cm for the thesis robots,
            whose lengths are in cm); prismatic joints get forces (N).

        Raises
        ------
        ShapeError
            ``q``, ``masses`` or ``gravity`` of the wrong shape.
        NonFiniteError
            Non-finite ``q``, ``masses`` or ``gravity``.
        InvalidParameterError
            Negative masses, a negative or non-finite ``g``, a zero
            ``gravity`` direction, or non-numeric input.

        Examples
        --------
        >>> from stragen.robots import TwoLink
        >>> TwoLink(a1=2.0, a2=1.5).gravity_torques([0.0, 0.0], g=1.0)
        array([3.75, 0.75])
        """
        arr, single = self._check_q(q)
        m, gvec = statics.loads(self.dof, self.default_gravity, masses, g, gravity)
        revolute = [j == "revolute" for j in self.joint_types]
        out = np.empty((arr.shape[0], self.dof))
        for rows in self._blocks(arr.shape[0]):
            points, axes = self._skeleton_block(arr[rows])
            out[rows] = statics.torques_block(points, axes, m, gvec, revolute)
        out += 0.0  # -0.0 -> 0.0
        return out[0] if single else out

    # ------------------------------------------------------ conventions

    def _converted(
        self,
        rows: list[Link],
        convention: str,
        base: FloatArray,
        tool: FloatArray,
        frame_map: list[FloatArray],
    ) -> DHRobot:
        """A robot with another table, where old frame k = new frame k @ frame_map[k]."""
        landmarks = {}
        for key, mark in self._landmarks.items():
            point = frame_map[mark.frame] @ np.array([*mark.point, 1.0])
            landmarks[key] = Landmark(mark.frame, tuple(point[:3]))
        return DHRobot(
            rows,
            convention=convention,
            base=base,
            tool=tool,
            qlim=self._qlim,
            name=self._name,
            unit=self._unit,
            landmarks=landmarks,
            axes=self._axes,
            vmax=self._vmax,
            amax=self._amax,
        )

    def to_modified(self) -> DHRobot:
        """The equivalent table in the modified (Craig) convention.

        Returns
        -------
        DHRobot
            Row ``i`` carries ``(a_{i-1}, alpha_{i-1}, d_i, theta_offset_i)``
            (``a_0 = alpha_0 = 0``); the last ``Tx(a_n) Rx(alpha_n)`` moves into
            the tool. The effector pose and every landmark position are the
            same for every ``q``; the frames differ by fixed transforms
            (standard frame i = modified frame i @ ``Tx(a_i) Rx(alpha_i)``).
            A modified robot is returned unchanged.
        """
        if self._convention == "modified":
            return self
        if self._convention == "modified":
            return self
        rows, tool, frame_map = conventions.to_modified(self._links, self._tool)
        return self._converted(rows, "modified", self._base, tool, frame_map)

    def to_standard(self) -> DHRobot:
        """The equivalent table in the standard convention.

        Returns
        -------
        DHRobot
            Row ``i`` carries ``(a_i, alpha_i, d_i, theta_offset_i)`` where
            ``a_i, alpha_i`` come from modified row ``i + 1`` (0 for the last
            row); the first row's ``Rx(alpha_0) Tx(a_0)`` moves into the base.
            Effector pose and landmarks are unchanged. A standard robot is
            returned unchanged.
        """
        if self._convention == "standard":
            return self
        if self._convention == "standard":
            return self
        rows, base, frame_map = conventions.to_standard(self._links, self._base)
        return self._converted(rows, "standard", base, self._tool, frame_map)

    def with_convention(self, convention: str) -> DHRobot:
        """This robot in ``convention`` (``"standard"`` or ``"modified"``).

        Raises
        ------
        InvalidParameterError
            An unknown convention.
        """
        if convention == "standard":
            return self.to_standard()
        if convention == "modified":
            return self.to_modified()
        raise InvalidParameterError(f"convention must be one of {CONVENTIONS}, got {convention!r}")

