"""stragen.Stragen against a plain numpy loop of the same algorithm, in one run.

Run from the repository root after installing the package (the release
build, ``pip install .``, is what users get and what should be timed)::

    python benches/bench_stragen_numpy.py [--repeats 3] [--stragen-repeats 20]

Both learn ``stragen.datasets.two_link(seed=0)`` (2731 rows of six columns:
elbow, effector, angles) for 40000 iterations with the defaults: on-line
STRAGEN (thesis 6.1-6.3), the effector as neighbourhood (eta) and activity
(zeta) columns, min-max units, Q = 100 Motor-Babbling candidates, P =
0.0227, eps_b = 0.2, alpha_f = 0.1, sigma_f = 2 t_max / L, omega = 1.5.

``NumpyStragen`` below is the algorithm in the order of stragen's core
(``models/stragen/mod.rs``), one Python iteration at a time with numpy
over every node for the nearest two and over the candidates for a draw:
Motor Babbling without replacement (``q`` candidates among the states not
yet presented, the nearest the last sample kept), the winner and second,
their edge, a node at the sample when the winner is farther than ``P
sqrt(2)`` (the winner-second edge then replaced by the two shortest sides
of their triangle), else the winner moved at its decaying rate, then the
on-line pruning of the winner's edges longer than ``chi = mean + omega *
std``. Its random stream is numpy's, so its map differs from stragen's;
the node and edge counts are printed to show the two learn alike. It moves
the angle columns along a line where stragen takes the shorter arc: those
columns are carried, never searched, so the cost is the same.

stragen runs with the history off (its default history adds about a tenth,
``benches/history_ratio.rs``) and with the default; with two threads it
draws its Motor Babbling rows on the second core (docs/design.md, "Motor
Babbling drawn ahead"), and a third row runs it with one thread. Figures are the best of the repeats, wall clock
(``time.perf_counter``). Not part of the test suite.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any, Callable

import numpy as np

import stragen


class NumpyStragen:
    """On-line STRAGEN in plain numpy (see the module docstring)."""

    def __init__(self, p: float = 0.0227, q: int = 100, eps_b: float = 0.2, alpha_f: float = 0.1,
                 omega: float = 1.5, seed: int = 0) -> None:
        self.p, self.q, self.eps_b, self.alpha_f, self.omega = p, q, eps_b, alpha_f, omega
        self.seed = seed

    def fit(self, data: np.ndarray, eta: list[int], t_max: int) -> NumpyStragen:
        rng = np.random.default_rng(self.seed)
        lo, hi = data.min(axis=0), data.max(axis=0)
        x = (data - lo) / np.where(hi > lo, hi - lo, 1.0)
        x_eta = np.ascontiguousarray(x[:, eta])
        rows = len(x)
        sigma_f = 2.0 * t_max / rows
        threshold2 = (self.p * np.sqrt(len(eta))) ** 2
        w = np.empty((t_max + 2, x.shape[1]))
        w_eta = np.full((t_max + 2, len(eta)), np.inf)
        wins = np.zeros(t_max + 2, dtype=np.int64)
        adj: list[set[int]] = []

        def add(xi: np.ndarray, xi_eta: np.ndarray) -> int:
            i = len(adj)
            w[i], w_eta[i] = xi, xi_eta
            adj.append(set())
            return i

        def connect(a: int, b: int) -> None:
            adj[a].add(b)
            adj[b].add(a)

        def disconnect(a: int, b: int) -> None:
            adj[a].discard(b)
            adj[b].discard(a)

        def dist(a: int, b: int) -> float:
            return float(np.sqrt(((w_eta[a] - w_eta[b]) ** 2).sum()))

        first = rng.choice(rows, 2, replace=False)
        for r in first:
            add(x[r], x_eta[r])
        connect(0, 1)
        pool, left, last = np.arange(rows), rows, -1
        for _ in range(t_max):
            # Motor Babbling (thesis 6.1.1).
            if left == 0:
                left = rows
            if last < 0:
                at = int(rng.integers(left))
            else:
                c = rng.integers(0, left, self.q)
                d = ((x_eta[pool[c]] - x_eta[last]) ** 2).sum(axis=1)
                at = int(c[np.argmin(d)])
            row = int(pool[at])
            pool[at], pool[left - 1] = pool[left - 1], pool[at]
            left -= 1
            last = row
            xi, xi_eta = x[row], x_eta[row]
            # The winner and second (removed nodes sit at infinity).
            n = len(adj)
            d = ((w_eta[:n] - xi_eta) ** 2).sum(axis=1)
            s1, s2 = (int(i) for i in np.argpartition(d, 1)[:2])
            if d[s2] < d[s1]:
                s1, s2 = s2, s1
            wins[s1] += 1
            connect(s1, s2)
            if d[s1] > threshold2:
                s3 = add(xi, xi_eta)
                disconnect(s1, s2)
                sides = sorted((dist(a, b), a, b) for a, b in ((s3, s1), (s3, s2), (s1, s2)))
                for _, a, b in sides[:2]:
                    connect(a, b)
            else:
                rate = self.eps_b * self.alpha_f ** min(wins[s1] / sigma_f, 1.0)
                w[s1] += rate * (xi - w[s1])
                w_eta[s1] += rate * (xi_eta - w_eta[s1])
            # On-line pruning (thesis 6.3.1).
            if len(adj[s1]) > 2:
                nb = np.fromiter(adj[s1], dtype=np.int64)
                lengths = np.sqrt(((w_eta[nb] - w_eta[s1]) ** 2).sum(axis=1))
                chi = lengths.mean() + self.omega * lengths.std(ddof=1)
                for m in nb[lengths > chi]:
                    disconnect(s1, int(m))
                    if not adj[m]:
                        w_eta[m] = np.inf
        alive = np.isfinite(w_eta[: len(adj), 0])
        self.n_nodes = int(alive.sum())
        self.n_edges = sum(len(a) for a in adj) // 2
        return self


def best_of(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    best, out = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="numpy loop runs")
    parser.add_argument("--stragen-repeats", type=int, default=20)
    parser.add_argument("--iterations", type=int, default=40_000)
    args = parser.parse_args()
    ds = stragen.datasets.two_link(seed=0)
    t = args.iterations
    print(f"load {os.getloadavg()[0]:.2f}; two-link, {len(ds.data)} rows, {t} iterations")
    rows = []
    runs = (
        ("stragen.Stragen, history off", {"history_every": 0}, None),
        ("stragen.Stragen, default", {}, None),
        ("stragen.Stragen, history off, one thread (`RAYON_NUM_THREADS=1`)", {"history_every": 0}, "1"),
    )
    for label, kw, threads in runs:
        before = os.environ.get("RAYON_NUM_THREADS")
        if threads is not None:
            os.environ["RAYON_NUM_THREADS"] = threads  # read by each fit
        stragen.Stragen(seed=0, **kw).fit(ds, t)  # warm-up
        sec, net = best_of(lambda kw=kw: stragen.Stragen(seed=0, **kw).fit(ds, t), args.stragen_repeats)
        if threads is not None:
            os.environ.pop("RAYON_NUM_THREADS")
            if before is not None:
                os.environ["RAYON_NUM_THREADS"] = before
        rows.append((label, sec, net.n_nodes, net.n_edges))
    sec, ref = best_of(lambda: NumpyStragen().fit(ds.data, ds.groups["effector"], t), args.repeats)
    rows.append(("plain numpy loop", sec, ref.n_nodes, ref.n_edges))
    print("| implementation | time, best | nodes | edges | the numpy loop / this |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for label, s, nodes, edges in rows:
        ratio = "-" if label.startswith("plain") else f"{sec / s:.0f}x"
        shown = f"{s * 1e3:.2f} ms" if s < 1 else f"{s:.2f} s"
        print(f"| {label} | {shown} | {nodes} | {edges} | {ratio} |")
    print(f"load {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
