"""Robots from files (:func:`load_robot`): a DH table in JSON or TOML, or a
URDF file."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from stragen import checks
from stragen.exceptions import FileFormatError, InvalidParameterError
from stragen.robots.kinematics import DHRobot
from stragen.robots.urdf import UrdfRobot

__all__ = ["load_robot"]


def load_robot(
    path: str | os.PathLike[str],
    *,
    base: str | None = None,
    tip: str | None = None,
    frozen: Mapping[str, float] | None = None,
    srdf: str | os.PathLike[str] | None = None,
    limits: str | os.PathLike[str] | None = None,
) -> DHRobot | UrdfRobot:
    """A robot from a URDF file, or from a DH table in a JSON or TOML file.

    A ``.urdf`` file gives a :class:`~stragen.robots.UrdfRobot` between
    ``base`` (the root link by default) and ``tip`` (the only leaf below the
    base by default), with the joints off that path frozen at ``frozen``
    (see :class:`~stragen.robots.UrdfRobot`)::

        panda = load_robot("franka_panda/panda.urdf", tip="panda_hand")

    ``srdf`` names an SRDF file whose ``disable_collisions`` pairs the
    robot's self-collision check skips, and ``limits`` a joint limits file
    (acceleration limits; :mod:`stragen.robots.joint_limits`). Any other
    file is a DH table (``base``, ``tip``, ``frozen``, ``srdf`` and
    ``limits`` do not apply to it).

    The file holds ``links`` (a list of tables with ``a``, ``alpha``, ``d`` and
    optionally ``theta_offset``, ``joint`` ("revolute"/"prismatic"),
    ``qlim`` [low, high] and the joint's rate limits ``vmax`` and ``amax``;
    angles in radians unless ``degrees = true``, which also reads a revolute
    joint's ``vmax`` in deg/s and ``amax`` in deg/s^2) and optionally
    ``convention`` ("standard"/"modified"), ``name``, ``unit`` and ``axes``
    ("xyz"/"xy"). ``vmax`` and ``amax`` are given for every link or for
    none (the robot's :attr:`~DHRobot.vmax` is then None)::

        name = "my arm"
        convention = "standard"
        degrees = true
        [[links]]
        a = 0.5
        alpha = 90
        d = 0.3
        [[links]]
        a = 0.4
        alpha = 0
        d = 0
        qlim = [-150, 150]
        vmax = 90     # deg/s here; but then every link needs one
        amax = 180    # deg/s^2

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    FileFormatError
        The file is not UTF-8 text, not valid JSON/TOML (or lacks ``links``),
        or not a URDF robot.
    InvalidParameterError
        For a DH table: unknown keys, ``degrees`` that is not a boolean, a
        link with invalid fields (as :class:`Link`), ``vmax`` or ``amax`` on
        some links only, a rate limit that is not a positive finite number,
        or ``base``, ``tip`` or ``frozen`` given. For a URDF file: as
        :class:`~stragen.robots.UrdfRobot`.
    """
    import json

    file = Path(path)
    if file.suffix.lower() == ".urdf":
        return UrdfRobot(file, base=base, tip=tip, frozen=frozen, srdf=srdf, limits=limits)
    urdf_only = (("base", base), ("tip", tip), ("frozen", frozen), ("srdf", srdf), ("limits", limits))
    given = [k for k, v in urdf_only if v is not None]
    if given:
        raise InvalidParameterError(f"{given} apply to URDF files (.urdf) only, not to the DH table {file}")
    raw = file.read_bytes()
    try:
        text = raw.decode("utf-8")
        if file.suffix.lower() == ".toml":
            import tomllib

            spec = tomllib.loads(text)
        else:
            spec = json.loads(text)
    except (ValueError, UnicodeDecodeError) as exc:
        raise FileFormatError(f"corrupt or unsupported file: {file} is not a valid {file.suffix or 'JSON'} robot file ({exc})") from None
    if not isinstance(spec, dict) or not isinstance(spec.get("links"), list) or not spec["links"]:
        raise FileFormatError(f"corrupt or unsupported file: {file} has no 'links' list (one table per joint)")
    known = {"links", "convention", "name", "unit", "axes", "degrees"}
    unknown = sorted(set(spec) - known)
    if unknown:
        raise InvalidParameterError(f"robot file {file}: unknown keys {unknown}; allowed: {sorted(known)}")
    # Only a real boolean: bool("false") is True.
    degrees = checks.boolean(f"degrees (robot file {file})", spec.get("degrees", False))
    rows = []
    rates: dict[str, list[float]] = {"vmax": [], "amax": []}
    for k, link in enumerate(spec["links"]):
        if not isinstance(link, dict):
            raise FileFormatError(f"corrupt or unsupported file: {file}: link {k} is not a table")
        row = dict(link)
        revolute = row.get("joint", "revolute") == "revolute"
        for key, values in rates.items():
            if key in row:
                value = checks.real(f"link {k} {key} (robot file {file})", row.pop(key), low=0.0, strict=True)
                values.append(math.radians(value) if degrees and revolute else value)
        if degrees:
            for key in ("alpha", "theta_offset"):
                if key in row:
                    row[key] = np.radians(checks.real(f"link {k} {key}", row[key]))
            if "qlim" in row and row.get("joint", "revolute") == "revolute":
                row["qlim"] = np.radians(np.asarray(row["qlim"], dtype=float)).tolist()
        rows.append(row)
    for key, values in rates.items():
        if values and len(values) != len(rows):
            raise InvalidParameterError(
                f"robot file {file}: {key} is given for {len(values)} of {len(rows)} links; give it for every link or none"
            )
    return DHRobot(
        rows,
        convention=spec.get("convention", "standard"),
        name=str(spec.get("name", file.stem)),
        unit=str(spec.get("unit", "m")),
        axes=str(spec.get("axes", "xyz")),
        vmax=rates["vmax"] or None,
        amax=rates["amax"] or None,
    )
