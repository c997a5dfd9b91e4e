"""The :class:`Dataset` type: a raw ``(L, D)`` float64 table with named
columns, groups, units and a record of how it was made; saved as ``.npz``."""

from __future__ import annotations

import errno
import json
import os
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from stragen import _core, checks
from stragen.exceptions import (
    FileFormatError,
    InvalidParameterError,
    LayoutError,
    NonFiniteError,
    ShapeError,
    UnknownGroupError,
)
from stragen.files import write_atomic

__all__ = ["Dataset", "FORMAT", "FORMAT_VERSION"]

FORMAT = "stragen.dataset"
"""The ``format`` field of a saved dataset's header."""

FORMAT_VERSION = 1
"""The newest file version this module reads and the one it writes."""

FINITE_CHECK_ROWS = 1 << 16
"""Rows a Dataset checks for non-finite values at a time (no full-size
temporary on large data)."""

FloatArray = npt.NDArray[np.float64]
PathLike = str | os.PathLike[str]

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
    periods : mapping of str to float, optional
        The period of each periodic column by name (a full-circle joint:
        ``2 pi`` in radians); the others are linear. The generators set it
        from the robot's joint limits; see :attr:`column_periods`.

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
    periods: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        data = checks.float_array("data", self.data)
        if data.ndim != 2:
            raise ShapeError(f"data must be a 2-D (L, D) array, got shape {data.shape}")
        # Checked in blocks of rows: no full-size temporary.
        for start in range(0, data.shape[0], FINITE_CHECK_ROWS):
            block = data[start : start + FINITE_CHECK_ROWS]
            if not np.isfinite(block).all():
                r, c = np.argwhere(~np.isfinite(block))[0]
                raise NonFiniteError(
                    f"data holds a non-finite value ({block[r, c]}) at row {start + int(r)}, column {int(c)}"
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
        # Python converts the groups; the core checks them (Layout::new, as
        # for training), so a Dataset is valid as soon as it exists.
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
                        f"group {name!r} names column {int(c)}, but the data has {data.shape[1]} columns"
                    )
                idx.append(int(c))
            groups[name] = idx
        _core.check_layout(data.shape[1], list(groups.items()))
        units: dict[str, str] = {}
        for name, unit in dict(self.units).items():
            if name not in groups:
                raise UnknownGroupError(f"unit given for unknown group {name!r}; groups: {list(groups)}")
            if not isinstance(unit, str):
                raise InvalidParameterError(f"unit of group {name!r} must be a string, got {unit!r}")
            units[name] = unit
        periods: dict[str, float] = {}
        for name, period in dict(self.periods).items():
            if name not in columns:
                raise LayoutError(f"period given for unknown column {name!r}; columns: {columns}")
            if isinstance(period, (bool, np.bool_)) or not isinstance(period, (int, float, np.number)):
                raise InvalidParameterError(f"period of column {name!r} must be a number, got {period!r}")
            if not (np.isfinite(period) and period > 0):
                raise InvalidParameterError(
                    f"period of column {name!r} is {period!r}; a periodic column needs a finite positive period"
                )
            periods[name] = float(period)
        meta = _json_ready(dict(self.meta), "meta")
        object.__setattr__(self, "periods", periods)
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

    @property
    def column_units(self) -> list[str]:
        """The unit of each column (``""`` where none is known), in column order.

        Derived from :attr:`units` (one unit per group): the one place where
        a column's unit is looked up. A column in groups of different units
        gets them joined with ``" or "``.
        """
        out: list[list[str]] = [[] for _ in self.columns]
        for name, cols in self.groups.items():
            unit = self.units.get(name)
            for c in cols:
                if unit and unit not in out[c]:
                    out[c].append(unit)
        return [" or ".join(u) for u in out]

    @property
    def column_periods(self) -> list[float | None]:
        """The period of each column in column order: ``None`` on a line, the
        circumference (``2 pi``, or 360 with ``degrees=True``) on a
        full-circle revolute joint, whose values a whole turn apart are the
        same state.

        Set by the generators from the robot's joint limits (a revolute joint
        whose limits span the full circle, within 1e-9; a limited joint is
        linear, whatever its range). A model fitted on the dataset works on
        those columns along the shorter arc, as the joint moves: distances
        and the nearest-node search, adaptation and insertion of nodes
        (kept within one period of the column's smallest value), edge costs
        and A*, angle targets and :meth:`Path.trajectory`
        (docs/design.md, "Joint-space topology"). Drop them with
        ``dataclasses.replace(ds, periods={})`` for plain Euclidean angles,
        as the thesis reproduction does.
        """
        return [self.periods.get(c) for c in self.columns]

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
        arr = checks.float_array("data", data)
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
        appended); the file is written as :func:`stragen.files.write_atomic`
        writes (an interrupted save never damages an existing file; normal
        permissions).

        Parameters
        ----------
        path : str or os.PathLike
            Destination file; its folder must exist.

        Raises
        ------
        FileNotFoundError
            The folder does not exist.
        OSError
            The file cannot be written; the message names ``path``.
        """
        header = json.dumps(
            {
                "format": FORMAT,
                "version": FORMAT_VERSION,
                "columns": self.columns,
                "groups": self.groups,
                "units": self.units,
                "periods": self.periods,
                "meta": self.meta,
            },
            allow_nan=False,
        )
        write_atomic(path, lambda f: np.savez(f, data=self.data, header=np.array(header)))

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
        with open(path, "rb") as f:
            magic = f.read(4)
        # numpy's own error for a non-archive advises allow_pickle=True, which
        # must never be followed for a file from elsewhere: say what it is.
        if magic == b"\x93NUM":
            raise FileFormatError(f"{path}: a single .npy array, not a stragen .npz dataset")
        if magic != b"PK\x03\x04":
            what = "a JSON or text file" if magic[:1] in (b"{", b"[") else "not a zip archive"
            raise FileFormatError(f"{path}: not an .npz archive ({what}), not a stragen dataset")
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
                header.get("periods", {}),
            )
        except KeyError as err:
            raise FileFormatError(f"{path}: the header lacks {err}") from None
        except (ValueError, TypeError) as err:
            raise FileFormatError(f"{path}: inconsistent contents ({err})") from None
