"""Peak memory of a fit against the data's size: the speed issue's item 7.

Run from the repository root after installing the package::

    python benches/bench_memory.py [--rows 5000000] [--iterations 20000] [--models GNG,STRAGEN]

Each model fits, in a fresh subprocess, on an ``(L, 15)`` float64 array
(uniform random values, seed 0; groups ``joints`` 0-5, ``effector`` 6-8,
``velocity`` 9-14), with its defaults (the history on) and ``--iterations``
signals: memory is the point, not the map. The child reports

* **extra copies**: its peak resident memory (``ru_maxrss``) minus its
  resident memory right after creating the array, over the array's bytes:
  how many copies of the data the fit holds at its peak beyond the array
  itself (the trained model included);
* **fit time** (wall clock, seconds).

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


def build(name: str):
    """The model ``name`` with its defaults (the seed fixed)."""
    import stragen

    if name == "STRAGEN on-line":
        return stragen.Stragen(seed=0)
    if name == "STRAGEN off-line":
        return stragen.Stragen(seed=0, online=False)
    return getattr(stragen, name)(seed=0)


def rss_bytes() -> int:
    """Resident memory now (Linux ``/proc``), in bytes."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * resource.getpagesize()


def child(name: str, rows: int, iterations: int) -> dict:
    """Fits ``name`` on ``rows`` random rows; memory and time, as a dict."""
    import numpy as np

    import stragen  # noqa: F401  (imported before the baseline is taken)

    model = build(name)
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
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(args.child, args.rows, args.iterations)))
        return
    names = [m.strip() for m in args.models.split(",") if m.strip()]
    unknown = [m for m in names if m not in MODELS]
    if unknown:
        parser.error(f"unknown models {unknown}; choose among {list(MODELS)}")
    print(f"(L, 15) float64, L = {args.rows}, {args.iterations} iterations, one fresh process a model\n")
    print("| model | data | peak above the array | extra copies | fit time | nodes |")
    print("|---|---:|---:|---:|---:|---:|")
    for name in names:
        cmd = [sys.executable, __file__, "--child", name, "--rows", str(args.rows), "--iterations", str(args.iterations)]
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            print(f"| {name} | failed: {out.stderr.strip().splitlines()[-1:]} | | | | |")
            continue
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(
            f"| {name} | {r['data_mb']:.0f} MB | {r['peak_extra_mb']:.0f} MB | {r['copies']:.2f} "
            f"| {r['seconds']:.2f} s | {r['nodes']} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
