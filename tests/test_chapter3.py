"""The thesis's chapter 3 models (SOM, Neural Gas, CHL, TRN, GCS) through the
Python API: they learn an annulus, their error drops, same seed same map,
files round trip, partial_fit continues fit, bad parameters name the
parameter, and each keeps its structure (CHL's Delaunay edges, GCS's
k-simplices)."""

import copy
import pickle

import numpy as np
import pytest

import stragen
from stragen.exceptions import InvalidParameterError, ParameterTypeError, UnreachableError

GROUPS = {"effector": [0, 1], "angles": [2]}


def annulus(n: int = 2000, seed: int = 0) -> np.ndarray:
    """Uniform points on the annulus 1 <= r <= 2: columns x, y, angle."""
    rng = np.random.default_rng(seed)
    a = rng.random(n) * 2 * np.pi
    r = np.sqrt(1 + 3 * rng.random(n))
    return np.stack([r * np.cos(a), r * np.sin(a), a], axis=1)


@pytest.fixture(scope="module")
def ring() -> np.ndarray:
    return annulus()


# Each model with small settings that still learn the ring.
MAKERS = {
    "som-chain": lambda **kw: stragen.SOM(width=40, height=1, features="effector", **kw),
    "som-grid": lambda **kw: stragen.SOM(width=8, height=8, features="effector", **kw),
    "neural-gas": lambda **kw: stragen.NeuralGas(n_units=64, features="effector", **kw),
}


def radii(net) -> np.ndarray:
    return np.hypot(net.nodes[:, 0], net.nodes[:, 1])


@pytest.mark.parametrize("name", sorted(MAKERS))
def test_learns_the_annulus_and_the_error_drops(ring, name):
    net = MAKERS[name](seed=0).fit(ring, 20_000, groups=GROUPS)
    assert net.nodes.shape == (net.n_nodes, 3)
    # Nearly every unit on the annulus (a grid keeps a few inside the hole).
    assert np.mean((radii(net) > 0.9) & (radii(net) < 2.1)) > 0.9
    h = net.history
    assert h["iteration"].tolist() == [500, 1000, 1500, 2000, 3000, 4000, 6000, 8000, 12_000, 16_000, 20_000]
    assert h["validation_error"][-1] < 0.7 * h["validation_error"][0]
    err = net.validation_error(ring, 3_000, groups=GROUPS)
    assert 0 < err < 0.3
    assert err == net.validation_error(ring, 3_000, groups=GROUPS, group="effector")


def test_som_edges_are_the_grid_and_plans_follow_them(ring):
    net = stragen.SOM(width=40, height=1, features="effector").fit(ring, 20_000, groups=GROUPS)
    assert net.n_nodes == 40 and net.n_edges == 39
    assert net.edges.tolist() == [[i, i + 1] for i in range(39)]
    g = net.to_networkx()
    assert (g.number_of_nodes(), g.number_of_edges()) == (40, 39)
    path = net.plan(0, 39)
    assert path.nodes.tolist() == list(range(40))
    grid = stragen.SOM(width=5, height=4).fit(ring, 2_000, groups=GROUPS)
    assert grid.n_nodes == 20 and grid.n_edges == 4 * 4 + 5 * 3
    assert repr(grid) == "SOM(nodes=20, edges=31)"
    assert repr(stragen.SOM()) == "SOM(nodes=0, edges=0)"


@pytest.mark.parametrize("name", sorted(MAKERS))
def test_same_seed_same_map(ring, name):
    a = MAKERS[name](seed=5).fit(ring, 4_000, groups=GROUPS)
    b = MAKERS[name](seed=5).fit(ring, 4_000, groups=GROUPS)
    c = MAKERS[name](seed=6).fit(ring, 4_000, groups=GROUPS)
    assert a.nodes.tobytes() == b.nodes.tobytes()
    assert np.array_equal(a.history["validation_error"], b.history["validation_error"])
    assert a.nodes.tobytes() != c.nodes.tobytes()


