"""Reproduce the thesis's comparison (chapter 7): Tables 7 and 8 and Figures
26-36, for the two-link arm and the PUMA 560.

``stragen thesis --out DIR`` calls :func:`run`. Every model is trained with the
section 7.1 parameters; how each row was produced is written into the report.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from stragen import datasets
from stragen.exceptions import StragenError
from stragen.models import GNG, GWR, Stragen

__all__ = ["THESIS", "Run", "run", "train_all", "train_seeds", "sweep_config", "IncompleteError"]

#: The printed values (thesis Tables 7 and 8; section 7.1.1 for the PUMA 560).
THESIS: dict[str, Any] = {
    "table7": {
        "GNG": {"validation_error": 0.31704, "nodes": 202, "edges": 449},
        "GWR": {"validation_error": 0.12954, "nodes": 414, "edges": 758},
        "STRAGEN on-line": {"validation_error": 0.10389, "nodes": 418, "edges": 879},
    },
    "table8": {
        "iterations": [1, 2000, 10000, 40000],
        "GNG": [1.40157, 1.15011, 0.61188, 0.31704],
        "GWR": [0.74274, 0.41052, 0.19818, 0.12954],
        "STRAGEN": [2.66229, 0.17573, 0.11913, 0.10389],
    },
    "puma": {
        "GNG": {"validation_error": 0.5670, "nodes": 427, "t_max": 85_000},
        "GWR": {"validation_error": 0.5025, "nodes": 752, "t_max": 10_000},
        "STRAGEN on-line": {"validation_error": 0.4868, "nodes": 778, "t_max": 10_000},
    },
}

MODELS = ("GNG", "GWR", "STRAGEN on-line", "STRAGEN off-line")

#: Start and goal effector positions of the trajectories of Figures 30-33
#: (energy diffusion, thesis 7.1.2): across the workspace.
TRAJECTORY = {
    "two-link": ([3.2, -0.8], [-2.4, 1.6]),
    "puma560": ([2.5, -1.5, 2.0], [-1.5, 2.0, 1.0]),
}

#: STRAGEN's P per robot. The two-link value is the core's default, calibrated
#: so the on-line map has Table 7's 418 nodes; the PUMA 560 value is
#: calibrated the same way on the 778 nodes of thesis 7.1.1 (see the README).
P = {"two-link": None, "puma560": 0.0428}

#: The history of Figures 34-36 and Table 8: a record every 500 iterations.
#: The models' default is log-spaced (the history schedule in
#: docs/thesis-readings.md, "Defaults the thesis leaves open").
HISTORY = {"history_every": 500, "history_spacing": "uniform"}


#: How each model is trained, in the report's tables.
_SETTINGS = {
    "GNG": "full raw vector, angles in degrees, random order",
    "GWR": "effector position, random order",
    "STRAGEN on-line": "eta = zeta = effector, Q = 100, P = {p}",
    "STRAGEN off-line": "as on-line, then pruning for t_max draws",
}


@dataclasses.dataclass
class Run:
    """One trained model and its measures."""

    robot: str
    model: str
    seed: int
    setting: str
    t_max: int
    net: Any
    validation_error: float
    seconds: float
    path: Any = None
    #: Validation error with each sample's node chosen as the model picks it.
    winner_error: float = float("nan")

    @property
    def nodes(self) -> int:
        """Number of nodes of the trained map."""
        return self.net.n_nodes

    @property
    def edges(self) -> int:
        """Number of edges of the trained map."""
        return self.net.n_edges


def _schedule(robot: str, quick: bool) -> dict[str, int]:
    """Training iterations per model (thesis 7.1 and 7.1.1; a tenth with --quick)."""
    if robot == "two-link":
        t = {m: 40_000 for m in MODELS}
    else:
        t = {"GNG": 85_000, "GWR": 10_000, "STRAGEN on-line": 10_000, "STRAGEN off-line": 10_000}
    return {m: max(v // 10, 1000) if quick else v for m, v in t.items()}


def train_all(
    robot: str,
    seed: int,
    *,
    quick: bool = False,
    validation_iterations: int | None = None,
    progress: bool = False,
) -> list[Run]:
    """Train the four models of the comparison on one robot's dataset.

    GNG learns on the full raw state vector with angles in degrees and GWR on
    the effector position (docs/thesis-readings.md, reading 5: the printed Table 7 is consistent
    with these settings); STRAGEN uses the effector group as neighbourhood and
    activity criterion (thesis 7.1, criterion DE). Validation error is
    measured on the effector group, in raw units, over ``validation_iterations``
    Motor-Babbling samples (thesis 7.1.3: I = 40000).
    """
    if robot == "two-link":
        data_rad = datasets.two_link(seed=seed)
        data_deg = datasets.two_link(seed=seed, degrees=True)
    elif robot == "puma560":
        data_rad = datasets.puma560(seed=seed)
        data_deg = datasets.puma560(seed=seed, degrees=True)
    else:
        raise ValueError(f"unknown robot {robot!r}: expected 'two-link' or 'puma560'")
    # Plain Euclidean angles, as the thesis: full-circle joints are not
    # wrapped (periodic columns would move the maps' angles along the
    # shorter arc; docs/design.md, "Joint-space topology").
    data_rad = dataclasses.replace(data_rad, periods={})
    data_deg = dataclasses.replace(data_deg, periods={})
    schedule = _schedule(robot, quick)
    iters = validation_iterations or (4_000 if quick else 40_000)
    stragen = dict(neighborhood="effector", activity=["effector"], p=P[robot], seed=seed, **HISTORY)
    specs: list[tuple[str, Any, Any]] = [
        ("GNG", GNG(seed=seed, **HISTORY), data_deg),
        ("GWR", GWR(features=["effector"], seed=seed, **HISTORY), data_rad),
        ("STRAGEN on-line", Stragen(online=True, **stragen), data_rad),
        ("STRAGEN off-line", Stragen(online=False, **stragen), data_rad),
    ]
    runs = []
    for name, net, data in specs:
        start = time.perf_counter()
        net.fit(data, schedule[name], progress=progress)
        seconds = time.perf_counter() - start
        err = net.validation_error(data, iters, group="effector")
        winner_err = net.validation_error(data, iters, group="effector", winner="model")
        setting = _SETTINGS[name].format(**net.params)
        start_goal = TRAJECTORY[robot]
        try:
            path = net.plan({"effector": start_goal[0]}, {"effector": start_goal[1]}, method="diffusion")
        except ValueError:
            path = None  # start and goal in different components of this map
        runs.append(Run(robot, name, seed, setting, schedule[name], net, err, seconds, path, winner_err))
    return runs


def _mean_spread(values: list[float], fmt: str) -> str:
    arr = np.asarray(values, dtype=float)
    if arr.size == 1:
        return format(arr[0], fmt)
    return f"{format(arr.mean(), fmt)} ± {format(arr.std(ddof=1), fmt)}"


def _history_at(net: Any, iteration: int, key: str = "validation_error") -> float:
    """Validation error recorded at ``iteration`` (the first record for 1)."""
    h = net.history
    its = np.asarray(h["iteration"])
    if its.size == 0:
        return float("nan")
    if iteration <= its[0]:
        return float(h[key][0])
    hit = np.nonzero(its == iteration)[0]
    return float(h[key][hit[0]]) if hit.size else float("nan")


def report(
    runs: list[Run],
    figures: list[str],
    quick: bool,
    seconds: float,
    motion_rows: list[tuple[str, str, dict[str, float]]] | None = None,
    ancestor_rows: list[dict[str, Any]] | None = None,
    animations: list[str] | None = None,
    sweep: str | None = None,
) -> str:
    """The markdown report: Tables 7 and 8 and the PUMA 560 table beside the
    thesis, then (given ``motion_rows``, from :func:`motion_comparison`) the
    motion maps against the thesis setting. ``sweep``: the folder of the
    per-seed sweep, relative to the report, named under the title."""
    seeds = sorted({r.seed for r in runs})
    lines = [
        "# stragen: reproduction of the thesis's comparison",
        "",
        f"Seeds: {', '.join(map(str, seeds))}. "
        + ("**Quick run**: a tenth of the iterations and validation samples; numbers are not comparable to the thesis. " if quick else "")
        + f"Total time {seconds:.1f} s. Values are mean ± sample standard deviation over seeds.",
        "",
    ]
    if sweep is not None:
        lines.extend(
            [
                f"One row per robot, model and seed: [{sweep}/results.csv]({sweep}/results.csv) "
                f"(a sweep, docs/sweeps.md; its figures in {sweep}/plots/).",
                "",
            ]
        )

    def table(robot: str, printed: dict[str, dict[str, float]], title: str) -> None:
        lines.extend(
            [
                f"## {title}",
                "",
                "Validation error on the effector, raw units: to the nearest node on the effector, and (model's winner) "
                "to the node the model itself picks, nearest on the columns it learns on.",
                "",
                "| model | setting | t_max | validation error | model's winner | thesis | nodes | thesis | edges | thesis |",
                "|---|---|---|---|---|---|---|---|---|---|",
            ]
        )
        for model in MODELS:
            rs = [r for r in runs if r.robot == robot and r.model == model]
            if not rs:
                continue
            ref = printed.get(model, {})
            lines.append(
                f"| {model} | {rs[0].setting} | {rs[0].t_max} | "
                f"{_mean_spread([r.validation_error for r in rs], '.5f')} | {_mean_spread([r.winner_error for r in rs], '.5f')} | "
                f"{ref.get('validation_error', '–')} | "
                f"{_mean_spread([r.nodes for r in rs], '.1f')} | {ref.get('nodes', '–')} | "
                f"{_mean_spread([r.edges for r in rs], '.1f')} | {ref.get('edges', '–')} |"
            )
        lines.append("")

    table("two-link", THESIS["table7"], "Table 7: two-link arm")
    its = THESIS["table8"]["iterations"]
    lines.extend(
        [
            "## Table 8: validation error against iterations (two-link arm)",
            "",
            "The thesis's column '1' is read as the first history record (iteration 500; docs/thesis-readings.md, reading 11). "
            "GNG (winner): the error to the node GNG itself picks (nearest on the full vector).",
            "",
            "| iterations | GNG | GNG (winner) | thesis | GWR | thesis | STRAGEN | thesis |",
            "|---|" + "---|" * 7,
        ]
    )
    for k, it in enumerate(its):
        cells = []
        columns = (
            ("GNG", "validation_error", None),
            ("GNG", "validation_error_winner", "GNG"),
            ("GWR", "validation_error", "GWR"),
            ("STRAGEN on-line", "validation_error", "STRAGEN"),
        )
        for m, key, printed in columns:
            rs = [r for r in runs if r.robot == "two-link" and r.model == m]
            vals = [_history_at(r.net, it, key) for r in rs]
            vals = [v for v in vals if np.isfinite(v)]
            cells.append(_mean_spread(vals, ".5f") if vals else "–")
            if printed is not None:
                cells.append(str(THESIS["table8"][printed][k]))
        lines.append(f"| {it} | " + " | ".join(cells) + " |")
    lines.append("")
    table("puma560", THESIS["puma"], "PUMA 560 (thesis 7.1.1)")
    lines.extend(
        [
            "## Trajectories (energy diffusion, thesis 7.1.2; Figures 28-33)",
            "",
            "Start and goal effector positions: " + "; ".join(f"{k} {v[0]} -> {v[1]}" for k, v in TRAJECTORY.items()) + ".",
            "",
            "| robot | model | nodes on path | effector length | largest node-to-node jump |",
            "|---|---|---|---|---|",
        ]
    )
    for r in runs:
        if r.seed != seeds[0]:
            continue
        if r.path is None:
            lines.append(f"| {r.robot} | {r.model} | unreachable | – | – |")
        else:
            eff = r.path.group("effector")
            length = float(np.linalg.norm(np.diff(eff, axis=0), axis=1).sum())
            lines.append(f"| {r.robot} | {r.model} | {len(r.path)} | {length:.3f} | {r.path.max_jump:.3f} |")
    lines.append("")
    if motion_rows:
        from stragen import thesis_motion

        lines.extend(thesis_motion.section(motion_rows))
    if ancestor_rows:
        from stragen import thesis_ancestors

        t_max = {r: _schedule(r, quick)["STRAGEN on-line"] for r in ("two-link", "puma560")}
        lines.extend(thesis_ancestors.section(ancestor_rows, t_max))
    if animations:
        lines.extend(["## Growth (two-link arm, seed 0)", ""])
        lines.extend(f"- [{Path(a).stem}]({Path(a).name})" for a in animations)
        lines.append("")
    lines.extend(["## Figures", ""])
    lines.extend(f"![{f}]({f})" for f in figures)
    lines.append("")
    return "\n".join(lines)


def motion_comparison(runs: list[Run], quick: bool = False) -> list[tuple[str, str, dict[str, float]]]:
    """Per robot, seed 0's thesis-setting STRAGEN (on-line) map against a
    motion map trained as long on the same data (docs/motion.md), measured
    by :func:`stragen.thesis_motion.measure`."""
    from stragen import thesis_motion
    from stragen.motion import motion_map
    from stragen.robots import Puma560, TwoLink

    rows = []
    for r in runs:
        if r.seed != 0 or r.model != "STRAGEN on-line":
            continue
        robot = TwoLink() if r.robot == "two-link" else Puma560.thesis()
        data = datasets.two_link(seed=0) if r.robot == "two-link" else datasets.puma560(seed=0)
        moving = motion_map(data, robot, _schedule(r.robot, quick)["STRAGEN on-line"], seed=0)
        rows.append((r.robot, "thesis setting", thesis_motion.measure(r.net, data, robot, "effector")))
        rows.append((r.robot, "motion map", thesis_motion.measure(moving, data, robot, "angles")))
    return rows


def ancestor_table(runs: list[Run], quick: bool = False) -> list[dict[str, Any]]:
    """The chapter 3 models on both robots (:mod:`stragen.thesis_ancestors`),
    with seed 0's STRAGEN on-line map as reference."""
    from stragen import thesis_ancestors

    table = []
    for robot in ("two-link", "puma560"):
        ref = next((r.net for r in runs if r.robot == robot and r.seed == 0 and r.model == "STRAGEN on-line"), None)
        table.extend(thesis_ancestors.rows(robot, quick, _schedule(robot, quick)["STRAGEN on-line"], ref))
    return table


