"""A fit releases the GIL: another Python thread runs while it trains."""

import threading
import time

import numpy as np
import pytest

import stragen

GROUPS = {"joints": [0, 1, 2], "effector": [3, 4, 5]}


def _ticks_during(fit):
    """Times at which a ticking thread ran, and the span ``fit()`` took."""
    ticks, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)  # a thread that needs the GIL back every millisecond

    worker = threading.Thread(target=tick)
    worker.start()
    try:
        start = time.perf_counter()
        fit()
        end = time.perf_counter()
    finally:
        stop.set()
        worker.join(30)
    return ticks, start, end


@pytest.mark.parametrize(
    "make",
    [
        lambda: stragen.GNG(seed=0, history_every=0),
        lambda: stragen.Stragen(seed=0, history_every=0, p=0.02),
        lambda: stragen.SOM(seed=0, history_every=0),
    ],
    ids=["gng", "stragen", "som"],
)
def test_another_thread_runs_during_a_fit(make):
    data = np.random.default_rng(0).random((20_000, 6))
    net = make()
    ticks, start, end = _ticks_during(lambda: net.fit(data, 400_000, groups=GROUPS))
    # Had the fit held the GIL, the thread could not have run in the middle
    # of it: only before the native call started or after it returned.
    span = end - start
    middle = [t for t in ticks if start + 0.25 * span < t < start + 0.75 * span]
    assert middle, f"no tick in the middle of a {span:.3f} s fit ({len(ticks)} ticks in all)"
    assert net.n_nodes > 2
