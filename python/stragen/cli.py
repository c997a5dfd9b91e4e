"""The ``stragen`` command line.

One parser with a subcommand per job; each subcommand is one function
``_cmd_<name>(args) -> int``: ``dataset``, ``train``, ``plan``, ``plot``,
``animate``, ``simulate``, ``demo``, ``thesis``, ``sweep``.

User errors (bad arguments, invalid parameters, unwritable paths) print one
line, ``stragen: error: ...``, to stderr and return exit code 2, without a
traceback. Every argument is checked before anything is written.

Output paths: a file (``--out FILE``, ``--plot FILE``) goes into a folder that
must exist; an output folder (``thesis --out DIR``) is created if missing,
but its parent must exist. No command creates parent folders.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from stragen import checks
from stragen.files import check_folder

__all__ = ["main", "build_parser"]


class UsageError(Exception):
    """A user error: reported in one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser that raises :class:`UsageError` instead of exiting."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def _integer(text: str, low: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= {low} (below 2**63), got {text!r}") from None
    try:
        return checks.integer("value", value, low=low)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= {low} (below 2**63), got {text}") from None


def _non_negative_int(text: str) -> int:
    return _integer(text, 0)


def _positive_int(text: str) -> int:
    return _integer(text, 1)


def _samples(text: str) -> int:
    return _integer(text, 2)


def _seed(text: str) -> int:
    try:
        return checks.seed(int(text))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer below 2**64, got {text!r}") from None


def _float(text: str, strict: bool) -> float:
    allowed = f"a finite number {'>' if strict else '>='} 0"
    try:
        return checks.real("value", float(text), low=0.0, strict=strict)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {allowed}, got {text!r}") from None


def _non_negative_float(text: str) -> float:
    return _float(text, strict=False)


def _positive_float(text: str) -> float:
    return _float(text, strict=True)


# ------------------------------------------------------------ subcommands

_ROBOTS = ("two-link", "puma560")


def _cmd_dataset(args: argparse.Namespace) -> int:
    """``stragen dataset two-link|puma560|file|babble --seed N --out FILE [--plot PNG]``."""
    check_folder(args.out)
    if args.plot is not None:
        check_folder(args.plot)
    if args.robot != "babble" and (args.links is not None or args.obstacles is not None):
        raise UsageError("--links and --obstacles apply to 'babble' datasets only")
    if args.robot == "babble":
        ds = _babble(args)
    else:
        ds = _dataset(args)
    ds.save(args.out)
    if not args.quiet:
        print(f"wrote {args.out}: {ds.n_rows} rows x {ds.n_columns} columns ({', '.join(ds.groups)})")
    if args.plot is not None:
        from stragen import plot

        fig = plot.dataset_figure(ds)
        fig.savefig(args.plot, dpi=150)
        if not args.quiet:
            print(f"wrote {args.plot}")
    return 0


def _babble(args: argparse.Namespace):
    """The dataset of ``stragen dataset babble --robot FILE.urdf ...``."""
    from stragen import datasets
    from stragen.obstacles import load_scene
    from stragen.robots import load_robot

    if args.robot_file is None or not args.robot_file.lower().endswith(".urdf"):
        raise UsageError("dataset 'babble' needs --robot FILE.urdf (self-collision is checked with a URDF's geometry)")
    if args.degrees:
        raise UsageError("babble records angles in radians; --degrees applies to the other datasets")
    if args.min_dist is not None:
        raise UsageError("--min-dist applies to puma560 only")
    links = None
    if args.links is not None:
        links = [name.strip() for name in args.links.split(",")]
        if not all(links):
            raise UsageError(f"--links {args.links!r}: expected link names separated by commas")
    scene = load_scene(args.obstacles) if args.obstacles is not None else None
    robot = load_robot(args.robot_file, base=args.base, tip=args.tip)
    n = 10_000 if args.n is None else args.n
    return datasets.babble(robot, n, scene, links=links, seed=args.seed)  # type: ignore[arg-type]


def _dataset(args: argparse.Namespace):
    """The dataset of ``stragen dataset two-link|puma560|file ...``."""
    from stragen import datasets

    if args.n is not None and args.robot_file is None:
        raise UsageError(f"--n applies to 'file' datasets only; {args.robot} has a fixed size")
    if args.robot_file is None and (args.base is not None or args.tip is not None):
        raise UsageError("--base and --tip apply to a URDF --robot FILE only")
    if args.robot_file is not None:
        from stragen.robots import load_robot

        if args.robot != "file":
            raise UsageError("with --robot FILE, name the dataset 'file': stragen dataset file --robot FILE --n N")
        links = {"base": args.base, "tip": args.tip}
        if not args.robot_file.lower().endswith(".urdf") and any(v is not None for v in links.values()):
            raise UsageError("--base and --tip apply to a URDF --robot FILE only")
        robot = load_robot(args.robot_file, **links)
        ds = datasets.uniform(robot, 10_000 if args.n is None else args.n, seed=args.seed, degrees=args.degrees)
    elif args.robot == "file":
        raise UsageError("dataset 'file' needs --robot FILE (a DH table in JSON or TOML, or a URDF file)")
    elif args.robot == "two-link":
        if args.min_dist is not None:
            raise UsageError("--min-dist applies to puma560 only")
        ds = datasets.two_link(seed=args.seed, degrees=args.degrees)
    else:
        kwargs = {} if args.min_dist is None else {"min_dist": args.min_dist}
        ds = datasets.puma560(seed=args.seed, degrees=args.degrees, **kwargs)
    return ds