@pytest.mark.parametrize("name", sorted(MAKERS))
def test_files_copies_and_pickles_round_trip(ring, name, tmp_path):
    net = MAKERS[name](seed=2, t_max=9_000).fit(ring, 3_000, groups=GROUPS)
    path = tmp_path / "model.json"
    net.save(path)
    for back in (stragen.load(path), pickle.loads(pickle.dumps(net)), copy.copy(net)):
        assert type(back) is type(net)
        assert back.params == net.params and back.params["t_max"] == 9_000
        assert back.nodes.tobytes() == net.nodes.tobytes()
        assert np.array_equal(back.edges, net.edges)
        for key in ("iteration", "nodes", "edges", "validation_error", "validation_error_winner"):
            assert np.array_equal(back.history[key], net.history[key])
        assert back.validation_error(ring, 2_000) == net.validation_error(ring, 2_000)
    again = tmp_path / "again.json"
    stragen.load(path).save(again)
    assert again.read_text() == path.read_text()
    # An untrained model round-trips its parameters.
    fresh = tmp_path / "fresh.json"
    MAKERS[name](seed=9).save(fresh)
    assert stragen.load(fresh).params == MAKERS[name](seed=9).params


@pytest.mark.parametrize(
    "cls, kwargs, name",
    [
        (stragen.SOM, {"width": 0}, "width"),
        (stragen.SOM, {"height": 0}, "height"),
        (stragen.SOM, {"width": 1, "height": 1}, "width"),
        (stragen.SOM, {"width": 2**40, "height": 2**30}, "width"),
        (stragen.SOM, {"eps_i": 1.5}, "eps_i"),
        (stragen.SOM, {"eps_f": 0.0}, "eps_f"),
        (stragen.SOM, {"sigma_i": -1.0}, "sigma_i"),
        (stragen.SOM, {"sigma_f": float("nan")}, "sigma_f"),
        (stragen.SOM, {"t_max": 0}, "t_max"),
        (stragen.SOM, {"t_max": -5}, "t_max"),
        (stragen.NeuralGas, {"n_units": 1}, "n_units"),
        (stragen.NeuralGas, {"n_units": 2**40}, "n_units"),
        (stragen.NeuralGas, {"eps_i": 0.0}, "eps_i"),
        (stragen.NeuralGas, {"eps_f": 2.0}, "eps_f"),
        (stragen.NeuralGas, {"lambda_i": 0.0}, "lambda_i"),
        (stragen.NeuralGas, {"lambda_f": float("inf")}, "lambda_f"),
        (stragen.NeuralGas, {"t_max": 0}, "t_max"),
        (stragen.NeuralGas, {"history_samples": 0}, "history_samples"),
    ],
)
def test_bad_values_name_the_parameter(cls, kwargs, name):
    with pytest.raises(InvalidParameterError, match=rf"invalid parameter {name} = "):
        cls(**kwargs)
    with pytest.raises(ValueError):
        cls(**kwargs)


@pytest.mark.parametrize(
    "cls, kwargs, name",
    [
        (stragen.SOM, {"width": 2.5}, "width"),
        (stragen.SOM, {"sigma_i": "wide"}, "sigma_i"),
        (stragen.SOM, {"t_max": True}, "t_max"),
        (stragen.NeuralGas, {"n_units": "many"}, "n_units"),
        (stragen.NeuralGas, {"lambda_i": [1.0]}, "lambda_i"),
    ],
)
def test_wrong_types_name_the_parameter(cls, kwargs, name):
    with pytest.raises(ParameterTypeError, match=rf"invalid parameter {name} = "):
        cls(**kwargs)


def test_a_chain_with_one_row_or_one_column_is_the_same_lattice(ring):
    row = stragen.SOM(width=12, height=1, seed=1).fit(ring, 3_000, groups=GROUPS)
    col = stragen.SOM(width=1, height=12, seed=1).fit(ring, 3_000, groups=GROUPS)
    assert row.nodes.tobytes() == col.nodes.tobytes()
    assert np.array_equal(row.edges, col.edges)