def growth_animations(out: Path, quick: bool, log: Callable[[str], None] = print) -> list[str]:
    """One GIF per model of the map growing on the two-link arm (seed 0,
    20 frames; :func:`stragen.plot.animate`), written into ``out``."""
    from stragen import CHL, GCS, GNG, GWR, SOM, TRN, NeuralGas, plot

    data = datasets.two_link(seed=0)
    t = 4_000 if quick else 40_000
    models = {
        "GNG": GNG(features=["effector"], seed=0),
        "GWR": GWR(features=["effector"], seed=0),
        "STRAGEN on-line": Stragen(neighborhood="effector", activity=["effector"], p=P["two-link"], seed=0),
        "SOM": SOM(features=["effector"], seed=0),
        "NeuralGas": NeuralGas(features=["effector"], seed=0),
        "CHL": CHL(features=["effector"], seed=0),
        "TRN": TRN(features=["effector"], seed=0),
        "GCS": GCS(features=["effector"], seed=0),
    }
    written = []
    for name, model in models.items():
        path = out / f"growth-{_slug(name)}.gif"
        log(f"animating {name}")
        plot.animate(model, data, path, t, frames=20)
        written.append(str(path))
    return written


def _slug(text: str) -> str:
    return text.lower().replace(" ", "-")


