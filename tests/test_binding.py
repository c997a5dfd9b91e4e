"""The binding: node ids of any integer type, threads, copies and pickles,
per-pair plan errors, and the one mapping from core errors to exceptions."""

import copy
import pickle
import threading

import numpy as np
import pytest

import stragen
from stragen import exceptions
from stragen.exceptions import BusyError, InvalidParameterError, UnreachableError


@pytest.fixture()
def net(cloud):
    data, groups = cloud
    return stragen.Stragen(seed=0, history_every=0).fit(data, 3000, groups=groups)


# --- node ids ---------------------------------------------------------------


@pytest.mark.parametrize("kind", [np.int64, np.int32, np.uint16, int])
def test_numpy_integers_are_node_ids(net, kind):
    p = net.plan(0, 25)
    a, b = kind(p.nodes[0]), kind(p.nodes[-1])
    assert np.array_equal(net.plan(a, b).nodes, p.nodes)
    assert net.nearest_node(kind(7)) == 7
    many = stragen.plan_many(net, [a, kind(3)], [b, kind(3)])
    assert np.array_equal(many[0].nodes, p.nodes)
    assert list(many[1].nodes) == [3]


def test_node_ids_from_path_nodes_directly(net):
    p = net.plan(0, 25)
    assert np.array_equal(net.plan(p.nodes[0], p.nodes[-1]).nodes, p.nodes)


@pytest.mark.parametrize("bad", [-1, np.int64(-3), 2**70])
def test_bad_node_ids_name_the_node(net, bad):
    with pytest.raises(InvalidParameterError, match=r"invalid parameter node = -?\d+: a node id"):
        net.plan(bad, 0)


def test_complex_targets_are_refused(net):
    with pytest.raises(TypeError, match="complex"):
        net.plan({"effector": [1 + 2j, 0.0]}, 0)


# --- threads: reads during a fit, BusyError ------------------------------------


class _Gate:
    """A progress callback that holds a fit at its first chunk until released."""

    def __init__(self):
        self.started, self.release = threading.Event(), threading.Event()

    def __call__(self, done, total):
        self.started.set()
        assert self.release.wait(30)


def test_reads_during_a_fit_see_the_last_state_and_a_second_fit_is_busy(net, cloud):
    data, groups = cloud
    before = (net.n_nodes, net.nodes.copy(), net.plan(0, 25).nodes.copy())
    gate, errors = _Gate(), []

    def refit():
        try:
            net.fit(data, 5000, groups=groups, progress=gate)
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    worker = threading.Thread(target=refit)
    worker.start()
    try:
        assert gate.started.wait(30)
        # The fit is running: reads see the state before it, no borrow error.
        assert net.n_nodes == before[0]
        assert np.array_equal(net.nodes, before[1])
        assert np.array_equal(net.plan(0, 25).nodes, before[2])
        with pytest.raises(BusyError, match="another fit"):
            net.fit(data, 100, groups=groups)
    finally:
        gate.release.set()
        worker.join(30)
    assert not errors
    # The fit replaced the state when it finished.
    assert net.nodes.shape != before[1].shape or not np.array_equal(net.nodes, before[1])
    # Once the fit is over, fitting works again.
    net.fit(data, 100, groups=groups)


class _SlowTarget:
    """A plan target whose conversion blocks: the plan is running meanwhile."""

    def __init__(self, gate):
        self.gate = gate

    def __array__(self, dtype=None, copy=None):
        self.gate.started.set()
        assert self.gate.release.wait(30)
        return np.zeros(6)


def test_a_fit_while_a_plan_runs_is_busy(net, cloud):
    data, groups = cloud
    gate = _Gate()
    worker = threading.Thread(target=lambda: net.plan(_SlowTarget(gate), 0))
    worker.start()
    try:
        assert gate.started.wait(30)
        with pytest.raises(BusyError, match="plan"):
            net.fit(data, 100, groups=groups)
    finally:
        gate.release.set()
        worker.join(30)
    net.fit(data, 100, groups=groups)  # no plan runs any more