def test_neural_gas_has_no_edges_and_beats_a_som_of_equal_size(ring):
    ng = stragen.NeuralGas(features="effector").fit(ring, 40_000, groups=GROUPS)
    som = stragen.SOM(features="effector").fit(ring, 40_000, groups=GROUPS)
    assert ng.n_nodes == som.n_nodes == 100
    assert ng.n_edges == 0 and ng.edges.shape == (0, 2)
    assert np.all(ng.history["edges"] == 0)
    assert ng.validation_error(ring, 5_000) < som.validation_error(ring, 5_000)
    assert np.all((radii(ng) > 0.95) & (radii(ng) < 2.05))
    g = ng.to_networkx()
    assert (g.number_of_nodes(), g.number_of_edges()) == (100, 0)
    with pytest.raises(UnreachableError):
        ng.plan(0, 1)
    assert ng.plan(3, 3).nodes.tolist() == [3]
    assert repr(ng) == "NeuralGas(nodes=100, edges=0)"


def test_neural_gas_defaults_are_the_thesis():
    p = stragen.NeuralGas().params
    # Thesis 3.2.1.2, after Martinetz (1993).
    assert (p["lambda_i"], p["lambda_f"], p["eps_i"], p["eps_f"]) == (10.0, 0.01, 0.5, 0.005)
    assert p["t_max"] is None and p["n_units"] == 100
    s = stragen.SOM().params
    assert (s["width"], s["height"], s["sigma_i"], s["sigma_f"]) == (10, 10, 3.0, 0.1)


# --- CHL, TRN, GCS ------------------------------------------------------------------------

# Each with small settings; the schedule models get a fixed t_max so a split
# run equals a whole one.
MAKERS_B = {
    "chl": lambda **kw: stragen.CHL(n_units=50, features="effector", **kw),
    "trn": lambda **kw: stragen.TRN(n_units=50, features="effector", t_max=6_000, **kw),
    "gcs": lambda **kw: stragen.GCS(lam=60, features="effector", **kw),
}


def test_chl_edges_are_delaunay_edges_of_the_fixed_centres(ring):
    spatial = pytest.importorskip("scipy.spatial")
    for n_units, seed in [(40, 0), (120, 1)]:
        net = stragen.CHL(n_units=n_units, features="effector", seed=seed).fit(ring, 20_000, groups=GROUPS)
        # The centres are distinct data rows and never moved.
        rows = {tuple(r) for r in ring}
        assert all(tuple(w) in rows for w in net.nodes)
        assert len({tuple(w) for w in net.nodes}) == n_units
        tri = spatial.Delaunay(net.nodes[:, :2])
        delaunay = set()
        for a, b, c in tri.simplices:
            delaunay |= {tuple(sorted(e)) for e in ((a, b), (b, c), (a, c))}
        edges = {tuple(sorted(e)) for e in net.edges.tolist()}
        assert len(edges) > n_units
        assert edges <= delaunay, sorted(edges - delaunay)[:5]
        # The induced triangulation: the ring's hole masks the Delaunay edges across it.
        assert len(edges) < len(delaunay)
    assert repr(stragen.CHL()) == "CHL(nodes=0, edges=0)"


def test_trn_units_are_neural_gas_and_its_edges_follow_the_ring(ring):
    trn = stragen.TRN(n_units=64, features="effector").fit(ring, 20_000, groups=GROUPS)
    ng = stragen.NeuralGas(n_units=64, features="effector").fit(ring, 20_000, groups=GROUPS)
    assert trn.nodes.tobytes() == ng.nodes.tobytes()
    assert trn.n_edges > 64
    mid = (trn.nodes[trn.edges[:, 0], :2] + trn.nodes[trn.edges[:, 1], :2]) / 2
    assert np.all(np.hypot(mid[:, 0], mid[:, 1]) > 0.9)
    p = stragen.TRN().params
    # Fritzke 1997, 5.3 (the thesis's Figure 12), Neural Gas's rates (3.2.1.2).
    assert (p["T_i"], p["T_f"], p["lambda_i"], p["eps_i"], p["n_units"]) == (20.0, 200.0, 10.0, 0.5, 100)
    path = trn.plan(int(trn.edges[0, 0]), int(trn.edges[0, 1]))
    assert len(path.nodes) == 2