SWEEP = "sweep"
"""The folder of ``out`` that holds the per-seed training, a sweep (docs/sweeps.md)."""

#: A sweep cell's (model kind, online) -> the comparison's model name.
_NAMES = {("gng", None): "GNG", ("gwr", None): "GWR", ("stragen", True): "STRAGEN on-line", ("stragen", False): "STRAGEN off-line"}


def sweep_config(seeds: int, quick: bool = False) -> dict[str, Any]:
    """The comparison as a sweep configuration (docs/sweeps.md): the cells
    :func:`train_all` trains, for seeds ``0 .. seeds-1``.

    Per robot, GNG on the dataset in degrees and the others in radians, both
    without column periods; each model entry with the robot's dataset and
    its t_max of the schedule; the validation error on the effector over
    4000 (quick) or 40000 samples, to the nearest node and to the model's
    own winner; no planning queries; every map saved (the report's
    figures and Table 8 read them).
    """
    datasets: list[dict[str, Any]] = []
    models: list[dict[str, Any]] = []
    for robot in ("two-link", "puma560"):
        schedule = _schedule(robot, quick)
        degrees = f"{robot}, degrees"
        datasets.append({"name": degrees, "robot": robot, "degrees": True, "periods": False})
        datasets.append({"name": robot, "robot": robot, "periods": False})
        models.append({"model": "gng", "params": dict(HISTORY), "datasets": [degrees], "t_max": schedule["GNG"]})
        models.append(
            {"model": "gwr", "params": {"features": ["effector"], **HISTORY}, "datasets": [robot], "t_max": schedule["GWR"]}
        )
        stragen: dict[str, Any] = {"neighborhood": "effector", "activity": ["effector"], **HISTORY}
        if P[robot] is not None:
            stragen["p"] = P[robot]
        for name, online in (("STRAGEN on-line", True), ("STRAGEN off-line", False)):
            models.append(
                {"model": "stragen", "params": {**stragen, "online": online}, "datasets": [robot], "t_max": schedule[name]}
            )
    return {
        "seeds": seeds,
        "datasets": datasets,
        "models": models,
        "measure": {
            "validation_iterations": 4_000 if quick else 40_000,
            "group": "effector",
            "queries": 0,
            "winner": True,
            "save_models": True,
        },
    }