_MODELS = ("stragen", "gng", "gwr")


def _load_data(path: str):
    """A Dataset from an .npz file written by ``stragen dataset``."""
    from stragen.datasets import Dataset

    return Dataset.load(path)


def _cmd_train(args: argparse.Namespace) -> int:
    """``stragen train DATA.npz --model stragen|gng|gwr --t-max N --out NET.json``."""
    import stragen

    check_folder(args.out)
    ds = _load_data(args.data)
    groups = None
    if args.groups is not None:
        groups = [g.strip() for g in args.groups.split(",")]
        if not all(groups):
            raise UsageError(f"--groups {args.groups!r}: expected group names separated by commas; groups: {', '.join(ds.groups)}")
        unknown = [g for g in groups if g not in ds.groups and g != "all"]
        if unknown:
            raise UsageError(f"--groups: unknown group {unknown[0]!r}; groups: {', '.join(ds.groups)}")
    if args.model == "stragen":
        kwargs = {"online": not args.offline}
        if groups:
            kwargs["neighborhood"] = groups[0]
            kwargs["activity"] = groups
        if args.p is not None:
            kwargs["p"] = args.p
        net = stragen.Stragen(seed=args.seed, **kwargs)
    else:
        if args.offline or args.p is not None:
            raise UsageError("--offline and --p apply to --model stragen only")
        cls = stragen.GNG if args.model == "gng" else stragen.GWR
        net = cls(features=groups, seed=args.seed)
    net.fit(ds, args.t_max, progress=not args.quiet)
    # Measured before saving: a failure here leaves --out untouched.
    err = net.validation_error(ds, args.validation_iterations, group="effector" if "effector" in ds.groups else None)
    net.save(args.out)
    if not args.quiet:
        print(f"wrote {args.out}: {net.n_nodes} nodes, {net.n_edges} edges, validation error {err:.5f}")
    return 0


def _target(text: str, groups: dict[str, list[int]]) -> object:
    """A plan target from the command line: ``N`` (a node), ``x,y[,z]`` (an
    effector position), ``group=v1,v2,...`` or a full state ``v1,...,vD``."""
    text = text.strip()
    group = None
    if "=" in text:
        group, text = (part.strip() for part in text.split("=", 1))
    if group is None and text.isdigit():
        node = int(text)
        if node > checks.INT64_MAX:
            raise UsageError(f"bad target {text!r}: a node index is at most 2**63 - 1")
        return node
    fields = [v.strip() for v in text.split(",")]
    if not all(fields):
        raise UsageError(f"bad target {text!r}: expected numbers separated by commas, with no empty field")
    try:
        values = [float(v) for v in fields]
    except ValueError:
        raise UsageError(f"bad target {text!r}: expected numbers separated by commas") from None
    if not all(math.isfinite(v) for v in values):
        raise UsageError(f"bad target {text!r}: every value must be a finite number")
    if group is None:
        if "effector" in groups and len(values) == len(groups["effector"]):
            group = "effector"
        else:
            return values
    return {group: values}


_TIMED_SUFFIXES = (".json", ".csv")