def _is_pure_complex(cells: np.ndarray, edges: np.ndarray, n_nodes: int) -> None:
    k1 = cells.shape[1]
    cell_edges = set()
    for cell in cells.tolist():
        assert len(set(cell)) == k1, cell
        cell_edges |= {(min(a, b), max(a, b)) for i, a in enumerate(cell) for b in cell[i + 1 :]}
    assert len({tuple(sorted(c)) for c in cells.tolist()}) == len(cells)
    assert set(np.unique(cells).tolist()) == set(range(n_nodes))
    assert {tuple(sorted(e)) for e in edges.tolist()} == cell_edges


@pytest.mark.parametrize("k", [1, 2, 3])
def test_gcs_keeps_every_cell_a_k_simplex(ring, k):
    net = stragen.GCS(k=k, lam=50, features="effector", history_every=0)
    net.fit(ring, 50, groups=GROUPS)
    for _ in range(60):
        net.partial_fit(ring, 50, groups=GROUPS)
        cells = net.cells
        assert cells.shape[1] == k + 1
        _is_pure_complex(cells, net.edges, net.n_nodes)
    if k == 2:
        # Every edge lies in at least one triangle of the edge graph itself.
        adj = {i: set() for i in range(net.n_nodes)}
        for a, b in net.edges.tolist():
            adj[a].add(b)
            adj[b].add(a)
        assert all(adj[a] & adj[b] for a, b in net.edges.tolist())
    assert 10 < net.n_nodes <= k + 1 + 61
    assert stragen.GCS().cells.shape == (0, 3)


def test_gcs_learns_the_ring_and_removes_units_in_the_hole(ring):
    kept = stragen.GCS(features="effector", eta=0.0).fit(ring, 20_000, groups=GROUPS)
    pruned = stragen.GCS(features="effector").fit(ring, 20_000, groups=GROUPS)
    assert kept.n_nodes == 3 + 20_000 // 200
    assert pruned.n_nodes < kept.n_nodes
    h = pruned.history
    assert h["validation_error"][-1] < 0.5 * h["validation_error"][0]
    p = stragen.GCS().params
    # Thesis Figure 14 (after Fritzke 1997) and 3.3.1's removal threshold.
    assert (p["k"], p["eps_b"], p["eps_n"], p["lam"], p["alpha"], p["beta"], p["eta"]) == (
        2, 0.02, 0.006, 200, 0.2, 0.005, 0.09)


@pytest.mark.parametrize("name", sorted(MAKERS_B))
def test_partial_fit_continues_fit_bit_for_bit(ring, name):
    whole = MAKERS_B[name](seed=3).fit(ring, 6_000, groups=GROUPS)
    split = MAKERS_B[name](seed=3).fit(ring, 2_500, groups=GROUPS)
    split.partial_fit(ring, 1_000, groups=GROUPS).partial_fit(ring, 2_500, groups=GROUPS)
    assert split.nodes.tobytes() == whole.nodes.tobytes()
    assert np.array_equal(split.edges, whole.edges)
    if name == "gcs":
        assert np.array_equal(split.cells, whole.cells)
    # A fresh model's partial_fit is a fit.
    fresh = MAKERS_B[name](seed=3).partial_fit(ring, 6_000, groups=GROUPS)
    assert fresh.nodes.tobytes() == whole.nodes.tobytes()


