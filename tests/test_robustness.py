"""Property tests: random small inputs give a result or a ValueError/TypeError,
never a crash or a hang."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import stragen
from stragen.exceptions import FileFormatError

# Derandomized: CI sees the same examples on every run.
FAST = settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@st.composite
def datasets(draw):
    rows = draw(st.integers(0, 40))
    cols = draw(st.integers(1, 5))
    values = draw(st.lists(st.one_of(finite, floats), min_size=rows * cols, max_size=rows * cols))
    data = np.array(values, dtype=float).reshape(rows, cols)
    group_cols = draw(st.lists(st.integers(-1, cols + 1), min_size=0, max_size=3))
    return data, {"effector": group_cols}


model_params = st.fixed_dictionaries(
    {},
    optional={
        "p": st.one_of(floats, st.floats(0.001, 0.5)),
        "q": st.integers(-2, 200),
        "eps_b": floats,
        "alpha_f": floats,
        "max_nodes": st.integers(-1, 50),
        "online": st.booleans(),
        "seed": st.integers(-5, 2**64 + 5),
    },
)


@FAST
@given(data=datasets(), params=model_params, t_max=st.integers(-3, 300))
def test_fit_gives_a_map_or_a_value_error(data, params, t_max):
    array, groups = data
    try:
        net = stragen.Stragen(**params)
        net.fit(array, t_max, groups=groups)
    except (ValueError, TypeError):
        return
    assert net.n_nodes >= 0 and net.edges.shape[1] == 2
    if net.n_edges:
        assert net.edges.max() < net.n_nodes


@FAST
@given(
    data=datasets(),
    model=st.sampled_from(["gng", "gwr"]),
    t_max=st.integers(0, 300),
    lam=st.integers(-1, 50),
)
def test_gng_gwr_fit_gives_a_map_or_a_value_error(data, model, t_max, lam):
    array, groups = data
    try:
        net = stragen.GNG(lam=lam, features=["effector"]) if model == "gng" else stragen.GWR(features=["effector"])
        net.fit(array, t_max, groups=groups)
    except (ValueError, TypeError):
        return
    assert net.n_nodes >= 0


@FAST
@given(
    start=st.one_of(st.integers(-3, 400), st.lists(floats, max_size=7), st.dictionaries(st.sampled_from(["effector", "angles", "wrist"]), st.lists(floats, max_size=3), max_size=2)),
    goal=st.one_of(st.integers(-3, 400), st.lists(finite, min_size=6, max_size=6)),
    method=st.sampled_from(["diffusion", "dijkstra", "astar", "bfs", "nope"]),
    criterion=st.sampled_from(["effector", "angles", "hops", "elbow", "torques"]),
)
def test_plan_gives_a_path_or_a_value_error(small_net, start, goal, method, criterion):
    try:
        path = small_net.plan(start, goal, method=method, criterion=criterion)
    except (ValueError, TypeError):
        return
    assert len(path) >= 1 and path.length >= 0


@FAST
@given(blob=st.binary(max_size=400))
def test_load_of_random_bytes_is_a_format_error(tmp_path_factory, blob):
    path = tmp_path_factory.mktemp("blobs") / "model.json"
    path.write_bytes(blob)
    try:
        stragen.load(path)
    except FileFormatError:
        return
    raise AssertionError("random bytes loaded as a model")


@FAST
@given(cut=st.integers(0, 10_000), flip=st.integers(0, 10_000), byte=st.integers(0, 255))
def test_load_of_a_damaged_file_is_a_result_or_a_format_error(small_model_text, tmp_path_factory, cut, flip, byte):
    raw = bytearray(small_model_text.encode())
    raw[flip % len(raw)] = byte
    raw = raw[: max(1, len(raw) - cut)]
    path = tmp_path_factory.mktemp("damaged") / "model.json"
    path.write_bytes(bytes(raw))
    try:
        net = stragen.load(path)
    except FileFormatError:
        return
    # A change that keeps the file valid must give a consistent model.
    assert net.edges.shape[1] == 2 and (net.n_edges == 0 or net.edges.max() < net.n_nodes)


def test_ctrl_c_during_fit_leaves_the_model_untouched():
    import subprocess
    import sys

    script = """
import os, signal, threading, time
import numpy as np, stragen
ds = stragen.datasets.two_link(seed=0)
net = stragen.Stragen(seed=0, history_every=0).fit(ds, 2000)
before = (net.nodes.copy(), net.edges.copy())
threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
t0 = time.perf_counter()
try:
    net.fit(ds, 50_000_000)
    print("finished")
except KeyboardInterrupt:
    print("interrupted after %.1f s" % (time.perf_counter() - t0))
assert np.array_equal(net.nodes, before[0]) and np.array_equal(net.edges, before[1])
# The interpreter is still usable: train again.
print(stragen.Stragen(seed=0, history_every=0).fit(ds, 1000).n_nodes > 2)
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.split()
    assert lines[0] == "interrupted" and lines[-1] == "True"


def test_huge_or_extreme_inputs_are_refused_or_bounded(cloud):
    import pytest

    data, groups = cloud
    with pytest.raises(ValueError, match="history_samples"):
        stragen.Stragen(history_samples=10**12)
    extreme = np.array([[-1.7e308, 0.0], [1.7e308, 0.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="column 0"):
        stragen.Stragen().fit(extreme, 10, groups={"effector": [0, 1]})
    with pytest.raises(ValueError, match="column 0"):
        stragen.GNG(features=["effector"]).fit(extreme, 10, groups={"effector": [0, 1]})
    # Validation streams its samples: a large count needs no large buffer.
    small = stragen.Stragen(history_every=0).fit(data, 500, groups=groups)
    assert small.validation_error(data, 200_000) > 0