def _rate_limits(text: str) -> list[float]:
    """``--vmax`` / ``--amax``: one positive number, or one per joint separated by commas."""
    fields = [v.strip() for v in text.split(",")]
    try:
        values = [float(v) for v in fields]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0 or numbers separated by commas, got {text!r}") from None
    if not all(math.isfinite(v) and v > 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected finite numbers > 0 (joint limits), got {text!r}")
    return values


def _plan_robot(spec: str):
    """The robot of ``plan --robot``: a dataset's preset, a DH file or a URDF
    file with a single leaf below its root."""
    from stragen.robots import Puma560, TwoLink, load_robot

    if spec == "two-link":
        return TwoLink()
    if spec == "puma560":
        return Puma560.thesis()
    if spec.lower().endswith((".json", ".toml", ".urdf")):
        return load_robot(spec)
    raise UsageError(f"--robot {spec!r}: expected two-link, puma560, a DH table file (.json or .toml) or a URDF file")


def _path_waypoints(net, path, robot):
    """The path's joint waypoints in radians, continuous: node angles, each
    joint that turns the full circle unwrapped (no 2 pi jumps)."""
    import numpy as np

    if "angles" not in path.groups:
        raise UsageError("the map has no 'angles' group: no joint trajectory to time")
    cols = path.groups["angles"]
    q = np.array(path.states[:, cols], dtype=np.float64)
    units = net.column_units
    degrees = np.array([units[c] == "deg" for c in cols])
    q[:, degrees] = np.radians(q[:, degrees])
    if robot is not None:
        if robot.dof != q.shape[1]:
            raise UsageError(f"--robot {robot.name} has {robot.dof} joints; the map has {q.shape[1]} angles")
        lim = np.asarray(robot.qlim, dtype=np.float64)
        periodic = (lim[:, 1] - lim[:, 0]) >= 2 * np.pi * (1 - 1e-9)
        q[:, periodic] = np.unwrap(q[:, periodic], axis=0)
    return q


def _scene_file(path: str) -> list:
    """Obstacles from a JSON file: a list of ``{"type": ..., ...}`` shapes
    (:func:`stragen.obstacles.from_dict`)."""
    import json

    from stragen.obstacles import from_dict

    try:
        with open(path, encoding="utf-8") as f:
            items = json.load(f)
    except OSError as exc:
        raise UsageError(f"--obstacles {path!r}: {exc.strerror or exc}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise UsageError(f"--obstacles {path!r}: not a JSON file ({exc})") from None
    if not isinstance(items, list):
        raise UsageError(f"--obstacles {path!r}: expected a JSON list of shapes, got {type(items).__name__}")
    out = []
    for k, item in enumerate(items):
        if not isinstance(item, dict):
            raise UsageError(f"--obstacles {path!r}: shape {k} is not a JSON object")
        try:
            out.append(from_dict(item))
        except (ValueError, KeyError, TypeError) as exc:
            raise UsageError(f"--obstacles {path!r}: shape {k}: {exc}") from None
    return out


def _motion_state(target, net, robot):
    """A motion planner's start, goal or via state for a command-line target:
    a node's or a full state's angles (radians), ``angles=...`` as given in
    the map's angle unit, an effector position solved by inverse kinematics."""
    import numpy as np

    groups = net.groups
    cols = groups["angles"]
    degrees = bool(net.column_units) and net.column_units[cols[0]] == "deg"

    def joints(values):
        q = np.zeros(robot.dof)
        q[: len(cols)] = np.radians(values) if degrees else values
        return q

    if isinstance(target, int):
        if target >= net.n_nodes:
            raise UsageError(f"node {target} does not exist (the map has {net.n_nodes} nodes)")
        return joints(net.nodes[target, cols])
    if isinstance(target, dict):
        (group, values), = target.items()
        if group == "effector":
            return {"effector": values}
        if group == "angles":
            if len(values) != len(cols):
                raise UsageError(f"angles={values}: the map has {len(cols)} angles")
            return joints(np.asarray(values, dtype=float))
        raise UsageError(f"a motion target is a node, an effector position, angles=... or a full state; got {group}=...")
    if len(target) != len(net.nodes[0]):
        raise UsageError(f"a full state has {len(net.nodes[0])} values; got {len(target)}")
    return joints(np.asarray(target, dtype=float)[cols])


def _plan_motion(args: argparse.Namespace, net, robot):
    """A free, exact motion through the command line's stops, legs joined
    continuously (a periodic joint may end whole turns from where it was
    asked)."""
    import numpy as np

    from stragen.motion import Motion, MotionPlanner

    if "angles" not in net.groups:
        raise UsageError("the map has no 'angles' group: no joint motion to plan")
    if len(net.groups["angles"]) != robot.dof:
        raise UsageError(f"--robot {robot.name} has {robot.dof} joints; the map has {len(net.groups['angles'])} angles")
    planner = MotionPlanner(net, robot, args.scene, padding=args.padding)
    groups = net.groups
    stops = [_target(t, groups) for t in (args.start, *args.via, args.goal)]
    states = [_motion_state(t, net, robot) for t in stops]
    legs = [planner.plan(a, b) for a, b in zip(states, states[1:])]
    q = legs[0].q
    for leg in legs[1:]:
        q = np.vstack([q, leg.q[1:] + (q[-1] - leg.q[0])])
    whole = Motion(
        q=q,
        nodes=np.concatenate([leg.nodes for leg in legs]),
        length=sum(leg.length for leg in legs),
        found_length=sum(leg.found_length for leg in legs),
        searches=sum(leg.searches for leg in legs),
        states_checked=sum(leg.states_checked for leg in legs),
        motions_checked=sum(leg.motions_checked for leg in legs),
    )
    return planner, whole


def _write_timed(args: argparse.Namespace, net, path, robot) -> None:
    """Time the planned path within the joint limits and write ``--out``."""
    import numpy as np

    from stragen import export
    from stragen.exceptions import StragenError
    from stragen.timing import time_parameterize

    planner = motion = None
    if robot is not None:
        planner, motion = _plan_motion(args, net, robot)
        q = motion.q
    else:
        q = _path_waypoints(net, path, robot)
    if q.shape[0] == 1:
        q = np.vstack([q, q])  # start = goal: a trajectory that stays in place
    vmax = args.vmax if args.vmax is not None else robot.vmax
    amax = args.amax if args.amax is not None else robot.amax
    if vmax is None or amax is None:
        raise UsageError(f"--robot {robot.name} has no joint rate limits: give --vmax and --amax")
    if args.vmax is not None and len(args.vmax) == 1:
        vmax = args.vmax[0]
    if args.amax is not None and len(args.amax) == 1:
        amax = args.amax[0]
    try:
        if planner is not None and motion is not None:
            timed = planner.time(motion, vmax, amax, samples=args.samples)
        else:
            timed = time_parameterize(q, vmax, amax, samples=args.samples)
    except (ValueError, StragenError, ImportError) as exc:
        raise UsageError(f"timing the path: {exc}") from None
    if args.out.lower().endswith(".csv"):
        export.save_csv(timed, args.out)
    else:
        export.save_json(timed, args.out)
    if not args.quiet:
        ratio = timed.limit_ratio or {}
        print(
            f"wrote {args.out}: {len(timed)} points, {timed.duration:.6g} s, stretch {timed.stretch:.6g}, "
            f"largest ratio to the limits: velocity {ratio['velocity'].max(initial=0):.4g}, "
            f"acceleration {ratio['acceleration'].max(initial=0):.4g}"
        )


def _cmd_plan(args: argparse.Namespace) -> int:
    """``stragen plan NET.json --start ... --goal ... [--via ...] [--out TRAJ.json|TRAJ.csv]``."""
    import stragen

    for out in (args.out, args.plot, args.nodes):
        if out is not None:
            check_folder(out)
    robot = None
    if args.out is not None:
        if not args.out.lower().endswith(_TIMED_SUFFIXES):
            raise UsageError(f"--out {args.out!r}: a timed trajectory is written as .json or .csv")
        if args.robot is None and (args.vmax is None or args.amax is None):
            raise UsageError("--out times the path: give --robot two-link|puma560|FILE, or both --vmax and --amax")
        if args.robot is not None:
            robot = _plan_robot(args.robot)
    elif args.robot is not None or args.vmax is not None or args.amax is not None or args.samples is not None:
        raise UsageError("--robot, --vmax, --amax and --samples time the path for --out FILE.json|FILE.csv; give --out")
    if (args.obstacles is not None or args.padding != 0.0) and robot is None:
        raise UsageError("--obstacles and --padding shape the motion of --robot ... --out FILE; give both")
    # Read before any planning, so that a bad scene file fails first.
    args.scene = _scene_file(args.obstacles) if args.obstacles else []
    net = stragen.load(args.net)
    groups = net.groups
    path = net.plan(
        _target(args.start, groups),
        _target(args.goal, groups),
        [_target(v, groups) for v in args.via],
        method=args.method,
        criterion=args.criterion,
    )
    if not args.quiet:
        print(f"{path.method} path: {len(path)} nodes, length {path.length:.6g} ({path.criterion})")
        cols = list(groups)
        print("node," + ",".join(f"{g}" for g in cols))
        for node, state in zip(path.nodes, path.states):
            cells = [" ".join(f"{v:.6g}" for v in state[groups[g]]) for g in cols]
            print(f"{node}," + ",".join(cells))
    if args.out:
        _write_timed(args, net, path, robot)
    if args.nodes:
        from stragen.interop import path_to_csv

        path_to_csv(net, path, args.nodes)
    if args.plot:
        from stragen import plot

        group = args.group or ("effector" if "effector" in groups else next(iter(groups)))
        plot.path(net, path, group).savefig(args.plot, dpi=150)
        if not args.quiet:
            print(f"wrote {args.plot}")
    return 0


_ANIMATED = {
    "stragen": "Stragen",
    "gng": "GNG",
    "gwr": "GWR",
    "som": "SOM",
    "ng": "NeuralGas",
    "chl": "CHL",
    "trn": "TRN",
    "gcs": "GCS",
}


def _cmd_animate(args: argparse.Namespace) -> int:
    """``stragen animate DATA.npz --model M --t-max N --out GROWTH.gif|.mp4``."""
    import stragen
    from stragen import plot
    from stragen.animation import SUFFIXES, check_out

    if not args.out.lower().endswith(SUFFIXES):
        raise UsageError(f"--out {args.out!r}: an animation is written as .gif or .mp4")
    check_folder(args.out)
    try:
        check_out(args.out)
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    ds = _load_data(args.data)
    if args.group not in ds.groups:
        raise UsageError(f"--group {args.group!r}: not a group of the dataset; groups: {', '.join(ds.groups)}")
    model = getattr(stragen, _ANIMATED[args.model])(seed=args.seed)
    net = plot.animate(model, ds, args.out, args.t_max, frames=args.frames, group=args.group, fps=args.fps)
    if not args.quiet:
        print(f"wrote {args.out}: {args.frames} frames, {net.n_nodes} nodes, {net.n_edges} edges")
    return 0


def _link_pair(text: str) -> tuple[str, str]:
    """``--disable LINK_A,LINK_B``."""
    fields = [v.strip() for v in text.split(",")]
    if len(fields) != 2 or not all(fields):
        raise argparse.ArgumentTypeError(f"expected two link names separated by a comma, got {text!r}")
    return fields[0], fields[1]


def _cmd_demo(args: argparse.Namespace) -> int:
    """``stragen demo --out DIR [--queries N] [--seed S] [--no-animation]``."""
    from stragen import demo

    for module, extra in (("pybullet", "sim"), ("toppra", "motion")):
        try:
            __import__(module)
        except ImportError:
            raise UsageError(f'stragen demo needs {module}: pip install "stragen[{extra}]"') from None
    log = (lambda _text: None) if args.quiet else print
    path = demo.run(args.out, queries=args.queries, seed=args.seed, animate=not args.no_animation, log=log)
    log(f"wrote {path}")
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    """``stragen simulate --robot FILE.urdf --trajectory TRAJ.json|.csv [--obstacles SCENE] [--out RUN.gif]``."""
    import json

    from stragen import export, sim
    from stragen.animation import SUFFIXES, check_out
    from stragen.obstacles import load_scene
    from stragen.robots import load_robot

    if not args.robot.lower().endswith(".urdf"):
        raise UsageError(f"--robot {args.robot!r}: execution loads a URDF file (.urdf) into PyBullet")
    if not args.trajectory.lower().endswith(_TIMED_SUFFIXES):
        raise UsageError(f"--trajectory {args.trajectory!r}: a timed trajectory is a .json or .csv file (stragen plan --out)")
    for out in (args.out, args.report):
        if out is not None:
            check_folder(out)
    if args.out is not None:
        if not args.out.lower().endswith(SUFFIXES):
            raise UsageError(f"--out {args.out!r}: the run is written as .gif or .mp4")
        try:
            check_out(args.out)
        except ImportError as exc:
            raise UsageError(str(exc)) from None
    if args.report is not None and not args.report.lower().endswith(".json"):
        raise UsageError(f"--report {args.report!r}: the report is written as .json")
    try:
        import pybullet  # noqa: F401
    except ImportError:
        raise UsageError('stragen simulate needs pybullet: pip install "stragen[sim]"') from None
    robot = load_robot(args.robot, base=args.base, tip=args.tip, limits=args.limits)
    if args.vmax is not None or args.amax is not None:
        def limit(values):
            return None if values is None else (values[0] if len(values) == 1 else values)

        robot = robot.with_limits(vmax=limit(args.vmax), amax=limit(args.amax))
    trajectory = export.load(args.trajectory)
    scene = load_scene(args.obstacles) if args.obstacles is not None else None
    pairs = None
    if args.disable:  # in addition to the default pairs
        default = getattr(robot, "disabled_pairs", None)
        pairs = [*(sim.adjacent_pairs(robot) if default is None else default), *args.disable]
    report = sim.execute(
        robot, trajectory, scene, rate=args.rate, hold=args.hold, gif=args.out, fps=args.fps, disabled_pairs=pairs
    )
    if args.report is not None:
        from stragen.files import write_atomic

        text = json.dumps(report.to_dict(), indent=1, allow_nan=False) + "\n"
        write_atomic(args.report, lambda f: f.write(text.encode("utf-8")))
    if not args.quiet:
        print(report.summary())
        if args.report is not None:
            print(f"wrote {args.report}")
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    """``stragen plot NET.json --out FILE.png [--group G] [--history KEY]``."""
    import stragen
    from stragen import plot

    check_folder(args.out)
    net = stragen.load(args.net)
    if net.n_nodes == 0:
        raise UsageError(f"{args.net} holds an untrained model: no map to draw (train it with 'stragen train')")
    if args.history:
        fig = plot.history({type(net).__name__: net}, args.history)
    else:
        group = args.group or ("effector" if "effector" in net.groups else next(iter(net.groups), "all"))
        fig = plot.network(net, group)
    fig.savefig(args.out, dpi=150)
    if not args.quiet:
        print(f"wrote {args.out}")
    return 0


def _cmd_thesis(args: argparse.Namespace) -> int:
    """``stragen thesis --out DIR [--seeds N] [--quick] [--workers N | --scheduler ADDR]``."""
    from stragen import thesis

    log = (lambda _msg: None) if args.quiet else (lambda msg: print(msg, file=sys.stderr))
    try:
        path = thesis.run(
            args.out,
            seeds=args.seeds,
            quick=args.quick,
            progress=not args.quiet,
            log=log,
            animations=args.animations,
            workers=args.workers,
            scheduler=args.scheduler,
        )
    except ImportError as exc:  # the Dask backend without the sweep extra
        raise UsageError(str(exc)) from None
    except thesis.IncompleteError as exc:  # lost or failed cells: no report
        print(f"stragen: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {path}")
    return 0


def _workers(text: str) -> int | str:
    """``--workers``: a count >= 1, or ``auto`` (one per core)."""
    return "auto" if text == "auto" else _integer(text, 1)


def _cmd_sweep(args: argparse.Namespace) -> int:
    """``stragen sweep CONFIG.toml --out DIR [--scheduler ADDR | --workers N]``."""
    from stragen import sweep

    log = (lambda _msg: None) if args.quiet else (lambda msg: print(msg, file=sys.stderr))
    try:
        result = sweep.run(args.config, args.out, scheduler=args.scheduler, workers=args.workers, progress=not args.quiet, log=log)
    except ImportError as exc:  # the Dask backend without the sweep extra
        raise UsageError(str(exc)) from None
    tables = " and ".join(str(p) for p in result.tables)
    print(
        f"wrote {tables}: {result.finished} of {result.cells} cells finished "
        f"({result.ran} run now, {result.failed} with an error in the 'error' column)"
    )
    if result.plots and not args.quiet:
        print(f"wrote {len(result.plots)} figures into {result.out / 'plots'}")
    if not result.complete:
        print(f"stragen: {result.cells - result.finished} cells lost by the cluster: run the same command to resume", file=sys.stderr)
        return 1
    return 0


def _default_p() -> float:
    """STRAGEN's default P, as the core defines it."""
    import stragen

    return float(stragen.Stragen().params["p"])


def build_parser() -> argparse.ArgumentParser:
    """The ``stragen`` argument parser, one subparser per subcommand."""
    from stragen import __version__

    parser = _Parser(
        prog="stragen",
        description="Growing self-organizing networks that map a robot's state space.",
    )
    parser.add_argument("--version", action="version", version=f"stragen {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser(
        "dataset",
        help="generate a thesis dataset (.npz) and optionally plot it",
        description=(
            "Generate the two-link (thesis 2.2.3) or PUMA 560 (thesis 2.3.3) dataset, uniform samples of a robot "
            "file ('file'), or collision-free samples of a URDF robot ('babble')."
        ),
    )
    p.add_argument(
        "robot",
        choices=(*_ROBOTS, "file", "babble"),
        help="which dataset ('file': uniform samples of --robot FILE; 'babble': collision-free ones of FILE.urdf)",
    )
    p.add_argument(
        "--robot", dest="robot_file", metavar="FILE", help="a DH table in JSON or TOML, or a URDF file (see stragen.robots.load_robot)"
    )
    p.add_argument("--base", metavar="LINK", help="a URDF robot's base link (default: the root)")
    p.add_argument("--tip", metavar="LINK", help="a URDF robot's tip link (default: the only leaf below the base)")
    p.add_argument("--n", type=_positive_int, default=None, help="rows for a --robot FILE dataset, >= 1 (default 10000)")
    p.add_argument("--links", metavar="A,B", help="babble: links whose positions get columns, separated by commas")
    p.add_argument(
        "--obstacles",
        metavar="SCENE",
        help="babble: the scene (.json or .toml), a list of shapes or {\"padding\": p, \"shapes\": [...]}",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    p.add_argument("--out", required=True, metavar="FILE.npz", help="output file")
    p.add_argument("--plot", metavar="FILE.png", help="also write a scatter plot of the effector positions")
    p.add_argument("--degrees", action="store_true", help="record angles in degrees (default radians)")
    p.add_argument(
        "--min-dist",
        type=_non_negative_float,
        default=None,
        metavar="X",
        help="puma560: minimum distance between kept effector positions (default 0.15)",
    )
    p.set_defaults(handler=_cmd_dataset)

    p = sub.add_parser(
        "train",
        help="train a network on a dataset file and save it (.json)",
        description="Train STRAGEN, GNG or GWR on a dataset written by 'stragen dataset'.",
    )
    p.add_argument("data", metavar="DATA.npz", help="dataset file")
    p.add_argument("--model", choices=_MODELS, default="stragen", help="which network (default stragen)")
    p.add_argument("--t-max", type=_non_negative_int, default=40_000, help="training iterations (default 40000)")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    p.add_argument(
        "--groups",
        metavar="G[,G...]",
        help="STRAGEN: neighbourhood group then activity groups (default effector); GNG/GWR: features (default all)",
    )
    p.add_argument(
        "--p",
        type=_positive_float,
        default=None,
        help=f"STRAGEN insertion distance P, > 0 (default {_default_p():g}, calibrated on thesis Table 7)",
    )
    p.add_argument("--offline", action="store_true", help="STRAGEN: off-line pruning phase instead of on-line pruning")
    p.add_argument(
        "--validation-iterations",
        type=_non_negative_int,
        default=40_000,
        help="samples for the reported validation error (default 40000, thesis 7.1.3)",
    )
    p.add_argument("--out", required=True, metavar="NET.json", help="output model file")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    p.set_defaults(handler=_cmd_train)

    p = sub.add_parser(
        "plan",
        help="plan a trajectory over a trained map",
        description=(
            "Plan from START to GOAL (through VIA points in order) over a map saved by 'stragen train'. "
            "A target is a node index (N), an effector position (x,y[,z]), group=v1,v2,... or a full state."
        ),
    )
    p.add_argument("net", metavar="NET.json", help="trained model file")
    p.add_argument("--start", required=True, help="start target")
    p.add_argument("--goal", required=True, help="goal target")
    p.add_argument("--via", action="append", default=[], help="via-point target (repeatable, in order)")
    p.add_argument("--method", choices=("diffusion", "dijkstra", "astar", "bfs"), default="diffusion", help="planner (default diffusion)")
    p.add_argument("--criterion", default=None, help="edge cost: a group name or 'hops' (default effector)")
    p.add_argument(
        "--out",
        metavar="TRAJ.json|TRAJ.csv",
        help=(
            "write a timed ROS 2 JointTrajectory (JSON or CSV): with --robot, a free motion from the exact start "
            "to the exact goal (stragen.motion; effector targets by inverse kinematics), else the path's node angles"
        ),
    )
    p.add_argument(
        "--robot",
        metavar="two-link|puma560|FILE",
        help="the map's robot, for --out: its default joint limits and which joints turn the full circle",
    )
    p.add_argument("--vmax", type=_rate_limits, metavar="V[,V...]", help="joint velocity limits for --out, rad/s (one, or one per joint)")
    p.add_argument("--amax", type=_rate_limits, metavar="A[,A...]", help="joint acceleration limits for --out, rad/s^2 (one, or one per joint)")
    p.add_argument("--samples", type=_samples, default=None, help="points in --out (default one every 10 ms)")
    p.add_argument(
        "--obstacles",
        metavar="SCENE.json",
        help="with --robot and --out: a JSON list of shapes the motion avoids ({\"type\": \"disc\", \"center\": [x, y], \"radius\": r}, ...)",
    )
    p.add_argument("--padding", type=float, default=0.0, help="with --obstacles: distance the links keep from them (default 0)")
    p.add_argument("--nodes", metavar="PATH.csv", help="write the path's nodes and states as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="draw the path on the map")
    p.add_argument("--group", help="group to draw (default effector)")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.set_defaults(handler=_cmd_plan)

    p = sub.add_parser(
        "plot",
        help="draw a trained map or its training history",
        description="Draw a map saved by 'stragen train' (nodes and edges on a group) or one history series.",
    )
    p.add_argument("net", metavar="NET.json", help="trained model file")
    p.add_argument("--out", required=True, metavar="FILE.png", help="output image")
    p.add_argument("--group", help="group to draw (default effector)")
    p.add_argument("--history", choices=("validation_error", "nodes", "edges"), help="plot this history series instead")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.set_defaults(handler=_cmd_plot)

    p = sub.add_parser(
        "animate",
        help="train a model and write a GIF (or MP4) of its map growing",
        description="Train a model on a dataset and write an animation of the map growing, one frame per part of the training.",
    )
    p.add_argument("data", metavar="DATA.npz", help="dataset file")
    p.add_argument("--model", choices=tuple(_ANIMATED), default="stragen", help="which network (default stragen, on-line)")
    p.add_argument("--t-max", type=_positive_int, default=40_000, help="training iterations (default 40000)")
    p.add_argument("--frames", type=_positive_int, default=40, help="frames, one per equal part of the training (default 40)")
    p.add_argument("--fps", type=_positive_int, default=8, help="frames per second (default 8)")
    p.add_argument("--group", default="effector", help="group to draw (default effector)")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    p.add_argument("--out", required=True, metavar="GROWTH.gif|GROWTH.mp4", help="output animation (MP4 needs imageio-ffmpeg)")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.set_defaults(handler=_cmd_animate)

    p = sub.add_parser(
        "simulate",
        help="execute a timed trajectory on a URDF robot in PyBullet and report errors, contacts and limits",
        description=(
            "Load the URDF and the scene into PyBullet, follow the trajectory (stragen plan --out) with the joint "
            "position motors, and report the largest tracking error, every penetrating contact and whether the "
            "joint limits held (docs/simulation.md). Needs pybullet: pip install 'stragen[sim]'."
        ),
    )
    p.add_argument("--robot", required=True, metavar="FILE.urdf", help="the robot's URDF file")
    p.add_argument("--base", metavar="LINK", help="the chain's base link (default: the root)")
    p.add_argument("--tip", metavar="LINK", help="the chain's tip link (default: the only leaf below the base)")
    p.add_argument("--trajectory", required=True, metavar="TRAJ.json|TRAJ.csv", help="a timed trajectory (stragen plan --out)")
    p.add_argument(
        "--obstacles",
        metavar="SCENE.json|SCENE.toml",
        help="the scene, in the robot's base frame: a list of shapes or {\"padding\": p, \"shapes\": [...]}",
    )
    p.add_argument("--out", metavar="RUN.gif|RUN.mp4", help="write an animation of the run (MP4 needs imageio-ffmpeg)")
    p.add_argument("--report", metavar="REPORT.json", help="write the full report as JSON")
    p.add_argument("--rate", type=_positive_float, default=240.0, help="simulation steps per second (default 240)")
    p.add_argument("--hold", type=_non_negative_float, default=0.0, help="seconds simulated after the end, the goal held (default 0)")
    p.add_argument("--fps", type=_positive_float, default=25.0, help="animation frames per simulated second (default 25)")
    p.add_argument(
        "--limits",
        metavar="LIMITS.toml",
        help="a joint limits file (MoveIt's key names; default: the one stragen ships for the robot, if any)",
    )
    p.add_argument(
        "--vmax", type=_rate_limits, metavar="V[,V...]", help="joint velocity limits to check, rad/s (default: --limits, else the URDF's)"
    )
    p.add_argument(
        "--amax", type=_rate_limits, metavar="A[,A...]", help="joint acceleration limits to check, rad/s^2 (default: --limits, else 1)"
    )
    p.add_argument(
        "--disable",
        type=_link_pair,
        action="append",
        metavar="LINK_A,LINK_B",
        help="a link pair whose self-contacts are not checked, besides the links joined by a joint (repeatable)",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.set_defaults(handler=_cmd_simulate)

    p = sub.add_parser(
        "demo",
        help="the Panda plans around a box on a table and executes the motions in PyBullet",
        description=(
            "Learn a map of the Franka Panda (pybullet_data) from collision-free configurations, plan queries "
            "between poses above a table on either side of a box with 1 cm padding, time them within the "
            "Panda's limits, execute them in PyBullet and write DIR/report.md and DIR/run.gif "
            "(docs/simulation.md, 'The demo'). Needs pip install 'stragen[sim,motion]'."
        ),
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing; its parent must exist)")
    p.add_argument("--queries", type=_positive_int, default=20, help="queries (default 20)")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the data, the map and the queries (default 0)")
    p.add_argument("--no-animation", action="store_true", help="do not write run.gif")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    p.set_defaults(handler=_cmd_demo)

    p = sub.add_parser(
        "thesis",
        help="reproduce the thesis's Tables 7 and 8 and Figures 26-36",
        description="Train GNG, GWR and STRAGEN on both thesis datasets and write report.md and PNG figures.",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing; its parent must exist)")
    p.add_argument(
        "--seeds",
        type=_positive_int,
        default=1,
        help="number of seeds (default 1): one sweep cell per robot, model and seed in DIR/sweep, each kept as it "
        "finishes, so a rerun resumes",
    )
    p.add_argument("--quick", action="store_true", help="a tenth of the iterations: every step, every file, fast")
    p.add_argument("--animations", action="store_true", help="also write one GIF per model of its map growing (two-link arm; about 40 s)")
    p.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="train the seeds on a running Dask scheduler, tcp://HOST:PORT (default: $DASK_SCHEDULER_ADDRESS if set)",
    )
    p.add_argument("--workers", type=_workers, metavar="N|auto", help="train the seeds on a LocalCluster of N worker processes")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(handler=_cmd_thesis)

    p = sub.add_parser(
        "sweep",
        help="train and measure a grid of maps (datasets x models x parameters x t_max x seeds)",
        description=(
            "Run the sweep a TOML file describes (docs/sweeps.md): one map per cell, measured, one row per cell "
            "in DIR/results.csv and results.parquet, summary figures in DIR/plots. Rerunning resumes: finished "
            "cells are skipped. Serial by default; on Dask with --workers or --scheduler (pip install 'stragen[sweep]')."
        ),
    )
    p.add_argument("config", metavar="CONFIG.toml", help="sweep configuration")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing; its parent must exist)")
    p.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="a running Dask scheduler, tcp://HOST:PORT (default: $DASK_SCHEDULER_ADDRESS if set, else no cluster)",
    )
    p.add_argument("--workers", type=_workers, metavar="N|auto", help="run on a LocalCluster of N worker processes (auto: one per core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or messages")
    p.set_defaults(handler=_cmd_sweep)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``stragen`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (``sys.argv[1:]`` by default).

    Returns
    -------
    int
        0 on success, 2 on a user error (one line on stderr), 130 when
        interrupted, 1 when a sweep leaves cells its cluster lost
        (rerunning it resumes) or the thesis's sweep has failed cells.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        handler: Callable[[argparse.Namespace], int] = args.handler
        return handler(args)
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    except (UsageError, ValueError, OSError, OverflowError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
            message = f"{exc.strerror}: {exc.filename}"
        print(f"stragen: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stragen: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
