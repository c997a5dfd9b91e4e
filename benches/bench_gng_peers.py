"""stragen.GNG against other Growing Neural Gas implementations, side by side.

Run from the repository root after installing the package (the release
build, ``pip install .``, is what users get and what should be timed)::

    python benches/bench_gng_peers.py [--mdp-python /tmp/mdp-venv/bin/python] [--repeats 5]

Every implementation learns the same data, with the same parameters, from the
same number of signals: the 2-D effector positions ``ds.data[:, 2:4]`` of
``stragen.datasets.two_link(seed=0)`` (2731 rows), 40000 signals drawn
uniformly at random with replacement, and the thesis section 7.1 parameters
(eps_b=0.1, eps_n=0.007, max_age=50, lam=200, alpha=0.5, beta=0.995, no node
cap). The Python peers all get one and the same pre-drawn sequence of signals
and the same two initial rows; stragen draws its own (same distribution).

Peers, each skipped with a printed reason when it is not available:

* ``minigng`` (PyPI): ``MiniGNG(sigma=200, max_units=2**31-1, eps_b=0.1,
  eps_n=0.007, max_edge_age=50, alpha=0.5, d=0.995, untangle=False,
  shuffle=False)`` fed the signal sequence with ``partial_fit``. Its
  ``n_epochs``/``shuffle``/``sample`` (epochs of shuffled data, without
  replacement) are bypassed by giving it the 40000 signals as its data with
  ``shuffle=False``. It has no ``beta`` under that name: ``d`` is the same
  factor. It differs from the thesis in two details: a new node's error is
  q's (after alpha), not the mean of q's and f's, and edges of the winner
  age before the winner-second edge is made (Fritzke's order).
* MDP's ``mdp.nodes.GrowingNeuralGasNode(start_poss=..., eps_b=0.1,
  eps_n=0.007, max_age=50, lambda_=200, alpha=0.5, d=0.995)``. MDP 3.6 needs
  ``numpy < 1.24`` (it uses ``numpy.typeDict``), so it runs in a subprocess with another interpreter
  (``--mdp-python``; set one up with ``python -m venv /tmp/mdp-venv &&
  /tmp/mdp-venv/bin/pip install "numpy<1.24" mdp``), timed inside that
  process. It differs in two details: the error accumulates the distance,
  not the squared distance, and edges age before the winner-second edge is
  made (Fritzke's order).
* ``numpy loop``: a plain numpy GNG written here (:class:`NumpyGNG`), the same
  algorithm in the same order as stragen's core: a per-signal Python loop with
  vectorised numpy distance over all nodes, an adjacency matrix of edge ages.
* ``stragen.GNG`` with ``history_every=0``, on the same 2-column array;
  as a second row, the same with the default history
  (``history_every=500``, log-spaced records): the peers' input, with
  what a user who sets nothing runs; as a third, on the 6-column rows
  learning on the ``effector`` group, history off (the usual call: the
  nodes carry the joint angles along, two of them periodic, which the
  peers cannot take); and, as a fourth, that call with the default
  history.

Not compared: ``neupy`` (its ``GrowingNeuralGas`` needs Theano or
TensorFlow 1.x: on Python 3.11 pip can only install neupy 0.6.5, whose
Theano 1.0.0 fails to import, ``collections.MutableMapping`` being gone
since Python 3.10; neupy 0.7/0.8 need ``tensorflow<1.14``, which has no
wheel for Python 3.11).

Each figure is the best of several repeats, run in ``--rounds`` (3) rounds of
every implementation in turn so that a slow spell of a shared machine costs
each implementation one round, not all its repeats: ``--stragen-repeats``
(20) fits of stragen a round, and ``--repeats`` (5) of the numpy loop and
``--slow-repeats`` (3) of minigng and MDP shared out among the rounds (at
least one a round). Wall clock (``time.perf_counter``) and CPU time
(``time.process_time``) of one thread. The machine is shared, so the load
average is printed before and after. Not part of the test suite.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

# Thesis section 7.1 (stragen.GNG's defaults).
PARAMS: dict[str, Any] = {"eps_b": 0.1, "eps_n": 0.007, "max_age": 50, "lam": 200, "alpha": 0.5, "beta": 0.995}
SIGNALS = 40_000
# A published C implementation's figure for the same task, in seconds.
C_REFERENCE = 0.010


class NumpyGNG:
    """GNG in numpy, step for step as stragen's core (thesis 4.1 steps 3-10).

    Nodes live in preallocated arrays (weights ``w``, errors ``err``) and
    edges in a symmetric matrix of ages ``age`` (-1: no edge). A removed node
    is swap-removed (the last node takes its place), as in stragen.
    """

    def __init__(
        self, eps_b: float, eps_n: float, max_age: int, lam: int, alpha: float, beta: float
    ) -> None:
        self.eps_b, self.eps_n, self.max_age = eps_b, eps_n, max_age
        self.lam, self.alpha, self.beta = lam, alpha, beta

    def fit(self, x: np.ndarray, start: tuple[int, int], signals: np.ndarray) -> NumpyGNG:
        cap = 2 + len(signals) // self.lam + 1
        dim = x.shape[1]
        w = np.zeros((cap, dim))
        err = np.zeros(cap)
        age = np.full((cap, cap), -1, dtype=np.int64)
        w[0], w[1] = x[start[0]], x[start[1]]
        age[0, 1] = age[1, 0] = 0
        n = 2
        eps_b, eps_n, max_age = self.eps_b, self.eps_n, self.max_age
        lam, alpha, beta = self.lam, self.alpha, self.beta
        for t, xi in enumerate(x[signals], start=1):
            # Step 3: nearest two by squared distance over all nodes.
            diff = w[:n] - xi
            d = np.einsum("ij,ij->i", diff, diff)
            s1, s2 = np.argpartition(d, 1)[:2]
            # Step 4: connect, or refresh the edge's age.
            age[s1, s2] = age[s2, s1] = 0
            # Step 5: squared distance.
            err[s1] += d[s1]
            # Step 6: move the winner and its neighbours.
            row = age[s1, :n]
            nb = np.flatnonzero(row >= 0)
            w[s1] -= eps_b * diff[s1]
            w[nb] -= eps_n * diff[nb]
            # Steps 7-8: age the winner's edges, cut the old ones, remove the
            # nodes left without an edge.
            row[nb] += 1
            age[nb, s1] = row[nb]
            cut = nb[row[nb] > max_age]
            if len(cut):
                age[s1, cut] = age[cut, s1] = -1
                gone = [int(k) for k in cut if not (age[k, :n] >= 0).any()]
                if not (age[s1, :n] >= 0).any():
                    gone.append(int(s1))
                for k in sorted(gone, reverse=True):
                    last = n - 1
                    if k != last:
                        w[k] = w[last]
                        err[k] = err[last]
                        age[k, :] = age[last, :]
                        age[:, k] = age[:, last]
                        age[k, k] = -1
                    age[last, :] = -1
                    age[:, last] = -1
                    n -= 1
            # Step 9: insert r between q (largest error) and f.
            if t % lam == 0:
                q = int(np.argmax(err[:n]))
                nq = np.flatnonzero(age[q, :n] >= 0)
                if len(nq):
                    f = int(nq[np.argmax(err[nq])])
                    r = n
                    w[r] = (w[q] + w[f]) / 2.0
                    age[q, f] = age[f, q] = -1
                    age[q, r] = age[r, q] = 0
                    age[r, f] = age[f, r] = 0
                    err[q] *= alpha
                    err[f] *= alpha
                    err[r] = (err[q] + err[f]) / 2.0
                    n += 1
            # Step 10: every error times beta.
            err[:n] *= beta
        self.nodes = w[:n].copy()
        self.errors = err[:n].copy()
        self.n_nodes = n
        self.n_edges = int((age[:n, :n] >= 0).sum()) // 2
        return self


def best_of(fn: Callable[[], Any], repeats: int) -> tuple[float, float, Any]:
    """Best wall-clock and best CPU time of ``repeats`` calls, and the last result."""
    wall = cpu = float("inf")
    out = None
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        c1, w1 = time.process_time(), time.perf_counter()
        wall, cpu = min(wall, w1 - w0), min(cpu, c1 - c0)
    return wall, cpu, out


# ---------------------------------------------------------------- the peers


def run_minigng(x: np.ndarray, start: tuple[int, int], signals: np.ndarray, repeats: int) -> dict[str, Any]:
    try:
        import minigng
    except ImportError as exc:
        return {"skip": f"not installed ({exc}); pip install minigng"}
    from minigng import MiniGNG

    def once() -> Any:
        model = MiniGNG(
            n_epochs=1,
            sigma=PARAMS["lam"],
            max_units=2**31 - 1,
            eps_b=PARAMS["eps_b"],
            eps_n=PARAMS["eps_n"],
            max_edge_age=PARAMS["max_age"],
            alpha=PARAMS["alpha"],
            d=PARAMS["beta"],
            untangle=False,
            shuffle=False,
            sample=1.0,
        )
        # init_model draws the two initial rows itself; give it ours.
        model.init_model(x[list(start)])
        model.partial_fit(x[signals])
        return model

    wall, cpu, model = best_of(once, repeats)
    version = getattr(minigng, "__version__", None) or _dist_version("minigng")
    return {
        "name": f"minigng {version}",
        "wall": wall,
        "cpu": cpu,
        "repeats": repeats,
        "nodes": len(model.units),
        "edges": len(model.edges),
    }


MDP_WORKER = r"""
import json, sys, time
import numpy as np
import mdp
path, repeats = sys.argv[1], int(sys.argv[2])
f = np.load(path)
x, start, signals = f["x"], f["start"], f["signals"]
p = json.loads(str(f["params"]))
sig = np.ascontiguousarray(x[signals])
wall = cpu = float("inf")
for _ in range(repeats):
    node = mdp.nodes.GrowingNeuralGasNode(
        start_poss=[x[start[0]].copy(), x[start[1]].copy()],
        eps_b=p["eps_b"], eps_n=p["eps_n"], max_age=p["max_age"],
        lambda_=p["lam"], alpha=p["alpha"], d=p["beta"], dtype="float64")
    w0, c0 = time.perf_counter(), time.process_time()
    node.train(sig)
    c1, w1 = time.process_time(), time.perf_counter()
    wall, cpu = min(wall, w1 - w0), min(cpu, c1 - c0)