@pytest.mark.parametrize("name", sorted(MAKERS_B))
def test_new_models_same_seed_same_map_and_round_trip(ring, name, tmp_path):
    a = MAKERS_B[name](seed=5).fit(ring, 4_000, groups=GROUPS)
    b = MAKERS_B[name](seed=5).fit(ring, 4_000, groups=GROUPS)
    c = MAKERS_B[name](seed=6).fit(ring, 4_000, groups=GROUPS)
    assert a.nodes.tobytes() == b.nodes.tobytes() and np.array_equal(a.edges, b.edges)
    assert np.array_equal(a.history["validation_error"], b.history["validation_error"])
    assert a.nodes.tobytes() != c.nodes.tobytes()
    path = tmp_path / "model.json"
    a.save(path)
    for back in (stragen.load(path), pickle.loads(pickle.dumps(a)), copy.copy(a)):
        assert type(back) is type(a) and back.params == a.params
        assert back.nodes.tobytes() == a.nodes.tobytes()
        assert np.array_equal(back.edges, a.edges)
        for key in ("iteration", "nodes", "edges", "validation_error", "validation_error_winner"):
            assert np.array_equal(back.history[key], a.history[key])
        assert back.validation_error(ring, 2_000) == a.validation_error(ring, 2_000)
    if name == "gcs":
        assert np.array_equal(stragen.load(path).cells, a.cells)
    again = tmp_path / "again.json"
    stragen.load(path).save(again)
    assert again.read_text() == path.read_text()
    with pytest.raises(stragen.StragenError, match="partial_fit"):
        stragen.load(path).partial_fit(ring, 10, groups=GROUPS)
    g = a.to_networkx()
    assert (g.number_of_nodes(), g.number_of_edges()) == (a.n_nodes, a.n_edges)


@pytest.mark.parametrize(
    "cls, kwargs, name",
    [
        (stragen.CHL, {"n_units": 1}, "n_units"),
        (stragen.CHL, {"n_units": 2**40}, "n_units"),
        (stragen.CHL, {"history_samples": 0}, "history_samples"),
        (stragen.TRN, {"n_units": 1}, "n_units"),
        (stragen.TRN, {"eps_i": 0.0}, "eps_i"),
        (stragen.TRN, {"lambda_f": -1.0}, "lambda_f"),
        (stragen.TRN, {"T_i": 0.0}, "T_i"),
        (stragen.TRN, {"T_f": float("nan")}, "T_f"),
        (stragen.TRN, {"t_max": 0}, "t_max"),
        (stragen.GCS, {"k": 0}, "k"),
        (stragen.GCS, {"k": 9}, "k"),
        (stragen.GCS, {"eps_b": 1.5}, "eps_b"),
        (stragen.GCS, {"eps_n": 0.0}, "eps_n"),
        (stragen.GCS, {"lam": 0}, "lam"),
        (stragen.GCS, {"alpha": 2.0}, "alpha"),
        (stragen.GCS, {"beta": 1.0}, "beta"),
        (stragen.GCS, {"eta": -0.5}, "eta"),
        (stragen.GCS, {"max_nodes": 2}, "max_nodes"),
    ],
)
def test_new_models_bad_values_name_the_parameter(cls, kwargs, name):
    with pytest.raises(InvalidParameterError, match=rf"invalid parameter {name} = "):
        cls(**kwargs)
    with pytest.raises(ValueError):
        cls(**kwargs)


@pytest.mark.parametrize(
    "cls, kwargs, name",
    [
        (stragen.CHL, {"n_units": 2.5}, "n_units"),
        (stragen.TRN, {"T_i": "old"}, "T_i"),
        (stragen.GCS, {"k": "two"}, "k"),
        (stragen.GCS, {"eta": [0.1]}, "eta"),
    ],
)
def test_new_models_wrong_types_name_the_parameter(cls, kwargs, name):
    with pytest.raises(ParameterTypeError, match=rf"invalid parameter {name} = "):
        cls(**kwargs)


def test_data_too_small_for_the_model_names_the_parameter(ring):
    with pytest.raises(InvalidParameterError, match="invalid parameter n_units = "):
        stragen.CHL(n_units=30).fit(ring[:20], 100, groups=GROUPS)
    with pytest.raises(InvalidParameterError, match="invalid parameter k = "):
        stragen.GCS(k=3).fit(ring[:3], 100, groups=GROUPS)
