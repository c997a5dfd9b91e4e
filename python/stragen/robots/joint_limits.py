"""Per-robot joint limits files: the acceleration limits a URDF lacks.

A URDF gives each joint a position range and a velocity limit but no
acceleration limit, which timing needs (``docs/robots.md``, "Joint
limits files"). A limits file is a small TOML file with MoveIt's
``joint_limits.yaml`` key names, so a MoveIt configuration translates line
for line::

    robot = "panda"                  # optional: the URDF's robot name
    source = "Franka's datasheet"    # optional: where the figures come from

    [joint_limits.panda_joint1]
    max_velocity = 2.175             # rad/s (m/s for a prismatic joint)
    max_acceleration = 15.0          # rad/s^2 (m/s^2)

Each entry is optional: ``max_velocity`` overrides the URDF's velocity limit,
and a joint without ``max_acceleration`` gets :data:`DEFAULT_AMAX`, the
default MoveIt's time parameterisation applies when a joint has none.
stragen ships files for the arms of ``pybullet_data`` (:data:`SHIPPED`),
found by the URDF's robot name and joint names.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from stragen.exceptions import FileFormatError, InvalidParameterError

__all__ = ["DEFAULT_AMAX", "JointLimits", "read_limits", "shipped_limits", "SHIPPED"]

DEFAULT_AMAX = 1.0
"""Acceleration limit (rad/s^2, m/s^2) of a joint no limits file covers:
MoveIt's default for joints without one."""

SHIPPED = Path(__file__).with_name("limits")
"""The folder of the limits files stragen ships, one per robot name."""

_KEYS = {"robot", "source", "joint_limits"}
_JOINT_KEYS = {"max_velocity", "max_acceleration"}


@dataclass(frozen=True)
class JointLimits:
    """What a limits file gives: per joint name, a velocity and an
    acceleration limit (either may be absent); ``path`` None stands for no
    file."""

    path: Path | None
    robot: str | None
    source: str | None
    max_velocity: dict[str, float]
    max_acceleration: dict[str, float]


def _positive(file: Path, joint: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidParameterError(f"{file}: joint_limits.{joint}.{key} must be a number, got {value!r}")
    if not math.isfinite(value) or value <= 0:
        raise InvalidParameterError(f"{file}: joint_limits.{joint}.{key} must be positive and finite, got {value!r}")
    return float(value)


def read_limits(path: str | Path, robot: str, joints: Sequence[str], ignored: Sequence[str] = ()) -> JointLimits:
    """Read a limits file for the robot named ``robot`` with joint variables
    ``joints``.

    Parameters
    ----------
    path : str or Path
        The TOML file (format in the module docstring).
    robot : str
        The URDF's robot name; a file whose ``robot`` differs is refused.
    joints : sequence of str
        The robot's joint variables.
    ignored : sequence of str
        Other joints of the URDF the file may list (frozen joints: a MoveIt
        file lists the fingers too); their entries are checked and dropped.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    FileFormatError
        Not UTF-8 TOML.
    InvalidParameterError
        Unknown keys, another robot's file, an unknown joint, or a limit that
        is not a positive finite number; each names the file and the entry.
    """
    file = Path(path)
    return _limits_from(_parse(file), file, robot, joints, ignored)


def _parse(file: Path) -> dict[str, Any]:
    """The TOML table of a limits file."""
    try:
        return tomllib.loads(file.read_bytes().decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise FileFormatError(f"corrupt limits file {file}: {exc}") from None


def _limits_from(
    raw: dict[str, Any], file: Path, robot: str, joints: Sequence[str], ignored: Sequence[str]
) -> JointLimits:
    """What :func:`read_limits` reads from ``file``'s table ``raw``."""
    unknown = sorted(set(raw) - _KEYS)
    if unknown:
        raise InvalidParameterError(f"{file}: unknown keys {unknown}; a limits file has {sorted(_KEYS)}")
    for key in ("robot", "source"):
        if key in raw and not isinstance(raw[key], str):
            raise InvalidParameterError(f"{file}: {key} must be a string, got {raw[key]!r}")
    if raw.get("robot", robot) != robot:
        raise InvalidParameterError(f"{file} is a limits file for robot {raw['robot']!r}, not {robot!r}")
    table = raw.get("joint_limits", {})
    if not isinstance(table, dict):
        raise InvalidParameterError(f"{file}: joint_limits must be a table of joints")
    velocity: dict[str, float] = {}
    acceleration: dict[str, float] = {}
    for joint, entry in table.items():
        if joint not in joints and joint not in ignored:
            raise InvalidParameterError(
                f"{file}: joint_limits.{joint} is not a joint of {robot!r}; its joints are {list(joints)}"
            )
        if not isinstance(entry, dict):
            raise InvalidParameterError(f"{file}: joint_limits.{joint} must be a table")
        bad = sorted(set(entry) - _JOINT_KEYS)
        if bad:
            raise InvalidParameterError(f"{file}: joint_limits.{joint} has unknown keys {bad}; allowed: {sorted(_JOINT_KEYS)}")
        values = {key: _positive(file, joint, key, value) for key, value in entry.items()}
        if joint in joints:
            if "max_velocity" in values:
                velocity[joint] = values["max_velocity"]
            if "max_acceleration" in values:
                acceleration[joint] = values["max_acceleration"]
    return JointLimits(file, raw.get("robot"), raw.get("source"), velocity, acceleration)


def shipped_limits(robot: str, joints: Sequence[str], ignored: Sequence[str] = ()) -> JointLimits | None:
    """The shipped limits file for ``robot`` (``SHIPPED / f"{robot}.toml"``)
    when there is one and it lists only joints of this robot (another robot
    of the same name is not matched); else None."""
    file = SHIPPED / f"{robot}.toml"
    if not file.is_file():
        return None
    raw = _parse(file)
    if not set(raw.get("joint_limits", {})) <= set(joints) | set(ignored):
        return None
    return _limits_from(raw, file, robot, joints, ignored)