class IncompleteError(StragenError, RuntimeError):
    """The comparison's sweep left cells unfinished (lost by a cluster:
    rerun to resume) or failed (see its ``error`` column)."""


def _runs_of(out: Path, config: dict[str, Any], rows: list[dict[str, Any]]) -> list[Run]:
    """The :class:`Run` of every cell of a finished comparison sweep: the
    saved map, the row's validation errors and time, and the trajectory of
    Figures 28-33."""
    from stragen.models import load
    from stragen.sweep import expand, load_config
    from stragen.sweep.store import model_file

    cells = {c.id: c for c in expand(load_config(config))}
    runs = []
    for row in rows:
        cell = cells[row["cell_id"]]
        model = _NAMES[cell.model, cell.params.get("online")]
        robot = str(cell.dataset.robot)
        net = load(model_file(out, cell.id))
        start, goal = TRAJECTORY[robot]
        try:
            path = net.plan({"effector": start}, {"effector": goal}, method="diffusion")
        except ValueError:
            path = None  # start and goal in different components of this map
        setting = _SETTINGS[model].format(**net.params)
        runs.append(Run(robot, model, cell.seed, setting, cell.t_max, net, row["validation_error"], row["fit_seconds"], path, row["winner_error"]))
    # train_all's order: robot, seed, model.
    robots = ("two-link", "puma560")
    return sorted(runs, key=lambda r: (robots.index(r.robot), r.seed, MODELS.index(r.model)))


