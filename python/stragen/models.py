"""The growing networks: thin wrappers over the Rust core (``stragen._core``).

Every constructor argument is keyword-only; ``None`` means the core's
documented default (defaults are written once, in Rust).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from stragen import _core, checks
from stragen.datasets.training import as_training_data
from stragen.exceptions import FileFormatError, InvalidParameterError
from stragen.files import write_atomic
from stragen.plan import Path as PlannedPath

# `plan`'s default via-points: none (the empty tuple, told apart by identity).
_NO_VIA: tuple[()] = ()

__all__ = ["GNG", "GWR", "SOM", "NeuralGas", "Stragen", "load", "as_training_data"]

GroupsLike = Mapping[str, Sequence[int]]


def _progress_callback(progress: bool | Callable[[int, int], Any], desc: str) -> tuple[Any, Any]:
    """A ``(callback, closer)`` pair for the core's progress reports."""
    if callable(progress):
        return progress, None
    if not progress:
        return None, None
    from tqdm.auto import tqdm

    bar = tqdm(total=None, desc=desc, unit="it", unit_scale=True)

    def report(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.update(done - bar.n)

    return report, bar.close


class _Network:
    """Behaviour shared by every model (fit, nodes, edges, history, ...)."""

    _model: Any
    _kind: str
    _name = "network"
    #: What the paths it plans take from the map: ``(Path, groups, column
    #: periods)``, looked up once per training (``None``: not yet since the
    #: last ``fit``).
    _path_parts: tuple[type, dict[str, list[int]], list[float | None]] | None = None

    def fit(
        self,
        data: Any,
        t_max: int = 40_000,
        *,
        groups: GroupsLike | None = None,
        progress: bool | Callable[[int, int], Any] = False,
    ) -> "_Network":
        """Train from scratch.

        Parameters
        ----------
        data
            A :class:`stragen.Dataset` or a 2-D float array ``(L, D)``.
        t_max
            Training iterations (signals presented).
        groups
            Column groups ``{name: [columns]}`` for a plain array (or to
            override a Dataset's).
        progress
            ``True`` shows a tqdm bar; a callable gets ``(done, total)``.

        Returns
        -------
        self

        Notes
        -----
        Releases the GIL while training, and while copying ``data`` (held
        once by the model: do not write to the array from another thread
        during the call). Ctrl-C raises ``KeyboardInterrupt`` and leaves the
        model as it was before the call. A run of 4096 iterations or more
        records its history on a second thread where two are allowed
        (``RAYON_NUM_THREADS``, else the CPUs), and a STRAGEN run draws its
        Motor Babbling samples there too: the same map and history, bit for
        bit, as with ``RAYON_NUM_THREADS=1``.
        """
        return self._train("fit", data, "t_max", t_max, groups, progress)

    def partial_fit(
        self,
        data: Any,
        t: int,
        *,
        groups: GroupsLike | None = None,
        progress: bool | Callable[[int, int], Any] = False,
    ) -> "_Network":
        """Train ``t`` more iterations on the same data, continuing exactly
        where the last ``fit`` or ``partial_fit`` stopped: ``fit(data, t1)``
        then ``partial_fit(data, t2)`` gives the same map, bit for bit, as
        ``fit(data, t1 + t2)`` (when ``t1`` is a multiple of
        ``history_every``, the history too; STRAGEN's learning-rate schedule
        is fixed by the first fit: pass ``sigma_f`` to choose it).

        On an untrained model it is ``fit``. **Streaming**: other data of the
        same layout (new states from a robot or a simulator) are added to
        what the model samples from, then it trains ``t`` more iterations;
        pass only the new states (a batch given again is not added twice).
        The history keeps measuring on the first data. STRAGEN adds them to
        its Motor Babbling pool: they join the current pass and every pass
        after, in the first fit's normalised units (its insertion distance
        and ``sigma_f`` stay the first fit's); babbling walks on from the
        last state, so far new states are reached once the near ones of the
        pass run out. An off-line STRAGEN trains its unpruned run on and
        shows it pruned again, as one ``fit`` of all the iterations would.
        Raises ``LayoutError`` for data of another layout (the model is left
        as it was), and ``InvalidParameterError`` for a model that cannot
        continue: loaded from a file (files keep no trainer state).
        """
        return self._train("partial_fit", data, "t", t, groups, progress)

    def _train(
        self,
        method: str,
        data: Any,
        t_name: str,
        t: int,
        groups: GroupsLike | None,
        progress: bool | Callable[[int, int], Any],
    ) -> "_Network":
        """Call the native ``fit`` or ``partial_fit`` with the data's arrays,
        groups, units and periods (a Dataset's travel with the map)."""
        array, pairs = as_training_data(data, groups)
        t = _int(t_name, t)
        units = getattr(data, "column_units", None)
        periods = getattr(data, "column_periods", None)
        callback, close = _progress_callback(progress, f"{self._name} {method}")
        self._path_parts = None
        try:
            getattr(self._model, method)(array, pairs, t, callback, units, periods)
        finally:
            if close is not None:
                close()
        return self

    @property
    def params(self) -> dict[str, Any]:
        """Every parameter, with the core's defaults filled in."""
        import json

        return json.loads(self._model.params_json())

    @property
    def n_nodes(self) -> int:
        """Number of nodes (0 before training)."""
        return self._model.n_nodes

    @property
    def n_edges(self) -> int:
        """Number of edges (0 before training)."""
        return self._model.n_edges

    @property
    def nodes(self) -> np.ndarray:
        """Node states ``(n, D)`` float64, in raw data units."""
        return self._model.nodes

    @property
    def edges(self) -> np.ndarray:
        """Edges ``(m, 2)`` int64 of node indices, each edge once."""
        return self._model.edges

    @property
    def wins(self) -> np.ndarray:
        """Times each node won, int64."""
        return self._model.wins

    @property
    def column_units(self) -> list[str]:
        """The unit of each column of the training data (``""`` where the
        data gave none, as for a plain array); empty before training."""
        return list(self._model.units)

    @property
    def column_periods(self) -> list[float | None]:
        """The period of each column of the training data (``None`` on a
        line; the circumference on a full-circle joint, from
        :attr:`Dataset.column_periods`); empty before training. Saved with
        the model. The model learns, searches and plans along the shorter
        arc on these columns (docs/design.md, "Joint-space topology")."""
        return list(self._model.periods)

    @property
    def groups(self) -> dict[str, list[int]]:
        """Column groups of the training data."""
        return {name: list(cols) for name, cols in self._model.groups}

    @property
    def history(self) -> dict[str, Any]:
        """Training history: arrays ``iteration``, ``nodes``, ``edges``,
        ``validation_error`` (to the nearest node on the validation group),
        ``validation_error_winner`` (to the node the model itself picks; see
        ``validation_error(winner="model")``) and ``capped_at`` (first
        iteration a node cap stopped an insertion, or None)."""
        return self._model.history

    def validation_error(
        self,
        data: Any,
        iterations: int = 40_000,
        *,
        group: str | None = None,
        groups: GroupsLike | None = None,
        q: int | None = None,
        seed: int | None = None,
        normalized: bool = False,
        winner: str = "group",
    ) -> float:
        """Validation error (thesis 6.1.2).

        The mean distance from ``iterations`` Motor-Babbling samples of
        ``data`` to their nearest node, on the columns of ``group`` (default:
        the neighbourhood group for STRAGEN; for GNG and GWR their
        ``validation_group``, else ``"effector"`` when the data has it, else
        their features). Raw units of that group, or the
        data's min-max normalised units with ``normalized=True``.
        
        ``winner="model"`` takes each sample's node as the model itself
        picks it (nearest on its learning columns: the full vector for a GNG
        trained on it) and measures the distance on ``group`` all the same;
        ``"group"`` (default) takes the node nearest on ``group``.
        """
        array, pairs = as_training_data(data, groups if groups is not None else self.groups or None)
        if winner not in ("group", "model"):
            raise InvalidParameterError(f"invalid parameter winner = {winner!r}: 'group' or 'model'")
        seed = None if seed is None else checks.seed(seed)
        raw, norm = self._model.validation_error(
            array, pairs, _int("iterations", iterations), group, q, seed, winner == "model"
        )
        return norm if normalized else raw

    def plan(
        self,
        start: Any,
        goal: Any,
        via: Sequence[Any] = _NO_VIA,
        *,
        method: str | None = None,
        criterion: str | None = None,
    ) -> PlannedPath:
        """Plan a trajectory over the trained map.

        Parameters
        ----------
        start, goal, via
            Each a full state of length D (the node nearest on the model's
            neighbourhood columns), a ``{group: values}`` dict such as
            ``{"effector": [1.0, 2.0]}`` (the node nearest on those groups:
            the thesis's pattern completion), or a node index.
        method : {"diffusion", "dijkstra", "astar", "bfs"}
            Energy diffusion (thesis 6.2.3: fewest hops; the default),
            Dijkstra through the via-points in order (6.3.2: least cost), A*
            (least cost, guided by the distance on the criterion group) or
            BFS. ``None``: the core's default, ``"diffusion"``.
        criterion : str
            Edge cost: a group name (distance on that group, raw units:
            ``"effector"`` is the thesis's DE, ``"angles"`` joint-angle
            variation, ``"torques"`` when the data has them) or ``"hops"``.
            ``None``: the core's default, ``"effector"`` when the map has
            that group, else ``"hops"``.

        Returns
        -------
        Path
            ``nodes``, ``states``, ``length`` (criterion units), ``energies``
            (diffusion), ``trajectory(robot)`` for a densified joint path.

        Raises
        ------
        UnreachableError
            When start and goal (or two consecutive stops) lie in different
            components of the map.
        """
        # No via-points given (the usual call) costs one identity test; a list
        # or tuple goes to the core as it is (each copy cost 50 ns).
        stops = None if via is _NO_VIA else (via if type(via) in (list, tuple) else list(via)) or None
        return self._model.plan(self._path_parts or self._parts_of_paths(), start, goal, stops, method, criterion)

    def _parts_of_paths(self) -> tuple[type, dict[str, list[int]], list[float | None]]:
        """What every path of this map takes from it, for the core to build
        :class:`stragen.plan.Path` objects with: the class, the groups and the
        column periods (looking them up per path was a third of its cost)."""
        if self._path_parts is None:
            self._path_parts = (PlannedPath, self.groups, self.column_periods)
        return self._path_parts

    def nearest_node(self, target: Any) -> int:
        """The node a target resolves to (a state, ``{group: values}`` or id)."""
        return self._model.resolve(target)

    def to_networkx(self, *, weight: str | None = "effector") -> Any:
        """The map as a ``networkx.Graph`` (see :func:`stragen.interop.to_networkx`)."""
        from stragen.interop import to_networkx

        return to_networkx(self, weight=weight)

    def to_rustworkx(self, *, weight: str | None = "effector") -> Any:
        """The map as a ``rustworkx.PyGraph`` (needs rustworkx)."""
        from stragen.interop import to_rustworkx

        return to_rustworkx(self, weight=weight)

    def to_csv(self, folder: str | os.PathLike[str]) -> tuple[Path, Path]:
        """Write ``nodes.csv`` and ``edges.csv`` into ``folder``."""
        from stragen.interop import to_csv

        return to_csv(self, folder)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Save the model (parameters, layout, normalisation, network, history).

        The file is a versioned JSON document (format ``stragen.model``); see
        the README. It is written as :func:`stragen.files.write_atomic` writes:
        an interrupted save never damages an existing file, and the file gets
        normal permissions (the umask; a replaced file keeps its mode).
        """
        text = self._model.to_json()
        write_atomic(path, lambda f: f.write(text.encode("utf-8")))

    def __repr__(self) -> str:
        return f"{type(self).__name__}(nodes={self.n_nodes}, edges={self.n_edges})"

    # Copies are independent models: refitting one leaves the other as it
    # was. They share the trained state until then (the core never mutates
    # a state in place), so copying is cheap.
    def __copy__(self) -> "_Network":
        return _wrap(self._model.copy())

    def __deepcopy__(self, memo: dict[int, Any]) -> "_Network":
        return self.__copy__()

    # Pickling goes through the versioned JSON document, as files do.
    def __reduce__(self) -> tuple[Any, tuple[str]]:
        return (_from_json, (self._model.to_json(),))


def _int(name: str, value: Any) -> int:
    """An integer argument the core can receive (``[0, 2**63 - 1]``)."""
    return checks.integer(name, value)


class Stragen(_Network):
    # <generated model="stragen"> parameters from the core's schema: python -m stragen._codegen
    """STRAGEN, the State Trajectory Generator (Benante 2008; thesis ch. 6).

    Parameters
    ----------
    neighborhood : str, default "effector"
        Neighbourhood criterion eta: the group used for the nearest-two search and edge
        lengths (thesis 6.1). Default `"effector"` (thesis 7.1, DE).
    activity : str or list of str, default ("effector",)
        Activity criterion zeta: one subgroup per group, each with its own threshold
        (thesis 6.1, Table 6). Default `["effector"]`.
    p : float, default 0.0227
        P: a node is inserted when the winner is farther than `p * sqrt(D_k)` from the
        sample in some subgroup k (normalised units; docs/thesis-readings.md, reading
        3). Default 0.0227, calibrated on thesis Table 7 (see the README).
    q : int, default 100
        Q: Motor-Babbling candidates a draw. Default 100 (thesis 7.1).
    eps_b : float, default 0.2
        Learning rate eps_b. Default 0.2 (thesis symbol table).
    alpha_f : float, default 0.1
        Final learning-rate factor alpha_f. Default 0.1 (thesis 7.1).
    sigma_f : float or None, default None
        sigma_f, the wins after which the rate stops decaying. `None`: 2 t_max / L
        (thesis 7.1).
    online : bool, default True
        On-line pruning during training (6.3.1); `false` runs the off-line pruning phase
        after training (6.2.2). Default `true`.
    prune_iterations : int or None, default None
        Motor-Babbling draws of the off-line pruning phase. `None`: t_max (thesis 7.2:
        pruning runs as long as training).
    max_nodes : int or None, default None
        Cap on the number of nodes; once reached the winner adapts instead. `None`: no
        cap.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    omega : float, default 1.5
        omega in the on-line pruning threshold chi = mean + omega * std. Default 1.5
        (thesis 6.3.1).
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "stragen"

    def __init__(
        self,
        *,
        neighborhood: str = "effector",
        activity: Sequence[str] | str = ("effector",),
        p: float = 0.0227,
        q: int = 100,
        eps_b: float = 0.2,
        alpha_f: float = 0.1,
        sigma_f: float | None = None,
        online: bool = True,
        prune_iterations: int | None = None,
        max_nodes: int | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        omega: float = 1.5,
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "stragen",
            {
                "neighborhood": neighborhood,
                "activity": activity,
                "p": p,
                "q": q,
                "eps_b": eps_b,
                "alpha_f": alpha_f,
                "sigma_f": sigma_f,
                "online": online,
                "prune_iterations": prune_iterations,
                "max_nodes": max_nodes,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "omega": omega,
                "seed": seed,
            },
        )
    # </generated>

    _name = "STRAGEN"

    @property
    def prune_report(self) -> dict[str, int] | None:
        """What the off-line pruning phase removed (None when on-line)."""
        return self._model.prune_report


class GNG(_Network):
    # <generated model="gng"> parameters from the core's schema: python -m stragen._codegen
    """Growing Neural Gas (Fritzke 1995; thesis ch. 4).

    A node is inserted every ``lam`` signals between the node of largest
    accumulated error and its neighbour of largest error; edges age and die
    after ``max_age``. Samples are presented in uniform random order. The
    defaults are the thesis's (section 7.1).

    Parameters
    ----------
    features : str or list of str, default ()
        Groups learned on (nearest-two search and error); their columns are joined in
        order. Empty (the default): the whole vector, `"all"`.
    eps_b : float, default 0.1
        Learning rate of the winner, eps_b. Default 0.1 (thesis 7.1).
    eps_n : float, default 0.007
        Learning rate of the winner's neighbours, eps_n. Default 0.007 (thesis 7.1).
    max_age : int, default 50
        a_max: edges older than this are removed. Default 50 (thesis 7.1).
    lam : int, default 200
        lambda: a node is inserted every `lam` signals. Default 200 (thesis 7.1).
    alpha : float, default 0.5
        alpha: factor applied to the errors of q and f when a node is inserted between
        them. Default 0.5 (thesis 7.1).
    beta : float, default 0.995
        beta: factor applied to every error after every signal. Default 0.995 (thesis
        7.1; docs/thesis-readings.md, reading 5).
    max_nodes : int or None, default None
        Cap on the number of nodes; once reached no node is inserted and the history
        records when. `None` (the default): no cap.
    utility : float or None, default None
        GNG-U's removal factor k (Fritzke 1997; DemoGNG's `utilfac`, whose default is
        20): every `lam` signals, after the insertion, the node of least utility is
        removed when its utility times k is below the largest error, so the map follows
        a distribution that moves. `None` (the default): plain GNG, nothing removed for
        utility.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (the
        thesis learns in raw units; docs/design.md, "Data model").
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "gng"

    def __init__(
        self,
        *,
        features: Sequence[str] | str = (),
        eps_b: float = 0.1,
        eps_n: float = 0.007,
        max_age: int = 50,
        lam: int = 200,
        alpha: float = 0.5,
        beta: float = 0.995,
        max_nodes: int | None = None,
        utility: float | None = None,
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "gng",
            {
                "features": features,
                "eps_b": eps_b,
                "eps_n": eps_n,
                "max_age": max_age,
                "lam": lam,
                "alpha": alpha,
                "beta": beta,
                "max_nodes": max_nodes,
                "utility": utility,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "GNG"



class GWR(_Network):
    # <generated model="gwr"> parameters from the core's schema: python -m stragen._codegen
    """Grow When Required (Marsland, Shapiro and Nehmzow 2002; thesis ch. 5).

    A node is inserted halfway between the winner and the sample when the
    winner's activity ``exp(-distance)`` is below ``a_T`` and its firing
    counter is below ``h_T`` (it has fired often); otherwise the winner and
    its neighbours adapt, scaled by their firing counters. Samples are
    presented in uniform random order. The defaults are the thesis's
    (section 7.1).

    Parameters
    ----------
    features : str or list of str, default ()
        Groups learned on (nearest-two search and activity); their columns are joined in
        order. Empty (the default): the whole vector, `"all"`.
    eps_b : float, default 0.2
        Learning rate of the winner, eps_b. Default 0.2 (thesis 7.1).
    eps_n : float, default 0.006
        Learning rate of the winner's neighbours, eps_n, below eps_b. Default 0.006
        (thesis 7.1; the print of 5.1 swaps the inequality, docs/thesis-readings.md,
        reading 4).
    max_age : int, default 50
        a_max: edges older than this are removed. Default 50 (thesis 7.1).
    a_T : float, default 0.8
        Activity threshold a_T: a node is inserted when the winner's activity `exp(-||xi
        - w_s1||)` is below it (and the winner has fired often). Default 0.8 (thesis
        7.1), a radius of `-ln 0.8 = 0.223` raw units.
    h_T : float, default 0.1
        Firing threshold h_T: a winner whose counter is below it has fired often.
        Default 0.1 (thesis 7.1).
    h0 : float, default 1.0
        Initial firing counter h0 of every node. Default 1 (thesis 7.1).
    s : float, default 1.0
        Stimulus strength S. Default 1 (thesis 7.1).
    alpha_b : float, default 1.05
        alpha_b of the winner's counter. Default 1.05 (thesis 7.1).
    alpha_n : float, default 1.05
        alpha_n of the neighbours' counters. Default 1.05 (thesis 7.1).
    tau_b : float, default 3.33
        tau_b of the winner's counter. Default 3.33 (thesis 7.1).
    tau_n : float, default 14.3
        tau_n of the neighbours' counters. Default 14.3 (thesis 7.1).
    max_nodes : int or None, default None
        Cap on the number of nodes; once reached the winner adapts instead of inserting
        and the history records when. `None` (the default): no cap.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (the
        thesis learns in raw units: a_T is a raw-unit radius).
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "gwr"

    def __init__(
        self,
        *,
        features: Sequence[str] | str = (),
        eps_b: float = 0.2,
        eps_n: float = 0.006,
        max_age: int = 50,
        a_T: float = 0.8,
        h_T: float = 0.1,
        h0: float = 1.0,
        s: float = 1.0,
        alpha_b: float = 1.05,
        alpha_n: float = 1.05,
        tau_b: float = 3.33,
        tau_n: float = 14.3,
        max_nodes: int | None = None,
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "gwr",
            {
                "features": features,
                "eps_b": eps_b,
                "eps_n": eps_n,
                "max_age": max_age,
                "a_T": a_T,
                "h_T": h_T,
                "h0": h0,
                "s": s,
                "alpha_b": alpha_b,
                "alpha_n": alpha_n,
                "tau_b": tau_b,
                "tau_n": tau_n,
                "max_nodes": max_nodes,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "GWR"



class SOM(_Network):
    # <generated model="som"> parameters from the core's schema: python -m stragen._codegen
    """Self-Organizing Map (Kohonen; thesis 3.1).

    A fixed ``width`` x ``height`` grid of units (``height=1``: a chain)
    whose grid neighbours are the map's edges. Each signal moves every unit
    towards the sample by ``eps(t) * exp(-d**2 / (2 * sigma(t)**2))``, ``d``
    the grid distance to the winner; ``eps`` and ``sigma`` decay
    exponentially over a run of ``t_max`` signals (the first ``fit``'s
    length unless given). Samples are presented in uniform random order.

    Parameters
    ----------
    width : int, default 10
        Units along a grid row. Default 10 (thesis 3.1.2: a rectangular map of 100
        units).
    height : int, default 10
        Grid rows; 1 makes a 1-D chain. Default 10 (thesis 3.1.2).
    eps_i : float, default 0.5
        Initial learning rate eps_i. Default 0.5 (Fritzke 1997, 6.1).
    eps_f : float, default 0.005
        Final learning rate eps_f. Default 0.005 (Fritzke 1997, 6.1).
    sigma_i : float, default 3.0
        Initial neighbourhood width sigma_i, in grid steps. Default 3 (Fritzke 1997,
        6.1).
    sigma_f : float, default 0.1
        Final neighbourhood width sigma_f, in grid steps. Default 0.1 (Fritzke 1997,
        6.1).
    t_max : int or None, default None
        Length t_max of the decay schedule. `None` (the default): the iterations of the
        first `fit`; `partial_fit` keeps the length, and past its end the rates hold
        their final values.
    features : str or list of str, default ()
        Groups the winner is sought on; their columns are joined in order. Empty (the
        default): the whole vector, `"all"`.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (as GNG
        and GWR).
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "som"

    def __init__(
        self,
        *,
        width: int = 10,
        height: int = 10,
        eps_i: float = 0.5,
        eps_f: float = 0.005,
        sigma_i: float = 3.0,
        sigma_f: float = 0.1,
        t_max: int | None = None,
        features: Sequence[str] | str = (),
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "som",
            {
                "width": width,
                "height": height,
                "eps_i": eps_i,
                "eps_f": eps_f,
                "sigma_i": sigma_i,
                "sigma_f": sigma_f,
                "t_max": t_max,
                "features": features,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "SOM"


class NeuralGas(_Network):
    # <generated model="neural_gas"> parameters from the core's schema: python -m stragen._codegen
    """Neural Gas (Martinetz and Schulten; thesis 3.2.1).

    ``n_units`` units and no edges. Each signal ranks the units by their
    distance to the sample (``k = 0`` the nearest) and moves each by
    ``eps(t) * exp(-k / lambda(t))``; ``eps`` and ``lambda`` decay
    exponentially over a run of ``t_max`` signals (the first ``fit``'s
    length unless given). Samples are presented in uniform random order.
    Without edges, ``plan`` between two different units raises
    :class:`~stragen.exceptions.UnreachableError`.

    Parameters
    ----------
    n_units : int, default 100
        Number of units n. Default 100 (the thesis gives none; 100 is the size of its
        SOM example, 3.1.2, so the two compare at equal size).
    eps_i : float, default 0.5
        Initial learning rate eps_i. Default 0.5 (thesis 3.2.1.2).
    eps_f : float, default 0.005
        Final learning rate eps_f. Default 0.005 (thesis 3.2.1.2).
    lambda_i : float, default 10.0
        Initial neighbourhood range lambda_i, in ranks. Default 10 (thesis 3.2.1.2).
    lambda_f : float, default 0.01
        Final neighbourhood range lambda_f, in ranks. Default 0.01 (thesis 3.2.1.2).
    t_max : int or None, default None
        Length t_max of the decay schedule. `None` (the default): the iterations of the
        first `fit`; `partial_fit` keeps the length, and past its end the rates hold
        their final values.
    features : str or list of str, default ()
        Groups the units are ranked on; their columns are joined in order. Empty (the
        default): the whole vector, `"all"`.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (as GNG
        and GWR).
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "neural_gas"

    def __init__(
        self,
        *,
        n_units: int = 100,
        eps_i: float = 0.5,
        eps_f: float = 0.005,
        lambda_i: float = 10.0,
        lambda_f: float = 0.01,
        t_max: int | None = None,
        features: Sequence[str] | str = (),
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "neural_gas",
            {
                "n_units": n_units,
                "eps_i": eps_i,
                "eps_f": eps_f,
                "lambda_i": lambda_i,
                "lambda_f": lambda_f,
                "t_max": t_max,
                "features": features,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "NeuralGas"



class CHL(_Network):
    # <generated model="chl"> parameters from the core's schema: python -m stragen._codegen
    """Competitive Hebbian Learning (Martinetz 1993; thesis 3.2.2).

    ``n_units`` centres at distinct random data rows that never move. Each
    signal joins its nearest and second-nearest centre by an edge, so the
    edges are a subgraph of the Delaunay triangulation of the centres (the
    induced Delaunay triangulation). Edges do not age: the thesis's rule and
    Martinetz's have no ageing on fixed centres. Samples are presented in
    uniform random order.

    Parameters
    ----------
    n_units : int, default 100
        Number of centres n, distinct data rows. Default 100 (the thesis gives none;
        Fritzke 1997, 5.2, whose figure the thesis shows as its Figure 11, uses 100, as
        for Neural Gas).
    features : str or list of str, default ()
        Groups the two nearest centres are sought on; their columns are joined in order.
        Empty (the default): the whole vector, `"all"`.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (as GNG
        and GWR).
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "chl"

    def __init__(
        self,
        *,
        n_units: int = 100,
        features: Sequence[str] | str = (),
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "chl",
            {
                "n_units": n_units,
                "features": features,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "CHL"


class TRN(_Network):
    # <generated model="trn"> parameters from the core's schema: python -m stragen._codegen
    """Topology-Representing Network: Neural Gas plus Competitive Hebbian Learning
    (Martinetz and Schulten 1994; thesis 3.2.3).

    The units move as in :class:`NeuralGas` (with the same seed and rates
    they are Neural Gas's units, bit for bit); each signal also joins the
    nearest and second-nearest unit with an edge of age 0, ages the
    winner's other edges by one and removes those older than
    ``T(t) = T_i * (T_f / T_i)**(t / t_max)``. Units are never removed.

    Parameters
    ----------
    n_units : int, default 100
        Number of units n. Default 100 (Fritzke 1997, 5.3, the network of the thesis's
        Figure 12).
    eps_i : float, default 0.5
        Initial learning rate eps_i. Default 0.5 (thesis 3.2.1.2).
    eps_f : float, default 0.005
        Final learning rate eps_f. Default 0.005 (thesis 3.2.1.2).
    lambda_i : float, default 10.0
        Initial neighbourhood range lambda_i, in ranks. Default 10 (thesis 3.2.1.2).
    lambda_f : float, default 0.01
        Final neighbourhood range lambda_f, in ranks. Default 0.01 (thesis 3.2.1.2).
    T_i : float, default 20.0
        Initial edge lifetime T_i, in signals won: an edge older than T(t) is removed.
        Default 20 (Fritzke 1997, 5.3).
    T_f : float, default 200.0
        Final edge lifetime T_f. Default 200 (Fritzke 1997, 5.3).
    t_max : int or None, default None
        Length t_max of the decay schedules. `None` (the default): the iterations of the
        first `fit`; `partial_fit` keeps the length, and past its end the schedules hold
        their final values.
    features : str or list of str, default ()
        Groups the units are ranked on; their columns are joined in order. Empty (the
        default): the whole vector, `"all"`.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (as GNG
        and GWR).
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "trn"

    def __init__(
        self,
        *,
        n_units: int = 100,
        eps_i: float = 0.5,
        eps_f: float = 0.005,
        lambda_i: float = 10.0,
        lambda_f: float = 0.01,
        T_i: float = 20.0,
        T_f: float = 200.0,
        t_max: int | None = None,
        features: Sequence[str] | str = (),
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "trn",
            {
                "n_units": n_units,
                "eps_i": eps_i,
                "eps_f": eps_f,
                "lambda_i": lambda_i,
                "lambda_f": lambda_f,
                "T_i": T_i,
                "T_f": T_f,
                "t_max": t_max,
                "features": features,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "TRN"


class GCS(_Network):
    # <generated model="gcs"> parameters from the core's schema: python -m stragen._codegen
    """Growing Cell Structures (Fritzke 1994; thesis 3.3).

    A structure of ``k``-simplices (triangles by default) that grows from
    one simplex: each signal moves the winner by ``eps_b`` and its
    neighbours by ``eps_n``; every ``lam`` signals a unit is inserted
    halfway along the longest edge of the unit of largest error, splitting
    every cell on that edge in two, and the unit of lowest estimated
    probability density is removed with its cells when the estimate is
    below ``eta``. Every cell stays a ``k``-simplex; :attr:`cells` lists
    them.

    Parameters
    ----------
    k : int, default 2
        Dimension k of the cells: 1 a chain of segments, 2 triangles, 3 tetrahedra.
        Default 2 (thesis 3.3).
    eps_b : float, default 0.02
        Learning rate of the winner eps_b. Default 0.02 (thesis Figure 14).
    eps_n : float, default 0.006
        Learning rate of the winner's neighbours eps_n. Default 0.006 (thesis Figure
        14).
    lam : int, default 200
        lambda: a unit is inserted every `lam` signals. Default 200 (thesis Figure 14).
    alpha : float, default 0.2
        Fraction of their error the new unit's neighbours share out, `alpha / |N_r|`
        each. Default 0.2 (thesis Figure 14).
    beta : float, default 0.005
        Fraction of its error and signal counter every unit loses each signal. Default
        0.005 (thesis Figure 14).
    eta : float, default 0.09
        Removal threshold on the normalised density estimate; 0 removes nothing. Default
        0.09 (thesis 3.3.1, after Fritzke 1994).
    max_nodes : int or None, default None
        Upper bound on the number of units; `None` for no bound.
    features : str or list of str, default ()
        Groups the winner is sought on; their columns are joined in order. Empty (the
        default): the whole vector, `"all"`.
    normalize : bool, default False
        Learn in min-max normalised units instead of raw units. Default `false` (as GNG
        and GWR).
    validation_group : str or None, default None
        Group the history's validation error is measured on. `None` (the default):
        `"effector"` when the data has that group, else the features.
    history_every : int, default 500
        Iterations to the first history record, the unit of the others; 0 disables the
        history. Default 500.
    history_samples : int, default 1000
        Motor-Babbling samples of the validation error in each history record. Default
        1000.
    history_spacing : str, default "log"
        When the history records: `"log"` (the default) at `history_every` times 1, 2,
        3, 4, 6, 8, 12, 16, ... (the powers of two and three times them), `"uniform"` at
        every multiple of `history_every` (the thesis's Figures 34-36); both at the end
        of every training call.
    seed : int, default 0
        Seed of the random generator. Default 0.
    """

    _kind = "gcs"

    def __init__(
        self,
        *,
        k: int = 2,
        eps_b: float = 0.02,
        eps_n: float = 0.006,
        lam: int = 200,
        alpha: float = 0.2,
        beta: float = 0.005,
        eta: float = 0.09,
        max_nodes: int | None = None,
        features: Sequence[str] | str = (),
        normalize: bool = False,
        validation_group: str | None = None,
        history_every: int = 500,
        history_samples: int = 1000,
        history_spacing: str = "log",
        seed: int = 0,
    ) -> None:
        self._model = _core.Model.new(
            "gcs",
            {
                "k": k,
                "eps_b": eps_b,
                "eps_n": eps_n,
                "lam": lam,
                "alpha": alpha,
                "beta": beta,
                "eta": eta,
                "max_nodes": max_nodes,
                "features": features,
                "normalize": normalize,
                "validation_group": validation_group,
                "history_every": history_every,
                "history_samples": history_samples,
                "history_spacing": history_spacing,
                "seed": seed,
            },
        )
    # </generated>

    _name = "GCS"

    @property
    def cells(self) -> np.ndarray:
        """The ``k``-simplices, an ``(n_cells, k + 1)`` int64 array of node
        ids (empty before training)."""
        k = int(self.params["k"])
        state = json.loads(self._model.to_json())["state"]
        cells = [] if state is None else state["cells"]
        return np.asarray(cells, dtype=np.int64).reshape(-1, k + 1)


# The Python class of each core model kind (its generated ``_kind``).
_KINDS: dict[str, type[_Network]] = {cls._kind: cls for cls in (Stragen, GNG, GWR, SOM, NeuralGas, CHL, TRN, GCS)}


def _wrap(model: Any) -> _Network:
    """A Python model object around a native ``_core.Model``."""
    cls = _KINDS[model.kind]
    obj = cls.__new__(cls)
    obj._model = model
    return obj


def _from_json(text: str) -> _Network:
    """A model from its JSON document (what pickling stores)."""
    return _wrap(_core.Model.from_json(text))


def load(path: str | os.PathLike[str]) -> _Network:
    """Load a model saved by ``save``.

    Raises
    ------
    FileFormatError
        (a ValueError) when the file is corrupt, truncated, of another type
        or written by a newer stragen; the message says which.
    """
    raw = Path(path).read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise FileFormatError(f"corrupt or unsupported file: {path} is not a stragen model file (not UTF-8 text)") from None
    return _from_json(text)