# --- copies and pickles -----------------------------------------------------------


def _same(a, b):
    assert type(a) is type(b)
    assert a.params == b.params
    assert np.array_equal(a.nodes, b.nodes) and np.array_equal(a.edges, b.edges)
    for k, v in a.history.items():
        assert np.array_equal(v, b.history[k]) if v is not None else b.history[k] is None


@pytest.mark.parametrize("cls", [stragen.Stragen, stragen.GNG, stragen.GWR])
def test_pickle_and_deepcopy_round_trip(cloud, cls):
    data, groups = cloud
    m = cls(seed=1).fit(data, 2000, groups=groups)
    _same(m, pickle.loads(pickle.dumps(m)))
    _same(m, copy.deepcopy(m))
    _same(cls(), pickle.loads(pickle.dumps(cls())))
    # The native object pickles too.
    raw = pickle.loads(pickle.dumps(m._model))
    assert np.array_equal(raw.nodes, m.nodes)


def test_pickles_hold_the_json_document_not_code(net):
    blob = pickle.dumps(net)
    assert b"stragen.model" in blob and b"_from_json" in blob


@pytest.mark.parametrize("make_copy", [copy.copy, copy.deepcopy])
def test_copies_are_independent(net, cloud, make_copy):
    data, groups = cloud
    nodes = net.nodes.copy()
    other = make_copy(net)
    other.fit(data, 500, groups=groups)
    assert np.array_equal(net.nodes, nodes)
    assert not np.array_equal(other.nodes, nodes)


# --- plan_many: typed errors per pair ------------------------------------------------


def test_plan_many_raises_each_pairs_own_error(cloud):
    data, groups = cloud
    # Two far-apart clusters: a map with two components.
    two = np.vstack([data[:200], data[:200] + 100.0])
    net = stragen.GNG(features="effector", lam=20, max_age=5, seed=0).fit(two, 4000, groups=groups)
    a, b = net.nodes[:, 2].argmin(), net.nodes[:, 2].argmax()
    with pytest.raises(UnreachableError, match=r"^pair 1: no path from node"):
        stragen.plan_many(net, [a, a], [a, b])
    out = stragen.plan_many(net, [a, a], [a, b], errors="none")
    assert out[0] is not None and out[1] is None
    assert np.isnan(out.lengths[1]) and isinstance(out.failures[1], UnreachableError)
    raw = net._model.plan_batch([a, a], [a, b])
    assert [k for k, _ in raw["failures"]] == [1] and list(raw["offsets"]) == [0, 1, 1]


def test_astar_with_hops_fails_the_call_with_a_parameter_error(net):
    for errors in ("raise", "none"):
        with pytest.raises(InvalidParameterError, match=r"method = \"astar\".*\"dijkstra\" or \"bfs\""):
            stragen.plan_many(net, [0, 1], [2, 3], method="astar", criterion="hops", errors=errors)
    with pytest.raises(InvalidParameterError) as info:
        net.plan(0, 2, method="astar", criterion="hops")
    assert "Csr" not in str(info.value)


def test_plan_reports_the_core_defaults(net):
    p = net.plan(0, 25)
    assert (p.method, p.criterion) == ("diffusion", "effector")
    no_effector = stragen.Stragen(neighborhood="a", activity="a", history_every=0).fit(
        np.random.default_rng(0).uniform(size=(300, 2)), 2000, groups={"a": [0, 1]}
    )
    assert no_effector.plan(0, 1).criterion == "hops"


# --- one mapping from every core error to its exception class -----------------------