def train_seeds(
    out: str | Path,
    seeds: int,
    *,
    quick: bool = False,
    workers: int | str | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    log: Callable[[str], None] = print,
) -> list[Run]:
    """Train the comparison's models for seeds ``0 .. seeds-1`` as a sweep
    (:func:`sweep_config`) into ``out`` and return their runs, ordered by
    robot, seed and model (as :func:`train_all` returns them per seed).

    The sweep's rows are ``out/results.csv`` (and ``.parquet``), its maps
    ``out/models/``; a rerun resumes (finished cells are not trained again).
    ``workers`` and ``scheduler`` choose the backend as for
    :func:`stragen.sweep.run`.

    Raises
    ------
    IncompleteError
        A cell failed, or a cluster lost cells (rerun to resume).
    """
    import stragen.sweep
    from stragen import checks

    config = sweep_config(checks.integer("seeds", seeds, low=1), quick)
    result = stragen.sweep.run(config, out, workers=workers, scheduler=scheduler, progress=progress, log=log)
    if not result.complete:
        raise IncompleteError(
            f"{result.cells - result.finished} of {result.cells} cells lost by the cluster: run the same command to resume"
        )
    failed = [r for r in result.rows if r["status"] != "ok"]
    if failed:
        first = failed[0]
        raise IncompleteError(
            f"{len(failed)} cells failed (the error column of {result.out / 'results.csv'}), first "
            f"{first['dataset']} {first['model']} seed {first['seed']}: {first['error']}"
        )
    return _runs_of(result.out, config, result.rows)


