"""STRAGEN from Python: training, invariants, reproducibility, errors, save/load."""

import os
import re
import subprocess
import sys

import numpy as np
import pytest

import stragen
from stragen.exceptions import FileFormatError, InvalidParameterError, StragenError


def fitted(cloud, **kw):
    data, groups = cloud
    t_max = kw.pop("t_max", 10_000)
    return stragen.Stragen(**kw).fit(data, t_max, groups=groups)


def test_online_map_invariants(cloud):
    net = fitted(cloud)
    edges = net.edges
    assert net.nodes.shape == (net.n_nodes, 6) and net.nodes.dtype == np.float64
    assert edges.shape == (net.n_edges, 2) and edges.dtype == np.int64
    assert edges.min() >= 0 and edges.max() < net.n_nodes
    assert np.all(edges[:, 0] != edges[:, 1])
    pairs = {tuple(sorted(e)) for e in edges.tolist()}
    assert len(pairs) == net.n_edges, "each edge stored once"
    # No isolated node after on-line pruning.
    assert set(np.unique(edges)) == set(range(net.n_nodes))


def test_nodes_are_reported_in_raw_units(cloud):
    data, _ = cloud
    net = fitted(cloud)
    lo, hi = data.min(0), data.max(0)
    assert np.all(net.nodes >= lo - 1e-12) and np.all(net.nodes <= hi + 1e-12)
    internal = net._model.nodes_internal
    np.testing.assert_allclose(internal * (hi - lo) + lo, net.nodes, rtol=0, atol=1e-12)


def test_unadapted_nodes_equal_their_normalised_sample(cloud):
    data, _ = cloud
    net = fitted(cloud, t_max=1500)
    lo, span = data.min(0), data.max(0) - data.min(0)
    norm = (data - lo) / span
    fresh = net._model.moves == 0
    assert fresh.any()
    origins = net._model.origins[fresh]
    assert np.array_equal(net._model.nodes_internal[fresh], norm[origins])


def test_offline_pruning_keeps_the_map_connected(cloud):
    import networkx as nx

    net = fitted(cloud, online=False, t_max=20_000)
    report = net.prune_report
    assert report["draws"] == 20_000 and report["unused_edges"] > 0
    g = nx.Graph()
    g.add_nodes_from(range(net.n_nodes))
    g.add_edges_from(net.edges.tolist())
    assert nx.number_connected_components(g) == 1
    assert min(dict(g.degree()).values()) >= 1


def test_same_seed_same_network(cloud):
    a, b = fitted(cloud, seed=3), fitted(cloud, seed=3)
    c = fitted(cloud, seed=4)
    assert np.array_equal(a.nodes, b.nodes) and np.array_equal(a.edges, b.edges)
    assert not np.array_equal(a.nodes, c.nodes)


THREADED_SCRIPT = """
import hashlib, os, sys
sys.path.insert(0, {tests!r})
import numpy as np, stragen
from stragen import _core
from conftest import two_link_cloud
d, g = two_link_cloud(0)
net = stragen.Stragen(seed=5, history_every=0).fit(d, 5000, groups=g)


def threads():
    if not os.path.exists("/proc/self/status"):
        return -1
    return int([l for l in open("/proc/self/status") if l.startswith("Threads:")][0].split()[1])


before = threads()
rng = np.random.default_rng(7)
starts, goals = d[rng.integers(0, len(d), 300)], d[rng.integers(0, len(d), 300)]
h = hashlib.sha256(net.nodes.tobytes() + net.edges.tobytes())
gng = stragen.GNG(features=["effector"], seed=5, history_every=250).fit(d, 5000, groups=g)
h.update(gng.nodes.tobytes() + gng.edges.tobytes())
for key in ("iteration", "nodes", "validation_error", "validation_error_winner"):
    h.update(np.asarray(gng.history[key]).tobytes())
for method in ("diffusion", "dijkstra", "bfs"):
    for p in stragen.plan_many(net, starts, goals, method=method, criterion="effector"):
        h.update(p.nodes.tobytes() + np.float64(p.length).tobytes())
        if p.energies is not None:
            h.update(p.energies.tobytes())
started = threads() - before if before >= 0 else -1
h.update(_core.nearest_two(net.nodes[:, 2:4], d[:, 2:4]).tobytes())
serial = [net.plan(s, t, method="dijkstra", criterion="effector").nodes.tolist() for s, t in zip(starts[:50], goals[:50])]
batch = [p.nodes.tolist() for p in stragen.plan_many(net, starts[:50], goals[:50], method="dijkstra", criterion="effector")]
assert serial == batch
print(h.hexdigest(), started)
"""


