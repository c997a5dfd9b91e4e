"""A robot described by a URDF file (:class:`UrdfRobot`).

The file is read and validated, and the forward kinematics run, in the core
(``stragen._core.UrdfChain``, the Rust ``robot::urdf`` and ``robot::tree``
modules, see ``docs/robots.md``, "URDF chains"): batched over
configurations, in parallel, with the GIL released. This module validates
Python inputs and derives landmarks from the frames the core returns.

A URDF robot has the surface the rest of the package uses where it applies
(``dof``, ``qlim``, ``vmax``, ``fk``, ``frames``, ``locate``, landmarks, the
Jacobian and inverse kinematics, :meth:`UrdfRobot.jacobian` and
:meth:`UrdfRobot.ik`) and makes joint-space datasets
(:func:`stragen.datasets.uniform`). Its collision geometry is the URDF's
collision elements (``stragen._core.RobotBody``: primitives, and one convex
hull per mesh part): :meth:`UrdfRobot.collides` and
:meth:`UrdfRobot.clearance` check it against itself (the link pairs not
disabled, :attr:`UrdfRobot.disabled_pairs`, read from an SRDF or found by
sampling) and against a scene. Its acceleration limits, which URDF files
lack, come from a limits file (:mod:`stragen.robots.joint_limits`).
"""

from __future__ import annotations

import copy
import os
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from stragen import _core, checks
from stragen.exceptions import FileFormatError, InvalidParameterError
from stragen.robots.joint_limits import DEFAULT_AMAX, JointLimits, read_limits, shipped_limits
from stragen.robots.kinematics import BLOCK, as_configurations, core_checked
from stragen.robots.links import Landmark
from stragen.robots.solves_ik import SolvesIk

__all__ = ["UrdfRobot", "NO_LINK_GEOMETRY"]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

NO_LINK_GEOMETRY = (
    "this needs the capsule link geometry of a DH robot, which URDF robots do not have; they check "
    "collisions with their own geometry (robot.collides, stragen.obstacles.collides and path_collisions, "
    "stragen.datasets.babble, stragen.motion.MotionPlanner)"
)
"""Why a URDF robot is refused where capsule link geometry is needed."""


def _read_text(file: Path) -> str:
    raw = file.read_bytes()
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FileFormatError(f"corrupt or unsupported file: {file} is not UTF-8 text ({exc})") from None


