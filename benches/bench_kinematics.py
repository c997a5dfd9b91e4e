"""Batched forward kinematics and dataset generation: how fast, measured.

Run from the repository root after installing the package::

    python benches/bench_kinematics.py            # --quick: fewer repeats

When ``roboticstoolbox-python`` is importable, its PUMA 560
(``roboticstoolbox.models.DH.Puma560``) is timed side by side on the same
configurations: ``DHRobot.fkine(q)`` with an ``(N, 6)`` array (a Python loop
over configurations, timed on at most 10^4 of them) and ``ETS.eval(q)``,
its fastest batch call (C, returns an ``(N, 4, 4)`` array), and the poses
are checked against stragen's. Prints a markdown table; each figure is the
best of several repeats (wall clock, one thread).
"""

from __future__ import annotations

import argparse
import platform
import time
from collections.abc import Callable

import numpy as np

import stragen
from stragen import datasets
from stragen.robots import Puma560


def best_time(fn: Callable[[], object], repeats: int) -> float:
    """Best wall-clock time of ``repeats`` calls, in seconds."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one repeat each")
    args = parser.parse_args()
    reps = 1 if args.quick else 5

    rows: list[tuple[str, str, str, str]] = []  # what, N, time, rate

    def add(what: str, n: int | None, seconds: float, unit: str = "poses/s") -> None:
        rate = f"{n / seconds:,.0f} {unit}" if n else ""
        rows.append((what, f"{n:,}" if n else "", f"{seconds * 1e3:,.1f} ms", rate))

    robot = Puma560.corke()
    rng = np.random.default_rng(0)
    sizes = (100_000, 1_000_000)
    qs = {n: rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(n, 6)) for n in sizes}

    for n in sizes:
        add("stragen `Puma560.corke().fk(q)` -> (N,4,4)", n, best_time(lambda: robot.fk(qs[n]), reps))
    for n in sizes:
        add("stragen `.locate(q)`: elbow, wrist, effector", n, best_time(lambda: robot.locate(qs[n]), reps))

    try:
        import roboticstoolbox as rtb
    except ImportError as err:
        rtb = None
        print(f"roboticstoolbox-python not importable ({err}); its rows are skipped\n")
    if rtb is not None:
        ref = rtb.models.DH.Puma560()
        ets = ref.ets()
        for n in sizes:
            add("roboticstoolbox `ETS.eval(q)` -> (N,4,4)", n, best_time(lambda: ets.eval(qs[n]), reps))
        n_slow = 10_000
        add("roboticstoolbox `DHRobot.fkine(q)` -> SE3", n_slow, best_time(lambda: ref.fkine(qs[sizes[0]][:n_slow]), 1))
        check = qs[sizes[0]][:2000]
        diff_eval = np.max(np.abs(ets.eval(check) - robot.fk(check)))
        diff_fkine = np.max(np.abs(np.asarray(ref.fkine(check[:200]).A) - robot.fk(check[:200])))
        print(f"max |stragen - toolbox| over 2000 poses: eval {diff_eval:.1e}, fkine {diff_fkine:.1e}\n")

    add("`datasets.two_link(seed=0)`", None, best_time(lambda: datasets.two_link(seed=0), reps * 2))
    add("`datasets.puma560(seed=0)`", None, best_time(lambda: datasets.puma560(seed=0), reps * 2))
    n_uniform = 1_000_000
    add(
        "`datasets.uniform(Puma560.corke(), 10**6)`",
        n_uniform,
        best_time(lambda: datasets.uniform(robot, n_uniform, seed=0), max(1, reps // 2)),
        "rows/s",
    )

    print(f"stragen {stragen.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
          f"{platform.machine()}" + (f", roboticstoolbox-python {rtb.__version__}" if rtb else ""))
    print()
    print("| what | N | best time | rate |")
    print("| --- | ---: | ---: | ---: |")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print()
    print(f"two_link(seed=0): {len(datasets.two_link(seed=0))} rows; puma560(seed=0): {len(datasets.puma560(seed=0))} rows")


if __name__ == "__main__":
    main()