def test_same_result_at_any_thread_count():
    """plan_many and nearest_two split their work over rayon's threads: with
    1, 2 and 3 threads (RAYON_NUM_THREADS, one process each) every path,
    length, energy and neighbour pair is the same, bit for bit, and a batch
    equals the serial plans. The fit's 5000 iterations draw their Motor
    Babbling rows on a second thread with 2 and 3 threads, one by one with
    1: the same map; so does GNG's history, recorded on a second thread
    with 2 and 3."""
    script = THREADED_SCRIPT.format(tests=os.path.dirname(__file__))
    digests = set()
    for threads in (1, 2, 3):
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        digest, started = out.stdout.split()
        # Planning really started a pool of that many workers (where Linux
        # reports a process's threads; training starts none).
        assert int(started) in (-1, threads), (threads, started)
        digests.add(digest)
    assert len(digests) == 1


def test_history_records_every_interval(cloud):
    net = fitted(cloud, t_max=4000, history_every=500, history_spacing="uniform")
    h = net.history
    assert h["iteration"].tolist() == list(range(500, 4001, 500))
    assert h["nodes"][-1] == net.n_nodes and h["edges"][-1] == net.n_edges
    assert np.all(np.isfinite(h["validation_error"])) and h["capped_at"] is None


def test_log_history_keeps_the_uniform_records_at_its_iterations(cloud):
    """The default schedule takes a subset of the thesis's records, each the
    same number: the history never changes the map, and a record is exact."""
    log = fitted(cloud, t_max=5000, history_every=250).history
    uniform = fitted(cloud, t_max=5000, history_every=250, history_spacing="uniform").history
    assert log["iteration"].tolist() == [250, 500, 750, 1000, 1500, 2000, 3000, 4000, 5000]
    at = np.searchsorted(uniform["iteration"], log["iteration"])
    assert np.array_equal(uniform["iteration"][at], log["iteration"])
    for key in ("nodes", "edges", "validation_error", "validation_error_winner"):
        assert np.array_equal(np.asarray(uniform[key])[at], np.asarray(log[key])), key
    with pytest.raises(InvalidParameterError, match="history_spacing"):
        stragen.Stragen(history_spacing="linear")


def test_max_nodes_caps_growth(cloud):
    net = fitted(cloud, max_nodes=50, t_max=5000)
    assert net.n_nodes <= 50
    assert net.history["capped_at"] is not None


def test_validation_error_units(cloud):
    data, groups = cloud
    net = fitted(cloud)
    raw = net.validation_error(data, 5000)
    norm = net.validation_error(data, 5000, normalized=True)
    assert 0 < norm < raw  # effector span is 7 raw units
    assert net.validation_error(data, 5000, group="angles") > 0


@pytest.mark.parametrize(
    "name, bad, shown, good",
    [
        ("p", 0.0, "0", 1e-3),
        ("p", -1.0, "-1", 1e-3),
        ("p", float("nan"), "NaN", 1e-3),
        ("p", float("inf"), "inf", 1e3),
        ("q", 0, "0", 1),
        ("q", -3, "-3", 1),
        ("eps_b", 0.0, "0", 1e-9),
        ("eps_b", 1.0000001, "1.0000001", 1.0),
        ("alpha_f", 0.0, "0", 1e-9),
        ("alpha_f", 1.5, "1.5", 1.0),
        ("max_nodes", 1, "1", 2),
        ("seed", -1, "-1", 0),
        ("seed", 2**64, str(2**64), 2**64 - 1),
        ("history_samples", 10**12, str(10**12), 10**7),
    ],
)
def test_bad_parameters_are_refused_and_their_neighbours_accepted(name, bad, shown, good):
    # The message names the parameter and the value received (as the core prints it).
    with pytest.raises(InvalidParameterError, match=rf"^invalid parameter {name} = {re.escape(shown)}: "):
        stragen.Stragen(**{name: bad})
    assert stragen.Stragen(**{name: good}).params[name] == good


def test_bad_data_raises_value_error(cloud):
    data, groups = cloud
    with pytest.raises(ValueError, match="wrist"):
        stragen.Stragen(neighborhood="wrist").fit(data, 100, groups=groups)
    with pytest.raises(ValueError, match="activity|unknown group"):
        stragen.Stragen(activity=["torques"]).fit(data, 100, groups=groups)
    with pytest.raises(ValueError, match="at least 2"):
        stragen.Stragen().fit(data[:1], 100, groups=groups)
    with pytest.raises(ValueError, match="shape"):
        stragen.Stragen().fit(data[:, 0], 100, groups=groups)
    bad = data.copy()
    bad[7, 3] = np.nan
    with pytest.raises(ValueError, match="row 7, column 3"):
        stragen.Stragen().fit(bad, 100, groups=groups)
    with pytest.raises(ValueError, match="column 9"):
        stragen.Stragen().fit(data, 100, groups={"effector": [2, 9]})
    with pytest.raises(ValueError, match="t_max"):
        stragen.Stragen().fit(data, -5, groups=groups)
    with pytest.raises(TypeError):
        stragen.Stragen().fit("data.csv", 100)


