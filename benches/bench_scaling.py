"""Per-iteration learning cost against the map's size, 1e3 to 1e5 nodes, for
GNG, GWR and STRAGEN: the speed issue's scaling plot.

Run from the repository root after installing the package::

    python benches/bench_scaling.py [--out scaling] [--quick]

Data: 1 000 000 uniform random configurations of the two-link arm
(``datasets.uniform(TwoLink(), 10**6, seed=0)``: elbow, effector, angles).
Each model is grown to ``n`` nodes (``max_nodes=n``), then timed on
``--iterations`` more iterations at that size (default 200 000) (``partial_fit``; the cost of
a call of one iteration, which copies the run, is taken off); best of 3.

* GNG on the effector: its defaults (lambda = 200, so ``200 (n - 2)``
  signals to grow).
* GWR on the effector: ``a_T = 0.9999`` so that it grows to 1e5 nodes.
* STRAGEN (on-line, neighbourhood on the effector): ``p = 0.0005`` for the
  same reason; its Motor Babbling pool is the 1e6 states.

Writes ``scaling.csv`` and ``scaling.png`` (log-log) into ``--out`` and
prints a markdown table. A benchmark, not a test: nothing is asserted.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import stragen
from stragen import datasets
from stragen.robots import TwoLink

SIZES = (1_000, 3_000, 10_000, 30_000, 100_000)


def model(kind: str, n: int):
    if kind == "GNG":
        return stragen.GNG(features=["effector"], history_every=0, max_nodes=n)
    if kind == "GWR":
        return stragen.GWR(features=["effector"], history_every=0, max_nodes=n, a_T=0.9999)
    return stragen.Stragen(history_every=0, max_nodes=n, p=0.0005)


def grown(kind: str, n: int, data) -> stragen.models._Network:
    """``kind`` grown to ``n`` nodes (or as far as 50 n iterations take it)."""
    net = model(kind, n)
    first = 200 * (n - 2) + 1 if kind == "GNG" else 4 * n
    net.fit(data, first)
    done = first
    while net.n_nodes < n and done < 50 * n + first:
        net.partial_fit(data, 4 * n)
        done += 4 * n
    return net


def per_iteration(net, data, iterations: int) -> float:
    """Seconds an iteration at the net's size, best of 3."""
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        net.partial_fit(data, iterations)
        t1 = time.perf_counter()
        net.partial_fit(data, 1)
        t2 = time.perf_counter()
        best = min(best, ((t1 - t0) - (t2 - t1)) / iterations)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="scaling", help="folder for scaling.csv and scaling.png")
    parser.add_argument("--iterations", type=int, default=200_000)
    parser.add_argument("--quick", action="store_true", help="sizes up to 1e4 only")
    args = parser.parse_args()
    sizes = [n for n in SIZES if not args.quick or n <= 10_000]
    data = datasets.uniform(TwoLink(), 1_000_000, seed=0)
    rows = []
    for kind in ("GNG", "GWR", "STRAGEN"):
        for n in sizes:
            t0 = time.perf_counter()
            net = grown(kind, n, data)
            grow = time.perf_counter() - t0
            cost = per_iteration(net, data, args.iterations)
            rows.append({"model": kind, "nodes": net.n_nodes, "ns_per_iteration": cost * 1e9, "grow_seconds": grow})
            print(f"{kind} {net.n_nodes} nodes: {cost * 1e9:.0f} ns an iteration (grown in {grow:.1f} s)", flush=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "scaling.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for kind in ("GNG", "GWR", "STRAGEN"):
        pts = [(r["nodes"], r["ns_per_iteration"]) for r in rows if r["model"] == kind]
        ax.plot(*zip(*pts), marker="o", label=kind)
    ax.set(xscale="log", yscale="log", xlabel="nodes", ylabel="ns an iteration", title="Learning cost against map size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "scaling.png", dpi=120)
    print("\n| model | " + " | ".join(f"{r['nodes']}" for r in rows if r["model"] == "GNG") + " |")
    print("|---|" + "---:|" * len(sizes))
    for kind in ("GNG", "GWR", "STRAGEN"):
        cells = [f"{r['ns_per_iteration']:.0f} ns" for r in rows if r["model"] == kind]
        print(f"| {kind} | " + " | ".join(cells) + " |")
    print(f"\nwrote {out / 'scaling.csv'} and {out / 'scaling.png'}")


if __name__ == "__main__":
    main()
