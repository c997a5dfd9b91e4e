"""GNG and GWR through the Python API, on a two-link-like dataset built here."""

import re

import numpy as np
import pytest

import stragen
from stragen.exceptions import InvalidParameterError, UnknownGroupError

GROUPS = {"elbow": [0, 1], "effector": [2, 3], "angles": [4, 5]}


def two_link(seed: int = 0, a1: float = 2.0, a2: float = 1.5) -> np.ndarray:
    """Thesis 2.2.3: theta1 = 0, 3, ..., 357; theta2 from 0 by rand*30 while
    <= 330. Columns elbow x, y; effector x, y; theta1, theta2 in degrees."""
    rng = np.random.default_rng(seed)
    angles = []
    for t1 in range(0, 360, 3):
        t2 = 0.0
        while t2 <= 330:
            angles.append((t1, t2))
            t2 += rng.random() * 30
    q = np.array(angles, dtype=np.float64)
    r1, r12 = np.radians(q[:, 0]), np.radians(q[:, 0] + q[:, 1])
    elbow = a1 * np.stack([np.cos(r1), np.sin(r1)], axis=1)
    effector = elbow + a2 * np.stack([np.cos(r12), np.sin(r12)], axis=1)
    return np.hstack([elbow, effector, q])


@pytest.fixture(scope="module")
def data() -> np.ndarray:
    return two_link()


@pytest.mark.parametrize("features", [None, "effector"])
def test_gng_grows_202_nodes_in_40000_signals(data, features):
    net = stragen.GNG(features=features, seed=0).fit(data, 40_000, groups=GROUPS)
    # 2 + 40000 / lambda with lambda = 200 (thesis Table 7).
    assert net.n_nodes == 202
    assert net.nodes.shape == (202, 6)
    assert net.edges.dtype == np.int64 and net.edges.shape[1] == 2
    assert net.edges.min() >= 0 and net.edges.max() < 202
    # Every node has an edge (nodes left without edges are removed).
    assert set(np.unique(net.edges)) == set(range(202))
    h = net.history
    # The default schedule: log-spaced from 500 (history_spacing="log").
    assert h["iteration"].tolist() == [500, 1000, 1500, 2000, 3000, 4000, 6000, 8000, 12_000, 16_000, 24_000, 32_000, 40_000]
    assert h["nodes"][-1] == 202
    assert h["capped_at"] is None
    err = net.validation_error(data, 5_000, groups=GROUPS)
    assert 0 < err < 1.0
    assert err == net.validation_error(data, 5_000, groups=GROUPS, group="effector")


def test_gng_nodes_carry_the_other_columns(data):
    net = stragen.GNG(features=["effector"], seed=1).fit(data, 10_000, groups=GROUPS)
    angles = net.nodes[:, 4:]
    lo, hi = data[:, 4:].min(axis=0), data[:, 4:].max(axis=0)
    assert np.all(angles >= lo - 1e-9) and np.all(angles <= hi + 1e-9)
    # The angles moved with the nodes: not all still at the first samples.
    assert len(np.unique(angles[:, 0])) > 50


def test_gwr_runs_and_reports(data):
    net = stragen.GWR(features=["effector"], seed=0)
    assert net.n_nodes == 0 and net.history["iteration"].size == 0
    net.fit(data, 40_000, groups=GROUPS)
    assert net.n_nodes > 100
    assert net.nodes.shape == (net.n_nodes, 6)
    assert net.edges.shape == (net.n_edges, 2) and net.edges.dtype == np.int64
    h = net.history
    assert len(h["iteration"]) == len(h["nodes"]) == len(h["edges"]) == 13
    assert h["nodes"][-1] == net.n_nodes and h["edges"][-1] == net.n_edges
    assert h["validation_error"][-1] < h["validation_error"][0]
    assert 0 < net.validation_error(data, 5_000, groups=GROUPS) < 0.5
    assert repr(net) == f"GWR(nodes={net.n_nodes}, edges={net.n_edges})"
    assert repr(stragen.GWR()) == "GWR(nodes=0, edges=0)"


def test_gwr_node_cap_is_recorded(data):
    net = stragen.GWR(features="effector", max_nodes=30).fit(data, 5_000, groups=GROUPS)
    assert net.n_nodes <= 30
    assert net.history["capped_at"] is not None


@pytest.mark.parametrize("cls", [stragen.GNG, stragen.GWR])
def test_same_seed_same_network(data, cls):
    a = cls(features="effector", seed=5).fit(data, 8_000, groups=GROUPS)
    b = cls(features="effector", seed=5).fit(data, 8_000, groups=GROUPS)
    assert np.array_equal(a.nodes, b.nodes)
    assert np.array_equal(a.edges, b.edges)
    assert np.array_equal(a.history["validation_error"], b.history["validation_error"])
    c = cls(features="effector", seed=6).fit(data, 8_000, groups=GROUPS)
    assert not np.array_equal(a.nodes, c.nodes)