def run(
    out: str | Path,
    *,
    seeds: int = 1,
    quick: bool = False,
    progress: bool = True,
    log: Callable[[str], None] = print,
    animations: bool = False,
    workers: int | str | None = None,
    scheduler: str | None = None,
) -> Path:
    """Run the whole comparison and write ``out/report.md`` and the figures.

    ``out`` is created if missing; its parent folder must exist. The four
    models of each robot, for every seed, are trained as a sweep
    (:func:`train_seeds`, docs/sweeps.md) into ``out/sweep/``: one row per
    robot, model and seed in ``results.csv`` (and ``results.parquet``),
    figures in ``plots/``, every map in ``models/``. Each cell is logged as
    it finishes, so an interrupted run keeps the cells it completed, and a
    rerun with the same ``out`` resumes (quick and full runs are different
    cells and share the folder). ``workers`` (a LocalCluster) or
    ``scheduler`` (a running Dask cluster) run the cells in parallel, with
    the same results; a script that passes ``workers`` must call this
    under ``if __name__ == "__main__":``. The report is then drawn from
    those maps (Tables 7 and 8 mean ± sample sd over seeds, figures and
    trajectories from seed 0) and adds the motion maps against the thesis
    setting and the chapter 3 models; with ``animations``, one GIF per
    model of its map growing (about 5 s each).

    Returns the report's path.

    Raises
    ------
    InvalidParameterError
        ``seeds`` not an integer >= 1; both ``workers`` and ``scheduler``.
    FileNotFoundError
        The parent folder of ``out`` does not exist.
    SchedulerError
        The scheduler does not answer.
    IncompleteError
        A cell failed, or the cluster lost cells (rerun to resume).
    """
    from stragen import checks, plot
    from stragen.files import check_folder
    from stragen.sweep.runner import choose_backend

    seeds = checks.integer("seeds", seeds, low=1)
    choose_backend(scheduler, workers)  # a bad backend fails before any work
    out = Path(check_folder(out))
    out.mkdir(exist_ok=True)
    old = out / "seeds"
    if old.is_dir():
        log(f"{old}: the per-seed results of an earlier stragen thesis; not used (the seeds now run as a sweep in {out / SWEEP}). Delete it if you no longer need it.")
    start = time.perf_counter()
    runs = train_seeds(out / SWEEP, seeds, quick=quick, workers=workers, scheduler=scheduler, progress=progress, log=log)
    figures = plot.thesis_figures([r for r in runs if r.seed == 0], out)
    from stragen import thesis_chapter3

    log("drawing the chapter 3 examples")
    figures += thesis_chapter3.figures(out, quick)
    log("comparing motion maps with the thesis setting")
    motion_rows = motion_comparison(runs, quick)
    log("training the chapter 3 models")
    ancestor_rows = ancestor_table(runs, quick)
    gifs = growth_animations(out, quick, log) if animations else None
    text = report(
        runs, [Path(f).name for f in figures], quick, time.perf_counter() - start, motion_rows, ancestor_rows, gifs, SWEEP
    )
    path = out / "report.md"
    path.write_text(text, encoding="utf-8")
    return path
