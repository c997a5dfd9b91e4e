"""Peak memory of a fit against the data's size: the speed issue's item 7.

Run from the repository root after installing the package::

    python benches/bench_memory.py [--rows 5000000] [--iterations 20000] [--models GNG,GWR]
                                   [--history-off] [--dataset]

Each model fits, in a fresh subprocess, on an ``(L, 15)`` float64 array
(uniform random values, seed 0; groups ``joints`` 0-5, ``effector`` 6-8,
``velocity`` 9-14), with its defaults (the history on) and ``--iterations``
signals: memory is the point, not the map. The child reports

* **extra copies**: its peak resident memory (``ru_maxrss``) minus its
  resident memory right after creating the array, over the array's bytes:
  how many copies of the data the fit holds at its peak beyond the array
  itself (the trained model included);
* **fit time** (wall clock, seconds).

``--history-off`` fits with ``history_every=0`` (the history's validation
stream babbles over the validation columns, a transient copy of them).
``--dataset`` measures instead ``datasets.uniform(Puma560.corke(), L)``
(15 columns): its peak above the output array, in copies of the output.

Prints a markdown table. A benchmark, not a test: nothing is asserted.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

COLUMNS = 15
GROUPS = {"joints": list(range(6)), "effector": [6, 7, 8], "velocity": list(range(9, 15))}
MODELS = ("GNG", "GWR", "STRAGEN on-line", "STRAGEN off-line", "SOM", "NeuralGas", "CHL", "TRN", "GCS")


def build(name: str, history: bool):
    """The model ``name`` with its defaults (the seed fixed)."""
    import stragen

    kw = {} if history else {"history_every": 0}
    if name == "STRAGEN on-line":
        return stragen.Stragen(seed=0, **kw)
    if name == "STRAGEN off-line":
        return stragen.Stragen(seed=0, online=False, **kw)
    return getattr(stragen, name)(seed=0, **kw)


def rss_bytes() -> int:
    """Resident memory now (Linux ``/proc``), in bytes."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * resource.getpagesize()


def dataset_child(rows: int) -> dict:
    """Generates ``rows`` uniform PUMA rows; memory and time, as a dict."""
    from stragen import datasets
    from stragen.robots import Puma560

    robot = Puma560.corke()
    datasets.uniform(robot, 10, seed=0)  # imports and first-call set-up
    base = rss_bytes()
    t0 = time.perf_counter()
    ds = datasets.uniform(robot, rows, seed=0)
    seconds = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return {
        "model": "uniform(Puma560)",
        "rows": rows,
        "data_mb": ds.data.nbytes / 1e6,
        "peak_extra_mb": (peak - base - ds.data.nbytes) / 1e6,
        "copies": (peak - base - ds.data.nbytes) / ds.data.nbytes,
        "seconds": seconds,
        "nodes": "-",
    }


def child(name: str, rows: int, iterations: int, history: bool) -> dict:
    """Fits ``name`` on ``rows`` random rows; memory and time, as a dict."""
    import numpy as np

    import stragen  # noqa: F401  (imported before the baseline is taken)

    model = build(name, history)
    data = np.empty((rows, COLUMNS))
    gen = np.random.default_rng(0)
    for start in range(0, rows, 1 << 16):  # no full-size temporary
        block = data[start : start + (1 << 16)]
        gen.random(out=block)
    base = rss_bytes()
    t0 = time.perf_counter()
    model.fit(data, iterations, groups=GROUPS)
    seconds = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return {
        "model": name,
        "rows": rows,
        "data_mb": data.nbytes / 1e6,
        "peak_extra_mb": (peak - base) / 1e6,
        "copies": (peak - base) / data.nbytes,
        "seconds": seconds,
        "nodes": model.n_nodes,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", type=int, default=5_000_000, help="rows L of the (L, 15) data")
    parser.add_argument("--iterations", type=int, default=20_000, help="signals a fit")
    parser.add_argument("--models", default=",".join(MODELS), help="comma-separated, of: " + ", ".join(MODELS))
    parser.add_argument("--history-off", action="store_true", help="fit with history_every=0")
    parser.add_argument("--dataset", action="store_true", help="measure datasets.uniform instead of fits")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child == "dataset":
        print(json.dumps(dataset_child(args.rows)))
        return
    if args.child:
        print(json.dumps(child(args.child, args.rows, args.iterations, not args.history_off)))
        return
    names = ["dataset"] if args.dataset else [m.strip() for m in args.models.split(",") if m.strip()]
    unknown = [m for m in names if m not in MODELS and not args.dataset]
    if unknown:
        parser.error(f"unknown models {unknown}; choose among {list(MODELS)}")
    what = "generation" if args.dataset else f"{args.iterations} iterations" + (", history off" if args.history_off else "")
    print(f"(L, 15) float64, L = {args.rows}, {what}, one fresh process a model\n")
    above = "the output" if args.dataset else "the array"
    print(f"| model | data | peak above {above} | extra copies | time | nodes |")
    print("|---|---:|---:|---:|---:|---:|")
    for name in names:
        cmd = [sys.executable, __file__, "--child", name, "--rows", str(args.rows), "--iterations", str(args.iterations)]
        cmd += ["--history-off"] if args.history_off else []
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            print(f"| {name} | failed: {out.stderr.strip().splitlines()[-1:]} | | | | |")
            continue
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(
            f"| {r['model']} | {r['data_mb']:.0f} MB | {r['peak_extra_mb']:.0f} MB | {r['copies']:.2f} "
            f"| {r['seconds']:.2f} s | {r['nodes']} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