class UrdfRobot(SolvesIk):
    """A robot arm read from a URDF file, between a base and a tip link.

    The chain's joint variables are the moving joints on the path from
    ``base`` to ``tip`` that mimic no other joint, base to tip
    (:attr:`joint_names`). Joints off that path (a gripper's fingers) are
    frozen, at 0 clamped into their limits unless ``frozen`` sets them;
    their links still have frames. Mimic joints follow their joint
    (``multiplier * value + offset``). Every pose is in the base link's
    frame.

    Parameters
    ----------
    path : str or os.PathLike
        The URDF file. Mesh paths (``package://`` and relative) resolve
        against its folder (:attr:`meshes`; they are not read yet).
    base : str, optional
        The base link; the file's root link by default.
    tip : str, optional
        The tip link, whose pose :meth:`fk` returns; by default the only
        leaf below the base (a robot with several, such as a gripper's
        fingers, needs it).
    frozen : mapping of str to float, optional
        Values of joints off the path (joint name to value, within the
        joint's limits).
    landmarks : mapping of str to str or (str, (3,) float), optional
        Named points for datasets: a link name (its frame's origin) or a
        link name and a point in that link's frame. ``effector``, the tip's
        origin, is always present and comes last unless given.
    name : str, optional
        A name, recorded in datasets' metadata; the URDF's robot name by
        default.
    srdf : str or os.PathLike, optional
        An SRDF file whose ``disable_collisions`` pairs the self-collision
        check skips; without one, they are found by sampling on first use
        (:meth:`compute_disabled_pairs`, 10 000 samples, seed 0).
    limits : str or os.PathLike, optional
        A joint limits file (TOML, MoveIt's key names; see
        :mod:`stragen.robots.joint_limits`): velocity limits that override
        the URDF's and the acceleration limits it lacks. By default the file
        stragen ships for the URDF's robot name, when its joints match (the
        Panda's and the iiwa's of ``pybullet_data``). A joint no file gives
        an acceleration limit gets
        :data:`~stragen.robots.joint_limits.DEFAULT_AMAX` (1 rad/s^2).

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    FileFormatError
        The file is not UTF-8 text or not a URDF robot.
    InvalidParameterError
        What the core refuses, naming the file and the element: an unknown
        base or tip, a tip not below the base, a loop, a floating or planar
        joint, NaN values, limits with ``lower > upper``, a mimic of an
        unknown joint, a frozen value for a joint that is not off the path
        or outside its limits; unknown landmark links; and a limits file
        with unknown keys or joints, another robot's name, or a limit that
        is not positive and finite (naming the file and the entry).

    Examples
    --------
    >>> import pybullet_data  # doctest: +SKIP
    >>> panda = UrdfRobot(pybullet_data.getDataPath() + "/franka_panda/panda.urdf",
    ...                   tip="panda_hand")  # doctest: +SKIP
    >>> panda.dof, panda.joint_names[0]  # doctest: +SKIP
    (7, 'panda_joint1')
    """

    axes = "xyz"
    """Coordinates the datasets record for each landmark."""

    unit = "m"
    """Length unit of URDF files (and of every position)."""

    def __init__(
        self,
        path: str | os.PathLike[str],
        base: str | None = None,
        tip: str | None = None,
        frozen: Mapping[str, float] | None = None,
        landmarks: Mapping[str, str | tuple[str, Sequence[float]]] | None = None,
        name: str | None = None,
        srdf: str | os.PathLike[str] | None = None,
        limits: str | os.PathLike[str] | None = None,
    ) -> None:
        file = Path(path)
        text = _read_text(file)
        for what, link in (("base", base), ("tip", tip)):
            if link is not None and not isinstance(link, str):
                raise checks.invalid(what, link, "a link name (str) or None")
        if frozen is None:
            frozen = {}
        if not isinstance(frozen, Mapping):
            raise checks.invalid("frozen", frozen, "a mapping of joint names to values")
        values = []
        for joint, value in frozen.items():
            if not isinstance(joint, str):
                raise checks.invalid("frozen", joint, "joint names (str) as keys")
            values.append((joint, checks.real(f"frozen[{joint!r}]", value)))
        self._path = file
        self._chain = _core.UrdfChain(text, str(file.parent), str(file), base, tip, values)
        self._name = self._chain.name if name is None else str(name)
        self._links = tuple(self._chain.link_names)
        self._joint_names = tuple(self._chain.joint_names)
        self._types = tuple(self._chain.joint_types)
        qlim = np.array(self._chain.qlim, dtype=np.float64).reshape(-1, 2)
        qlim.setflags(write=False)
        self._qlim = qlim
        self._effort = self._rates(self._chain.effort)
        self._limits = self._read_limits(limits)
        self._vmax = self._rates(
            [self._limits.max_velocity.get(j, v) for j, v in zip(self._joint_names, self._chain.vmax, strict=True)]
        )
        self._amax: FloatArray | None = self._rates(
            [self._limits.max_acceleration.get(j, DEFAULT_AMAX) for j in self._joint_names]
        )
        self._path_frames = tuple(self._chain.path)
        self._landmarks = self._make_landmarks(landmarks)
        self._body: Any = None  # built on first use: it reads the mesh files
        self._disabled: list[tuple[str, str, str]] | None = None
        if srdf is not None:
            self.read_srdf(srdf)

    def _read_limits(self, limits: str | os.PathLike[str] | None) -> JointLimits:
        robot, ignored = self._chain.name, [j for j, _ in self._chain.frozen]
        if limits is not None:
            return read_limits(limits, robot, self._joint_names, ignored)
        found = shipped_limits(robot, self._joint_names, ignored)
        return found if found is not None else JointLimits(None, None, None, {}, {})

    @staticmethod
    def _rates(values: list[float | None]) -> FloatArray | None:
        """A read-only array of limits, or None when any is unknown."""
        if any(v is None for v in values):
            return None
        arr = np.array(values, dtype=np.float64)
        arr.setflags(write=False)
        return arr

    def _make_landmarks(self, landmarks: Mapping[str, Any] | None) -> dict[str, Landmark]:
        if landmarks is not None and not isinstance(landmarks, Mapping):
            raise checks.invalid("landmarks", landmarks, "a mapping of names to link names or (link, point)")
        out: dict[str, Landmark] = {}
        for key, value in (landmarks or {}).items():
            if not isinstance(key, str) or not key:
                raise InvalidParameterError(f"landmark names must be non-empty strings, got {key!r}")
            if isinstance(value, str):
                link, point = value, (0.0, 0.0, 0.0)
            elif isinstance(value, (tuple, list)) and len(value) == 2 and isinstance(value[0], str):
                link, point = value
            else:
                raise InvalidParameterError(
                    f"landmark {key!r} must be a link name or (link name, point), got {value!r}"
                )
            out[key] = Landmark(self.frame_index(link), point)
        if "effector" not in out:
            out["effector"] = Landmark(self._path_frames[-1])
        return out

    # ------------------------------------------------------------ properties

    @property
    def name(self) -> str:
        """The robot's name."""
        return self._name

    @property
    def path(self) -> Path:
        """The URDF file."""
        return self._path

    #: A URDF robot moves in 3-D.
    _planar = False

    @property
    def dof(self) -> int:
        """Number of joint variables."""
        return len(self._joint_names)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The URDF joint of each variable, base to tip."""
        return self._joint_names

    @property
    def joint_types(self) -> tuple[str, ...]:
        """``"revolute"`` or ``"prismatic"`` for each variable (a continuous
        joint is revolute, with the full circle as limits)."""
        return tuple("prismatic" if t == "prismatic" else "revolute" for t in self._types)

    @property
    def urdf_joint_types(self) -> tuple[str, ...]:
        """``"revolute"``, ``"continuous"`` or ``"prismatic"``: each
        variable's type as the URDF gives it."""
        return self._types

    @property
    def qlim(self) -> FloatArray:
        """Joint limits, ``(dof, 2)`` read-only: the URDF's, ``[-pi, pi)``
        for a continuous joint."""
        return self._qlim

    @property
    def vmax(self) -> FloatArray | None:
        """Joint velocity limits, ``(dof,)`` read-only (rad/s, m/s): the
        limits file's where it gives one, else the URDF's; None when a joint
        has neither (a URDF velocity of 0 is none)."""
        return self._vmax

    @property
    def amax(self) -> FloatArray | None:
        """Joint acceleration limits, ``(dof,)`` read-only (rad/s^2, m/s^2):
        the limits file's where it gives one, else
        :data:`~stragen.robots.joint_limits.DEFAULT_AMAX`."""
        return self._amax

    @property
    def limits_file(self) -> Path | None:
        """The joint limits file read (given, or shipped with stragen), or
        None when none applied."""
        return self._limits.path

    @property
    def effort(self) -> FloatArray | None:
        """The URDF's effort limits, ``(dof,)`` read-only (N m, N), or None
        when a joint has none (or 0)."""
        return self._effort

    def with_limits(self, vmax: ArrayLike | None = None, amax: ArrayLike | None = None) -> UrdfRobot:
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
        """
        out = copy.copy(self)
        if vmax is not None:
            out._vmax = checks.per_joint("vmax", vmax, self.dof)
        if amax is not None:
            out._amax = checks.per_joint("amax", amax, self.dof)
        return out

    def with_landmarks(self, landmarks: Mapping[str, str | tuple[str, Sequence[float]]]) -> UrdfRobot:
        """A copy of this robot with other landmarks (as the constructor's
        ``landmarks``: ``effector`` is added last unless given). The copy
        shares the chain and the collision geometry (and its disabled pairs).

        Raises
        ------
        InvalidParameterError
            As the constructor: unknown links, malformed landmarks.
        """
        out = copy.copy(self)
        out._landmarks = self._make_landmarks(landmarks)
        return out

    @property
    def link_names(self) -> tuple[str, ...]:
        """The link of each frame of :meth:`frames`: the links below the
        base, depth first, children in the file's order of their joints."""
        return self._links

    @property
    def chain_links(self) -> tuple[str, ...]:
        """The links from the base to the tip."""
        return tuple(self._links[k] for k in self._path_frames)

    @property
    def base(self) -> str:
        """The base link."""
        return self._links[0]

    @property
    def tip(self) -> str:
        """The tip link."""
        return self._links[self._path_frames[-1]]

    @property
    def parents(self) -> tuple[int | None, ...]:
        """The parent frame of each frame (None for the base)."""
        return tuple(self._chain.parents)

    @property
    def frozen(self) -> dict[str, float]:
        """The frozen joints below the base and their values."""
        return dict(self._chain.frozen)

    @property
    def meshes(self) -> dict[str, list[Path]]:
        """The resolved collision mesh files of each link that has some (the
        files need not exist: meshes are not read yet)."""
        return {
            link: [Path(m[1]) for m in ms] for link, ms in zip(self._links, self._chain.meshes, strict=True) if ms
        }

    @property
    def landmarks(self) -> dict[str, Landmark]:
        """Named points (frame index into :attr:`link_names`, point), in column order."""
        return dict(self._landmarks)

    def frame_index(self, link: str) -> int:
        """The index of ``link`` in :attr:`link_names`.

        Raises
        ------
        InvalidParameterError
            A link that is not below the base.
        """
        try:
            return self._links.index(link)
        except ValueError:
            raise InvalidParameterError(
                f"link {link!r} is not a link of {self._name!r} below its base; links: {list(self._links)}"
            ) from None

    def table(self) -> list[dict[str, Any]]:
        """The joint variables as a list of dicts (name, type, limits, rates:
        the robot's, limits file included)."""
        vmax = self._chain.vmax if self._vmax is None else self._vmax.tolist()
        amax = [None] * self.dof if self._amax is None else self._amax.tolist()
        effort = self._chain.effort
        return [
            {
                "joint": name,
                "type": kind,
                "qlim": tuple(float(v) for v in self._qlim[i]),
                "vmax": vmax[i],
                "amax": amax[i],
                "effort": effort[i],
            }
            for i, (name, kind) in enumerate(zip(self._joint_names, self._types, strict=True))
        ]

    def __repr__(self) -> str:
        return f"UrdfRobot(name={self._name!r}, dof={self.dof}, base={self.base!r}, tip={self.tip!r})"

    # ------------------------------------------------------------ kinematics

    def _check_q(self, q: ArrayLike) -> tuple[FloatArray, bool]:
        return as_configurations(q, self.dof)

    def frames(self, q: ArrayLike) -> FloatArray:
        """Poses of every link frame, in the base link's frame.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables (radians for revolute joints, metres for
            prismatic ones).

        Returns
        -------
        ndarray, (N, n_links, 4, 4) or (n_links, 4, 4)
            One pose per link of :attr:`link_names` (the URDF link frames,
            not the inertial frames); ``frames[:, 0]`` is the identity.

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
        """Pose of the tip link, in the base link's frame.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables.

        Returns
        -------
        ndarray, (N, 4, 4) or (4, 4)

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            As :meth:`frames`.
        """
        arr, single = as_configurations(q, self.dof, finite=False)
        out = core_checked(self._chain.fk, arr)
        return out[0] if single else out

    def _blocks(self, n: int) -> Iterator[slice]:
        for start in range(0, n, BLOCK):
            yield slice(start, min(start + BLOCK, n))

    def locate(self, q: ArrayLike, names: Sequence[str] | None = None) -> dict[str, FloatArray]:
        """Positions of named landmarks, in the base link's frame.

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
            As :meth:`frames`.
        """
        arr, single = self._check_q(q)
        if names is None:
            names = list(self._landmarks)
        elif isinstance(names, str):
            names = [names]
        unknown = [k for k in names if k not in self._landmarks]
        if unknown:
            raise InvalidParameterError(f"unknown landmark(s) {unknown}; this robot has {list(self._landmarks)}")
        out = {k: np.empty((arr.shape[0], 3)) for k in names}
        only_tip = all(self._landmarks[k].frame == self._path_frames[-1] for k in names)
        for rows in self._blocks(arr.shape[0]):
            if only_tip:
                poses = self._chain.fk(arr[rows])[:, None]
                index = {self._path_frames[-1]: 0}
            else:
                poses = self._chain.frames(arr[rows])
                index = {f: f for f in range(len(self._links))}
            for k in names:
                mark = self._landmarks[k]
                pose = poses[:, index[mark.frame]]
                out[k][rows] = pose[:, :3, 3] + pose[:, :3, :3] @ np.asarray(mark.point)
        return {k: (v[0] if single else v) for k, v in out.items()}


    # ------------------------------------------------------------- collision

    def _collision_body(self) -> Any:
        """The core's collision body, built on first use (reading the meshes)."""
        if self._body is None:
            body = _core.RobotBody(self._chain)
            if self._disabled is None:
                self._disabled = [tuple(p) for p in body.compute_disabled(10_000, 0, 0.95)]  # type: ignore[misc]
            self._body = body.with_disabled(self._disabled)
        return self._body

    @property
    def disabled_pairs(self) -> tuple[tuple[str, str, str], ...]:
        """The link pairs the self-collision check skips, ``(link1, link2,
        reason)``: from the SRDF given, set with :meth:`set_disabled_pairs`,
        or found by :meth:`compute_disabled_pairs` (10 000 samples, seed 0,
        on first use)."""
        self._collision_body()
        assert self._disabled is not None
        return tuple(self._disabled)

    @property
    def collision_pairs(self) -> tuple[tuple[str, str], ...]:
        """The link pairs the self-collision check tests (every pair of links
        with geometry, less :attr:`disabled_pairs`)."""
        body = self._collision_body()
        return tuple((self._links[int(i)], self._links[int(j)]) for i, j in body.pairs)

    def set_disabled_pairs(self, pairs: Sequence[Sequence[str]]) -> None:
        """Replaces the disabled pairs.

        Parameters
        ----------
        pairs : sequence of (link1, link2) or (link1, link2, reason)
            Link names of this robot's :attr:`link_names`.

        Raises
        ------
        InvalidParameterError
            A pair that is not 2 or 3 strings, an unknown link, a link paired
            with itself.
        """
        out: list[tuple[str, str, str]] = []
        for k, pair in enumerate(pairs):
            items = tuple(pair) if isinstance(pair, (tuple, list)) else ()
            if len(items) not in (2, 3) or not all(isinstance(v, str) for v in items):
                raise InvalidParameterError(
                    f"disabled pair {k} must be (link1, link2) or (link1, link2, reason) strings, got {pair!r}"
                )
            out.append((items[0], items[1], items[2] if len(items) == 3 else "User"))
        body = self._body if self._body is not None else _core.RobotBody(self._chain)
        self._body = body.with_disabled(out)
        self._disabled = out

    def compute_disabled_pairs(
        self, samples: int = 10_000, seed: int = 0, always_fraction: float = 0.95
    ) -> tuple[tuple[str, str, str], ...]:
        """Finds the pairs to skip by sampling, as MoveIt's setup assistant
        does, and makes them this robot's :attr:`disabled_pairs`.

        Adjacent links (joined by a joint, or through links without
        geometry), pairs in collision at the default configuration (each
        joint at 0, or mid-range when 0 is outside its limits), pairs in
        collision in at least ``always_fraction`` of ``samples`` random
        configurations, and pairs never in collision in them
        (``docs/robots.md``, "Disabled pairs"). Same seed, same list.

        Parameters
        ----------
        samples : int, default 10000
            Random configurations, uniform within the limits.
        seed : int, default 0
            Seed of the generator.
        always_fraction : float, default 0.95
            In ``(0, 1]``.

        Returns
        -------
        tuple of (link1, link2, reason)

        Raises
        ------
        InvalidParameterError
            ``samples < 1``, a seed that is not a non-negative integer, a
            fraction outside ``(0, 1]``; a mesh that cannot be read.
        """
        samples = checks.integer("samples", samples, low=1)
        seed = checks.integer("seed", seed, low=0)
        fraction = checks.real("always_fraction", always_fraction, low=0.0, strict=True)
        body = self._body if self._body is not None else _core.RobotBody(self._chain)
        pairs = [tuple(p) for p in body.compute_disabled(samples, seed, fraction)]
        self._body = body.with_disabled(pairs)
        self._disabled = pairs  # type: ignore[assignment]
        return self.disabled_pairs

    def read_srdf(self, path: str | os.PathLike[str]) -> None:
        """Makes the ``disable_collisions`` pairs of an SRDF file this
        robot's :attr:`disabled_pairs` (other SRDF elements are ignored).

        Raises
        ------
        FileNotFoundError
            ``path`` does not exist.
        FileFormatError
            Not UTF-8, not XML, or no ``<robot>`` root.
        InvalidParameterError
            An element without ``link1``/``link2`` or naming a link this
            robot does not have (the message names the file and element).
        """
        file = Path(path)
        pairs = _core.RobotBody.read_srdf(_read_text(file), str(file))
        try:
            self.set_disabled_pairs(pairs)
        except InvalidParameterError as exc:
            raise InvalidParameterError(f"SRDF file {file}: {exc}") from None

    def write_srdf(self, path: str | os.PathLike[str]) -> None:
        """Writes :attr:`disabled_pairs` as an SRDF file (``<robot name=...>``
        with one ``disable_collisions`` element per pair)."""
        Path(path).write_text(self._collision_body().srdf(), encoding="utf-8")

    def _scene(self, scene: Any) -> Any:
        from stragen.obstacles import as_scene

        return as_scene(scene)._core()

    def collides(self, q: ArrayLike, scene: Any = None) -> Any:
        """Whether configurations collide: two links not disabled touch or
        overlap, or a link comes within the scene's padding of a shape.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
            Joint variables.
        scene : stragen.obstacles.Scene, Obstacle or iterable of Obstacle, optional
            Obstacles (None: self-collision only).

        Returns
        -------
        ndarray of bool, (N,) or numpy.bool_

        Raises
        ------
        ShapeError, NonFiniteError, InvalidParameterError
            As :meth:`frames`; a planar shape; a mesh that cannot be read.
        """
        arr, single = self._check_q(q)
        out = self._collision_body().collides(arr, self._scene(scene))
        return out[0] if single else out

    def clearance(self, q: ArrayLike, scene: Any = None, signed: bool = True) -> Any:
        """The least signed distance between links not disabled and from the
        links to the scene's shapes (less its padding), per configuration.

        Apart, the Euclidean distance between the convex solids (parry's
        GJK); overlapping, minus the penetration depth (EPA). ``inf`` when
        nothing is checked.

        Parameters
        ----------
        q : (N, dof) or (dof,) array_like
        scene : optional
            As :meth:`collides`.
        signed : bool, default True
            False clips overlaps to 0.

        Returns
        -------
        ndarray, (N,) or numpy.float64
            Metres.
        """
        arr, single = self._check_q(q)
        out = self._collision_body().clearance(arr, self._scene(scene), bool(signed))
        return out[0] if single else out

    def self_collides(self, q: ArrayLike) -> Any:
        """Whether two links not disabled touch or overlap (no scene)."""
        return self.collides(q, None)

    def self_clearance(self, q: ArrayLike) -> Any:
        """The least signed distance between links not disabled (no scene)."""
        return self.clearance(q, None)

    def _standard_form(self) -> Any:
        """URDF robots have no DH form (what the capsule geometry is built from)."""
        raise InvalidParameterError(f"robot {self._name!r} is a URDF robot: {NO_LINK_GEOMETRY}")