def test_every_core_error_reaches_python_as_its_class(net, cloud, tmp_path):
    data, groups = cloud
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    nan = data.copy()
    nan[3, 1] = np.nan
    triggers = {
        exceptions.InvalidParameterError: lambda: stragen.Stragen(p=-1.0),
        exceptions.ParameterTypeError: lambda: stragen.Stragen(p="x"),
        exceptions.ShapeError: lambda: net.plan(np.zeros(5), 0),
        exceptions.NonFiniteError: lambda: stragen.Stragen().fit(nan, 10, groups=groups),
        exceptions.UnknownGroupError: lambda: net.plan({"wrist": [0.0]}, 0),
        exceptions.LayoutError: lambda: stragen.Stragen().fit(data, 10, groups={"effector": [9]}),
        exceptions.EmptyDataError: lambda: stragen.Stragen().plan(0, 1),
        exceptions.UnknownNodeError: lambda: net.plan(10**6, 0),
        exceptions.FileFormatError: lambda: stragen.load(bad),
        exceptions.DivergedError: lambda: stragen.GWR(features="effector", h0=20.0).fit(data, 3000, groups=groups),
    }
    for cls, trigger in triggers.items():
        with pytest.raises(cls) as info:
            trigger()
        assert type(info.value) is cls
    # Every class the package defines is covered: here, or by the tests named.
    elsewhere = {
        exceptions.StragenError,  # the base class
        exceptions.UnreachableError,  # test_plan_many_raises_each_pairs_own_error
        exceptions.BusyError,  # test_reads_during_a_fit_..., test_a_fit_while_a_plan_runs_is_busy
        exceptions.SchedulerError,  # test_sweep.py: test_bad_configs_fail_before_any_work (unreachable scheduler)
    }
    named = {getattr(exceptions, n) for n in exceptions.__all__}
    assert named == set(triggers) | elsewhere


# --- units cross the boundary ------------------------------------------------------------


def test_a_datasets_units_travel_with_the_map(tmp_path):
    ds = stragen.datasets.two_link(seed=0)
    net = stragen.Stragen(seed=0, history_every=0).fit(ds, 1000)
    assert net.column_units == ds.column_units
    assert net.column_units == ["cm"] * 4 + ["rad"] * 2
    net.save(tmp_path / "m.json")
    assert stragen.load(tmp_path / "m.json").column_units == ds.column_units
    # A plain array has no units; an untrained model has no columns.
    plain = stragen.Stragen(seed=0, history_every=0).fit(ds.data, 1000, groups=ds.groups)
    assert plain.column_units == [""] * ds.n_columns
    assert stragen.Stragen().column_units == []


# --- partial_fit ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [lambda: stragen.GNG(features="effector", seed=2), lambda: stragen.GWR(features="effector", seed=2),
     lambda: stragen.Stragen(seed=2, sigma_f=20.0)],
)
def test_partial_fit_continues_bit_for_bit(cloud, make):
    data, groups = cloud
    whole = make().fit(data, 3000, groups=groups)
    split = make().fit(data, 2000, groups=groups).partial_fit(data, 1000, groups=groups)
    assert np.array_equal(whole.nodes, split.nodes) and np.array_equal(whole.edges, split.edges)
    assert np.array_equal(whole.history["validation_error"], split.history["validation_error"])
    # Restarting instead of continuing gives another map.
    restarted = make().fit(data, 2000, groups=groups).fit(data, 1000, groups=groups)
    assert not np.array_equal(restarted.nodes, whole.nodes)


def test_partial_fit_streams_new_states_and_refuses_loaded_models(cloud, tmp_path):
    data, groups = cloud
    net = stragen.GNG(features="effector").fit(data, 1000, groups=groups)
    # Other states of the same layout join what GNG samples from...
    streamed = stragen.GNG(features="effector").fit(data, 1000, groups=groups)
    streamed.partial_fit(data[:50] + 100.0, 1000, groups=groups)
    assert streamed.nodes[:, 0].max() > 50, "nodes moved towards the new states"
    # ...and STRAGEN's Motor Babbling pool (tests/test_streaming.py).
    net.save(tmp_path / "m.json")
    with pytest.raises(InvalidParameterError, match="file"):
        stragen.load(tmp_path / "m.json").partial_fit(data, 100, groups=groups)