def test_untrained_model_reports_empty(cloud):
    net = stragen.Stragen()
    assert net.n_nodes == 0 and net.nodes.shape[0] == 0 and net.edges.shape == (0, 2)
    with pytest.raises(StragenError, match="fit"):
        net.validation_error(cloud[0], 10, groups=cloud[1])


def test_progress_callback_and_interrupt(cloud):
    data, groups = cloud
    seen = []
    net = stragen.Stragen().fit(data, 3000, groups=groups, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(1000, 3000), (2000, 3000), (3000, 3000)]
    before = (net.nodes.copy(), net.edges.copy())

    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        net.fit(data, 3000, groups=groups, progress=stop)
    # An interrupted fit leaves the model as it was.
    assert np.array_equal(net.nodes, before[0]) and np.array_equal(net.edges, before[1])


def test_an_interrupt_stops_the_draws_taken_ahead(cloud):
    """Runs of 4096 iterations or more draw their Motor Babbling rows on a
    second thread (docs/design.md, "Motor Babbling drawn ahead"): an
    interrupt during training, or during the off-line pruning phase, still
    raises at once and leaves the model as it was."""
    data, groups = cloud
    for online in (True, False):
        net = stragen.Stragen(online=online, history_every=0).fit(data, 5000, groups=groups)
        before = (net.nodes.copy(), net.edges.copy())
        for at in (2000, 30_000):  # in training; in pruning (off-line: 20 000 more draws)

            def stop(done, total, at=at):
                if done >= min(at, total):
                    raise KeyboardInterrupt

            with pytest.raises(KeyboardInterrupt):
                net.fit(data, 20_000, groups=groups, progress=stop)
            assert np.array_equal(net.nodes, before[0]) and np.array_equal(net.edges, before[1])


def test_save_load_round_trip(cloud, tmp_path):
    data, _ = cloud
    for online in (True, False):
        net = fitted(cloud, online=online)
        path = tmp_path / f"net-{online}.json"
        net.save(path)
        back = stragen.load(path)
        assert type(back) is stragen.Stragen
        assert np.array_equal(back.nodes, net.nodes) and np.array_equal(back.edges, net.edges)
        assert back.groups == net.groups
        assert back.validation_error(data, 2000) == net.validation_error(data, 2000)
        for key in ("iteration", "nodes", "edges", "validation_error", "validation_error_winner"):
            assert np.array_equal(back.history[key], net.history[key])


def test_load_rejects_bad_files(cloud, tmp_path):
    net = fitted(cloud, t_max=2000)
    good = tmp_path / "good.json"
    net.save(good)
    text = good.read_text()
    cases = {
        "truncated": text[: len(text) // 2],
        "newer": re.sub(r'"version":\d+', '"version":99', text),
        "not a stragen model": '{"hello": 1}',
    }
    for why, content in cases.items():
        path = tmp_path / "bad.json"
        path.write_text(content)
        with pytest.raises(FileFormatError, match=why):
            stragen.load(path)
    binary = tmp_path / "bin.json"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    with pytest.raises(ValueError, match="not a stragen model"):
        stragen.load(binary)


def test_thesis_table7_band():
    """40000 iterations on two_link(seed=0) against thesis Table 7 (STRAGEN
    on-line: 418 nodes, 879 connections, validation error 0.10389).

    The default P was calibrated so that the node count matches the table
    (README, "Calibrating P"); the bands allow for the dataset being another
    random draw than the thesis's (2731 rows here, 2736 printed), for the
    spread over seeds (about 1.5% in nodes) and for the thesis's own text
    disagreeing with its table (412 vs 418 nodes): nodes and edges within 10%,
    validation error within 20%.
    """
    ds = stragen.datasets.two_link(seed=0)
    net = stragen.Stragen(seed=0).fit(ds, 40_000)
    err = net.validation_error(ds, 40_000)
    assert 376 <= net.n_nodes <= 460, net.n_nodes
    assert 791 <= net.n_edges <= 967, net.n_edges
    assert 0.0831 <= err <= 0.1247, err