print(json.dumps({"name": "MDP %s (numpy %s)" % (mdp.__version__, np.__version__),
                  "wall": wall, "cpu": cpu, "repeats": repeats,
                  "nodes": len(node.graph.nodes), "edges": len(node.graph.edges)}))
"""


def run_mdp(
    python: str | None, x: np.ndarray, start: tuple[int, int], signals: np.ndarray, repeats: int
) -> dict[str, Any]:
    if python is None:
        try:
            import mdp  # noqa: F401
        except Exception as exc:  # MDP 3.6 fails to import with numpy >= 1.24
            return {
                "skip": f"not importable here ({type(exc).__name__}: {exc}); "
                "pass --mdp-python PATH to an interpreter with numpy<1.24 and mdp"
            }
        python = sys.executable
    if not Path(python).exists():
        return {"skip": f"--mdp-python {python} does not exist"}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "gng_peers.npz")
        np.savez(path, x=x, start=np.array(start), signals=signals, params=np.array(json.dumps(PARAMS)))
        proc = subprocess.run(
            [python, "-c", MDP_WORKER, path, str(repeats)], capture_output=True, text=True, check=False
        )
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return {"skip": f"{python} failed: {last}"}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def run_numpy(x: np.ndarray, start: tuple[int, int], signals: np.ndarray, repeats: int) -> dict[str, Any]:
    wall, cpu, model = best_of(lambda: NumpyGNG(**PARAMS).fit(x, start, signals), repeats)
    return {
        "name": f"numpy loop (this script, numpy {np.__version__})",
        "wall": wall,
        "cpu": cpu,
        "repeats": repeats,
        "nodes": model.n_nodes,
        "edges": model.n_edges,
    }


def run_stragen(data: Any, repeats: int, seed: int, label: str, **kw: Any) -> dict[str, Any]:
    import stragen

    kw = {"history_every": 0, **kw}

    def once() -> Any:
        net = stragen.GNG(**PARAMS, seed=seed, **kw)
        return net.fit(data, SIGNALS)

    once()  # warm-up
    wall, cpu, net = best_of(once, repeats)
    return {
        "name": f"stragen {stragen.__version__}{label}",
        "wall": wall,
        "cpu": cpu,
        "repeats": repeats,
        "nodes": net.n_nodes,
        "edges": net.n_edges,
        "stragen": True,
    }


def _dist_version(name: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(name)
    except PackageNotFoundError:
        return "?"


def _fmt(seconds: float) -> str:
    if seconds < 1.0:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.2f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5, help="repeats of the numpy loop (best kept)")
    parser.add_argument("--stragen-repeats", type=int, default=20, help="fits of stragen a round (best kept)")
    parser.add_argument("--slow-repeats", type=int, default=3, help="repeats of minigng and MDP (best kept)")
    parser.add_argument("--mdp-python", default=None, help="interpreter with numpy<1.24 and mdp installed")
    parser.add_argument("--seed", type=int, default=0, help="seed of the signals and of stragen")
    parser.add_argument(
        "--rounds",
        type=int,
        default=3,
        help="rounds of every implementation in turn, the repeats shared out among them (best kept)",
    )
    args = parser.parse_args()

    import stragen
    from stragen import datasets

    ds = datasets.two_link(seed=0)
    x = np.ascontiguousarray(ds.data[:, 2:4], dtype=np.float64)
    rng = np.random.default_rng(args.seed)
    a, b = rng.choice(len(x), 2, replace=False)
    start = (int(a), int(b))
    signals = rng.integers(0, len(x), SIGNALS)
    np.random.seed(args.seed)  # minigng draws with the legacy global generator

    load0 = os.getloadavg()
    print(f"# GNG, {SIGNALS} signals, {len(x)} 2-D effector positions of two_link(seed=0)")
    print(f"# parameters: {PARAMS}, no node cap, no history")
    print(
        f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, numpy {np.__version__}, stragen {stragen.__version__}"
    )
    print(f"# load average (1, 5, 15 min) before: {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")

    rounds = max(1, args.rounds)
    slow = max(1, -(-args.slow_repeats // rounds))
    numpy_repeats = max(1, -(-args.repeats // rounds))
    steps: list[tuple[str, Callable[[], dict[str, Any]]]] = [
        ("stragen", lambda: run_stragen(x, args.stragen_repeats, args.seed, "")),
        (
            "stragen 2-col default",
            lambda: run_stragen(x, args.stragen_repeats, args.seed, " (the default history)", history_every=500),
        ),
        (
            "stragen 6-col",
            lambda: run_stragen(
                ds, args.stragen_repeats, args.seed, " (6-col rows, features=effector)", features=["effector"]
            ),
        ),
        (
            "stragen default",
            lambda: run_stragen(
                ds,
                args.stragen_repeats,
                args.seed,
                " (6-col rows, features=effector, the default history)",
                features=["effector"],
                history_every=500,
            ),
        ),
        ("numpy", lambda: run_numpy(x, start, signals, numpy_repeats)),
        ("minigng", lambda: run_minigng(x, start, signals, slow)),
        ("mdp", lambda: run_mdp(args.mdp_python, x, start, signals, slow)),
    ]
    # Every implementation in each round, in turn: a slow spell of a
    # shared machine (seconds long) then costs one round of each, not all
    # of one implementation's repeats.
    best: dict[str, dict[str, Any]] = {}
    skipped: set[str] = set()
    for r in range(rounds):
        for key, step in steps:
            if key in skipped:
                continue
            res = step()
            if "skip" in res:
                print(f"# skipped {key}: {res['skip']}")
                skipped.add(key)
                continue
            print(f"# round {r + 1}: {res['name']}: {_fmt(res['wall'])} (best of {res['repeats']})", flush=True)
            if key in best:
                kept = best[key]
                kept["wall"], kept["cpu"] = min(kept["wall"], res["wall"]), min(kept["cpu"], res["cpu"])
                kept["repeats"] += res["repeats"]
            else:
                best[key] = res
    rows = list(best.values())
    load1 = os.getloadavg()
    print(f"# load average (1, 5, 15 min) after: {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")

    first = next(r for r in rows if r.get("stragen"))
    ref, ref_cpu = first["wall"], first["cpu"]
    print()
    print("| implementation | wall, best | CPU, best | repeats | nodes | edges | wall / stragen | CPU / stragen |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        ratio = "{:.2f}x" if r.get("stragen") else "{:,.0f}x"
        print(
            f"| {r['name']} | {_fmt(r['wall'])} | {_fmt(r['cpu'])} | {r['repeats']} "
            f"| {r['nodes']} | {r['edges']} | {ratio.format(r['wall'] / ref)} "
            f"| {ratio.format(r['cpu'] / ref_cpu)} |"
        )
    peers = [r for r in rows if not r.get("stragen")]
    if peers:
        fastest = min(peers, key=lambda r: r["wall"])
        print()
        print(
            f"stragen is {fastest['wall'] / ref:,.0f}x faster (wall; {fastest['cpu'] / ref_cpu:,.0f}x CPU) "
            f"than the fastest Python peer ({fastest['name']}); {_fmt(ref)} against the C reference's "
            f"{_fmt(C_REFERENCE)}."
        )


if __name__ == "__main__":
    main()