@pytest.mark.parametrize("cls", [stragen.GNG, stragen.GWR])
def test_normalized_learning_reports_raw_units(data, cls):
    net = cls(features="effector", normalize=True, seed=0).fit(data, 5_000, groups=GROUPS)
    lo, hi = data.min(axis=0), data.max(axis=0)
    assert np.all(net.nodes >= lo - 1e-9) and np.all(net.nodes <= hi + 1e-9)


# (parameter, refused value, the value as the message shows it, accepted neighbour)
GNG_BOUNDARIES = [
    ("eps_b", 0.0, "0", 0.0071),  # above eps_n = 0.007
    ("eps_b", 1.5, "1.5", 1.0),
    ("eps_n", -0.1, "-0.1", 0.0),
    ("eps_n", 0.1, "0.1", 0.099),  # below eps_b = 0.1, as GWR
    ("eps_n", 1.01, "1.01", 0.05),
    ("max_age", 0, "0", 1),
    ("max_age", -3, "-3", 1),
    ("lam", 0, "0", 1),
    ("alpha", 0.0, "0", 1e-9),
    ("alpha", 2.0, "2", 1.0),
    ("beta", 0.0, "0", 1e-9),
    ("beta", 1.5, "1.5", 1.0),
    ("max_nodes", 1, "1", 2),
    ("history_samples", 0, "0", 1),
    ("seed", -1, "-1", 0),
]

GWR_BOUNDARIES = [
    ("eps_b", 0.0, "0", 0.01),
    ("eps_n", 0.3, "0.3", 0.19),  # below eps_b = 0.2 (docs/thesis-readings.md, reading 4)
    ("eps_n", -0.1, "-0.1", 0.0),
    ("max_age", 0, "0", 1),
    ("a_T", 0.0, "0", 1e-9),
    ("a_T", 1.0, "1", 0.999),
    ("h_T", 0.0, "0", 1e-9),
    ("h0", -1.0, "-1", 1e-9),
    ("s", -1.0, "-1", 0.0),
    ("alpha_b", 0.0, "0", 1e-9),
    ("alpha_n", -1.0, "-1", 1e-9),
    ("tau_b", 0.0, "0", 1e-9),
    ("tau_n", float("nan"), "NaN", 1e-9),
    ("max_nodes", 0, "0", 2),
]


@pytest.mark.parametrize(
    "cls, name, bad, shown, good",
    [(stragen.GNG, *row) for row in GNG_BOUNDARIES] + [(stragen.GWR, *row) for row in GWR_BOUNDARIES],
)
def test_bad_parameters_are_refused_and_their_neighbours_accepted(cls, name, bad, shown, good):
    # The message names the argument as the caller spelled it (a_T, h_T, ...)
    # and the value received.
    with pytest.raises(InvalidParameterError, match=rf"^invalid parameter {name} = {re.escape(shown)}: "):
        cls(**{name: bad})
    params = cls(**{name: good}).params
    assert params[name] == good


@pytest.mark.parametrize("cls", [stragen.GNG, stragen.GWR])
def test_unknown_group_raises_and_keeps_the_model(data, cls):
    net = cls(features="wrist")
    with pytest.raises(UnknownGroupError, match="wrist"):
        net.fit(data, 100, groups=GROUPS)
    assert net.n_nodes == 0
    with pytest.raises(ValueError, match="validation"):
        cls(validation_group="")
    with pytest.raises(TypeError):
        cls(features=[1, 2])


def test_whole_vector_without_groups():
    rng = np.random.default_rng(3)
    pts = rng.uniform(size=(400, 3))
    net = stragen.GNG(lam=50).fit(pts, 2_000)
    assert net.n_nodes == 2 + 2_000 // 50
    assert net.validation_error(pts, 500) > 0


def test_validation_with_the_models_own_winner():
    """GNG on the full vector: the node it picks is farther on the effector
    than the effector's nearest node; for a model that learns on the effector
    both readings agree."""
    import stragen as sg

    ds = sg.datasets.two_link(seed=0, degrees=True)
    gng = sg.GNG(seed=0, history_every=0).fit(ds, 10_000)
    near = gng.validation_error(ds, 5000, group="effector")
    own = gng.validation_error(ds, 5000, group="effector", winner="model")
    assert own > near
    gwr = sg.GWR(features=["effector"], seed=0, history_every=0).fit(ds, 5000)
    assert gwr.validation_error(ds, 5000, winner="model") == gwr.validation_error(ds, 5000)
    with pytest.raises(ValueError, match="winner"):
        gwr.validation_error(ds, 10, winner="best")
