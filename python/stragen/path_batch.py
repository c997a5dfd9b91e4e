"""The paths of one :func:`stragen.plan_many` call, held as flat arrays.

A batch of thousands of plans is mostly short searches: making a
:class:`~stragen.plan.Path` object for each of them under the GIL cost more
than the searches on two cores. The core lays the paths end to end instead
(docs/design.md, "Planning from Python"), and a ``Path`` is made only for
the pairs a caller looks at.
"""

from __future__ import annotations

import operator
from collections.abc import Iterator, Sequence
from typing import Any, overload

import numpy as np


class PathBatch(Sequence[Any]):
    """The paths of a batch of start/goal pairs, laid end to end.

    A sequence of one item a pair: ``batch[k]`` is pair ``k``'s
    :class:`~stragen.plan.Path`, made on access (its ``nodes``, ``states``
    and ``energies`` are views into the batch's arrays), or ``None`` for a
    pair without a path.

    Attributes
    ----------
    nodes : ndarray of int64, (total,)
        Every path's nodes, one path after the other.
    offsets : ndarray of int64, (n + 1,)
        Pair ``k``'s nodes are ``nodes[offsets[k]:offsets[k + 1]]`` (none for
        a failed pair); so are its rows of ``states`` and ``energies``.
    lengths : ndarray of float64, (n,)
        Each pair's length in criterion units, NaN for a failed pair.
    states : ndarray, (total, D)
        The nodes' full states, raw units.
    energies : ndarray or None, (total,)
        Diffusion energies of the nodes (normalised per sweep), ``None`` for
        other methods.
    method, criterion : str
        How the pairs were planned.
    failures : dict of int to Exception
        Each failed pair's own error (``UnreachableError``, ...), by index.
    """

    def __init__(self, raw: dict[str, Any], parts: tuple[type, dict[str, list[int]], list[float | None]]):
        self.nodes: np.ndarray = raw["nodes"]
        self.offsets: np.ndarray = raw["offsets"]
        self.lengths: np.ndarray = raw["lengths"]
        self.states: np.ndarray = raw["states"]
        self.energies: np.ndarray | None = raw["energies"]
        self.method: str = raw["method"]
        self.criterion: str = raw["criterion"]
        self.failures: dict[int, Exception] = dict(raw["failures"])
        self._path_class, self.groups, self.periods = parts

    @property
    def found(self) -> np.ndarray:
        """Per pair, whether a path was found (bool, ``(n,)``)."""
        return ~np.isnan(self.lengths)

    def __len__(self) -> int:
        return int(self.lengths.size)

    @overload
    def __getitem__(self, k: int) -> Any: ...

    @overload
    def __getitem__(self, k: slice) -> list[Any]: ...

    def __getitem__(self, k: int | slice) -> Any:
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(len(self)))]
        i = operator.index(k)
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"pair {k} out of range for a batch of {n}")
        i %= n
        if i in self.failures:
            return None
        a, b = int(self.offsets[i]), int(self.offsets[i + 1])
        return self._path_class(
            nodes=self.nodes[a:b],
            states=self.states[a:b],
            length=float(self.lengths[i]),
            method=self.method,
            criterion=self.criterion,
            energies=None if self.energies is None else self.energies[a:b],
            groups=self.groups,
            periods=self.periods,
        )

    def __iter__(self) -> Iterator[Any]:
        return (self[i] for i in range(len(self)))

    def __repr__(self) -> str:
        return (
            f"PathBatch({len(self)} pairs, {len(self) - len(self.failures)} found, "
            f"method={self.method!r}, criterion={self.criterion!r})"
        )
