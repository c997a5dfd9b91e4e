"""Planning over trained maps: diffusion, Dijkstra, A*, via-points, batches,
pattern completion, trajectories, obstacles and errors."""

import dataclasses
import threading

import networkx as nx
import numpy as np
import pytest

import stragen
from stragen.exceptions import ShapeError, UnknownNodeError, UnreachableError
from stragen.obstacles import Disc, collides


@pytest.fixture(scope="module")
def two_link_net():
    ds = stragen.datasets.two_link(seed=0)
    return ds, stragen.Stragen(seed=0).fit(ds, 20_000)


def graph_of(net, group="effector"):
    """The map as a networkx graph, edges weighted by their length on
    ``group``: the shorter arc on a periodic column (a full-circle joint)."""
    g = nx.Graph()
    g.add_nodes_from(range(net.n_nodes))
    cols = net.groups[group]
    pts = net.nodes[:, cols]
    periods = [net.column_periods[c] for c in cols]
    for a, b in net.edges.tolist():
        d = pts[a] - pts[b]
        for k, period in enumerate(periods):
            if period is not None:
                d[k] = (d[k] + period / 2) % period - period / 2
        g.add_edge(a, b, weight=float(np.linalg.norm(d)))
    return g


def assert_walk(g, nodes):
    assert len(set(nodes.tolist())) == len(nodes), "no node visited twice"
    for a, b in zip(nodes[:-1], nodes[1:]):
        assert g.has_edge(int(a), int(b)), "consecutive nodes share an edge"


def test_diffusion_is_a_shortest_path_in_hops(two_link_net):
    ds, net = two_link_net
    g = graph_of(net)
    rng = np.random.default_rng(0)
    for a, b in rng.integers(0, net.n_nodes, size=(30, 2)):
        p = net.plan(int(a), int(b), method="diffusion")
        assert p.nodes[0] == a and p.nodes[-1] == b
        assert_walk(g, p.nodes)
        assert len(p) - 1 == nx.shortest_path_length(g, int(a), int(b))
        assert p.energies.shape == p.nodes.shape and p.energies[-1] == 1.0


def test_dijkstra_and_astar_lengths_equal_networkx(two_link_net):
    ds, net = two_link_net
    g = graph_of(net)
    rng = np.random.default_rng(1)
    for a, b in rng.integers(0, net.n_nodes, size=(30, 2)):
        want = nx.dijkstra_path_length(g, int(a), int(b))
        for method in ("dijkstra", "astar"):
            p = net.plan(int(a), int(b), method=method, criterion="effector")
            assert_walk(g, p.nodes)
            assert p.length == pytest.approx(want, rel=1e-12, abs=1e-12)
    hops = net.plan(0, net.n_nodes - 1, method="dijkstra", criterion="hops")
    assert hops.length == nx.shortest_path_length(g, 0, net.n_nodes - 1)


def test_other_criteria_measure_their_group(two_link_net):
    ds, net = two_link_net
    # Both joints are full circles: an angle edge costs its shorter arc.
    assert net.column_periods[4:] == [2 * np.pi, 2 * np.pi]
    g = graph_of(net, "angles")
    for method in ("dijkstra", "astar"):
        p = net.plan(3, 200, method=method, criterion="angles")
        assert p.length == pytest.approx(nx.dijkstra_path_length(g, 3, 200), rel=1e-12)
    with pytest.raises(ValueError, match="torques"):
        net.plan(3, 200, criterion="torques")


def test_via_points_in_order(two_link_net):
    ds, net = two_link_net
    via = [40, 300, 120]
    p = net.plan(5, 250, via=via, method="dijkstra")
    pos = [int(np.nonzero(p.nodes == v)[0][0]) for v in via]
    assert pos == sorted(pos) and p.nodes[0] == 5 and p.nodes[-1] == 250
    g = graph_of(net)
    stops = [5, *via, 250]
    want = sum(nx.dijkstra_path_length(g, a, b) for a, b in zip(stops[:-1], stops[1:]))
    assert p.length == pytest.approx(want, rel=1e-12)


def test_via_points_of_every_sequence_kind(two_link_net):
    """A call without via-points is told apart by identity with the default:
    every empty sequence, and every kind of sequence of stops, plans as the
    list of the same stops does."""
    _, net = two_link_net
    direct = net.plan(5, 250, method="dijkstra").nodes
    for empty in ([], (), np.array([], dtype=np.int64), iter([]), (v for v in [])):
        assert np.array_equal(net.plan(5, 250, via=empty, method="dijkstra").nodes, direct)
    stops = [40, 300]
    want = net.plan(5, 250, via=stops, method="dijkstra").nodes
    assert not np.array_equal(want, direct)
    for kind in (tuple(stops), np.array(stops), iter(stops), (v for v in stops)):
        assert np.array_equal(net.plan(5, 250, via=kind, method="dijkstra").nodes, want)
    one_stop = net.plan(5, 250, via=[40], method="dijkstra").nodes
    assert np.array_equal(net.plan(5, 250, via=np.array([40]), method="dijkstra").nodes, one_stop)


def test_pattern_completion_picks_nearest_node(two_link_net):
    ds, net = two_link_net
    target = np.array([1.0, 2.5])
    node = net.nearest_node({"effector": target})
    eff = net.nodes[:, net.groups["effector"]]
    assert node == int(np.argmin(np.linalg.norm(eff - target, axis=1)))
    p = net.plan({"effector": [3.0, 0.0]}, {"effector": target})
    assert p.nodes[-1] == node
    # A full state resolves on the neighbourhood group.
    assert net.nearest_node(net.nodes[17]) == 17


def test_inverse_kinematics_by_lookup():
    """With the neighbourhood on elbow and effector positions (thesis Table 6)
    each node's angles agree with its positions, so an effector-space request
    yields joint angles. (With the effector alone a node averages elbow-up and
    elbow-down samples and its angles need not match: see the README.)"""
    ds = stragen.datasets.two_link(seed=0)
    groups = dict(ds.groups, positions=ds.groups["elbow"] + ds.groups["effector"])
    net = stragen.Stragen(neighborhood="positions", activity=["elbow", "effector"], seed=0)
    net.fit(ds.data, 20_000, groups=groups)
    robot = stragen.robots.TwoLink()
    fk = robot.fk(net.nodes[:, groups["angles"]])[:, :2, 3]
    err = np.linalg.norm(fk - net.nodes[:, groups["effector"]], axis=1)
    assert np.mean(err < 0.05) > 0.95
    p = net.plan({"effector": [3.0, 0.5]}, {"effector": [-1.0, 2.5]}, method="dijkstra")
    fk = robot.fk(p.group("angles"))[:, :2, 3]
    assert np.median(np.linalg.norm(fk - p.group("effector"), axis=1)) < 0.05


def test_trajectory_is_dense_and_wraps_theta1(two_link_net):
    ds, net = two_link_net
    p = net.plan({"effector": [3.4, -0.3]}, {"effector": [3.4, 0.3]}, method="dijkstra")
    traj = p.trajectory(stragen.robots.TwoLink(), max_step=np.radians(1.0))
    steps = np.abs(np.diff(traj.q, axis=0))
    # theta1 goes the short way round: no step of almost a full turn.
    assert steps.max() <= np.radians(1.0) + 1e-9
    # The densified rows pass through the path's nodes (modulo a full turn).
    diff = (traj.q[traj.node_rows] - p.group("angles") + np.pi) % (2 * np.pi) - np.pi
    assert np.abs(diff).max() < 1e-9
    # Effector positions and the largest jump, against the arm's formulas.
    _, effector = two_link_points(traj.q)
    np.testing.assert_allclose(traj.effector, effector, rtol=0, atol=1e-12)
    assert traj.max_jump == pytest.approx(np.linalg.norm(np.diff(effector, axis=0), axis=1).max(), rel=1e-12)
    assert traj.max_jump < 0.1
    cubic = p.trajectory(stragen.robots.TwoLink(), kind="cubic", max_step=np.radians(1.0))
    assert np.abs(np.diff(cubic.q, axis=0)).max() <= np.radians(1.0) + 1e-9


def test_unreachable_goal_is_an_error_not_a_hang():
    rng = np.random.default_rng(3)
    blobs = np.vstack([rng.normal(0, 0.05, (300, 2)), rng.normal(50, 0.05, (300, 2))])
    net = stragen.GNG(seed=0).fit(blobs, 5000, groups={"effector": [0, 1]})
    g = graph_of(net)
    comps = list(nx.connected_components(g))
    assert len(comps) >= 2
    a, b = min(comps[0]), min(comps[1])
    for method in ("diffusion", "dijkstra", "astar", "bfs"):
        with pytest.raises(UnreachableError, match="different components"):
            net.plan(a, b, method=method)
    paths = stragen.plan_many(net, [a, a], [b, a], errors="none")
    assert paths[0] is None and paths[1] is not None and len(paths[1]) == 1


def test_plan_many_equals_serial(two_link_net):
    ds, net = two_link_net
    rng = np.random.default_rng(4)
    starts = ds.data[rng.integers(0, len(ds.data), 64)]
    goals = ds.data[rng.integers(0, len(ds.data), 64)]
    many = stragen.plan_many(net, starts, goals, method="dijkstra")
    for s, g, p in zip(starts, goals, many):
        q = net.plan(s, g, method="dijkstra")
        assert np.array_equal(p.nodes, q.nodes) and p.length == q.length


@pytest.mark.parametrize("method", ["diffusion", "astar"])
def test_a_path_batch_holds_the_serial_paths_end_to_end(method):
    """Each pair of a PathBatch is the Path net.plan gives, field by field
    (energies for diffusion), and the flat arrays are those paths laid end
    to end; a failed pair is None, with a NaN length and its own error."""
    rng = np.random.default_rng(3)
    blobs = np.vstack([rng.normal(0, 0.05, (300, 2)), rng.normal(50, 0.05, (300, 2))])
    net = stragen.GNG(seed=0).fit(blobs, 5000, groups={"effector": [0, 1]})
    comps = list(nx.connected_components(graph_of(net)))
    big = sorted(max(comps, key=len))
    starts = [int(x) for x in rng.choice(big, 20)] + [min(comps[0])]
    goals = [int(x) for x in rng.choice(big, 20)] + [min(comps[1])]
    batch = stragen.plan_many(net, starts, goals, method=method, errors="none")
    assert isinstance(batch, stragen.PathBatch) and len(batch) == 21
    fields = [f.name for f in dataclasses.fields(stragen.Path)]
    serial = [net.plan(s, g, method=method) for s, g in zip(starts[:-1], goals[:-1])]
    for k, q in enumerate(serial):
        p = batch[k]
        assert set(vars(p)) == set(fields)
        for name in fields:
            a, b = getattr(p, name), getattr(q, name)
            assert np.array_equal(a, b) if isinstance(b, np.ndarray) else a == b, name
        assert p.nodes.dtype == np.int64 and isinstance(p.length, float)
        # A single plan's arrays are written in place: the map's nodes, bit for bit.
        assert np.array_equal(q.states, net.nodes[q.nodes]) and q.states.flags.c_contiguous
        assert q.nodes.dtype == np.int64 and q.states.dtype == np.float64
    assert np.array_equal(batch.nodes, np.concatenate([q.nodes for q in serial]))
    assert np.array_equal(batch.states, np.vstack([q.states for q in serial]))
    assert np.array_equal(np.diff(batch.offsets), [len(q) for q in serial] + [0])
    assert (batch.energies is None) == (method != "diffusion")
    assert batch[-1] is None and batch[20] is None and np.isnan(batch.lengths[-1])
    assert list(batch.failures) == [20] and isinstance(batch.failures[20], UnreachableError)
    assert batch.found.tolist() == [True] * 20 + [False]
    assert [p.length for p in batch[18:20]] == [q.length for q in serial[18:20]]
    assert np.array_equal(batch[np.int64(3)].nodes, serial[3].nodes)
    with pytest.raises(IndexError, match="pair 21 out of range for a batch of 21"):
        batch[21]
    assert "21 pairs, 20 found" in repr(batch)


def test_concurrent_plans_from_threads(two_link_net):
    ds, net = two_link_net
    pairs = [(int(a), int(b)) for a, b in np.random.default_rng(5).integers(0, net.n_nodes, (40, 2))]
    serial = [net.plan(a, b, method="diffusion").nodes.tolist() for a, b in pairs]
    results: dict[int, list] = {}

    def work(k):
        results[k] = [net.plan(a, b, method="diffusion").nodes.tolist() for a, b in pairs]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(results[k] == serial for k in range(4))


def two_link_points(q, a1=2.0, a2=1.5):
    """Elbow and effector of the thesis's two-link arm, written out (thesis 2.2.2)."""
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    elbow = a1 * np.column_stack([np.cos(q1), np.sin(q1)])
    return elbow, elbow + a2 * np.column_stack([np.cos(q12), np.sin(q12)])


def segment_distance(p0, p1, c):
    """Distance from point c to each segment p0[i]-p1[i], in numpy."""
    d = p1 - p0
    t = np.clip(np.einsum("ij,ij->i", c - p0, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0.0, 1.0)
    return np.linalg.norm(p0 + t[:, None] * d - c, axis=1)


def test_planning_around_an_obstacle():
    robot = stragen.robots.TwoLink()
    disc = Disc((2.0, 1.5), 0.5)
    ds = stragen.datasets.two_link(seed=0, obstacles=[disc])
    net = stragen.Stragen(seed=0).fit(ds, 20_000)
    p = net.plan({"effector": [3.3, 0.5]}, {"effector": [0.5, 3.3]}, method="dijkstra")
    # Every node on the path comes from a free sample, moved a little at most.
    assert not collides(robot, p.group("angles"), [disc]).any()
    traj = p.trajectory(robot, obstacles=[disc])
    assert traj.collisions.shape == (len(traj.q),)
    # A path through the free-space map seldom cuts the disc; either way the
    # trajectory reports exactly the rows whose links come within the disc's
    # radius of its centre (computed here, not by stragen.obstacles).
    elbow, effector = two_link_points(traj.q)
    centre = np.array(disc.center)
    base = np.zeros_like(elbow)
    gap = np.minimum(segment_distance(base, elbow, centre), segment_distance(elbow, effector, centre))
    clear = np.abs(gap - disc.radius) > 1e-9  # leave rows that only graze the rim to either answer
    np.testing.assert_array_equal(traj.collisions[clear], (gap <= disc.radius)[clear])
    np.testing.assert_allclose(traj.effector, effector, rtol=0, atol=1e-12)
    # A path that sweeps the arm across the disc: the colliding rows are
    # exactly those the formulas say.
    q = np.array([[0.0, 0.3], [np.pi / 2, 0.3]])
    elbow, effector = two_link_points(q)
    across = stragen.plan.Path(
        nodes=np.array([0, 1]),
        states=np.hstack([elbow, effector, q]),
        length=0.0,
        method="dijkstra",
        criterion="hops",
        energies=None,
        groups=ds.groups,
    )
    traj = across.trajectory(robot, obstacles=[disc], max_step=np.radians(0.5))
    elbow, effector = two_link_points(traj.q)
    gap = np.minimum(segment_distance(np.zeros_like(elbow), elbow, centre), segment_distance(elbow, effector, centre))
    clear = np.abs(gap - disc.radius) > 1e-9
    assert 0 < traj.collisions.sum() < len(traj.q)
    np.testing.assert_array_equal(traj.collisions[clear], (gap <= disc.radius)[clear])


def test_bad_plan_input(two_link_net):
    ds, net = two_link_net
    with pytest.raises(ValueError, match="method"):
        net.plan(0, 1, method="greedy")
    with pytest.raises(ValueError, match="wrist"):
        net.plan({"wrist": [0, 0]}, 1)
    with pytest.raises(ValueError, match="target state"):
        net.plan([1.0, 2.0], 1)
    with pytest.raises(ValueError, match="non-finite"):
        net.plan({"effector": [np.nan, 1.0]}, 1)
    with pytest.raises(ValueError, match="effector"):
        net.plan({"effector": [1.0, 2.0, 3.0]}, 1)
    with pytest.raises(UnknownNodeError, match=r"node 1000000 does not exist \(the network has \d+ nodes\)"):
        net.plan(0, 10**6)
    assert len(net.plan(0, net.n_nodes - 1)) >= 1  # the last node is a valid neighbour
    with pytest.raises(ValueError, match="fit"):
        stragen.Stragen().plan(0, 1)
    with pytest.raises(ShapeError, match=r"goals has shape 1 targets, expected 2"):
        stragen.plan_many(net, [0, 1], [2], method="dijkstra")
    assert len(stragen.plan_many(net, [0, 1], [2, 3], method="dijkstra")) == 2


def test_paths_carry_the_groups_and_periods_of_the_last_training():
    """A map keeps its paths' groups and periods between trainings (shared
    by its paths, single or batched); a new fit on other columns renews them."""
    ds = stragen.datasets.two_link(seed=0)
    net = stragen.GNG(seed=0, features=["effector"], history_every=0).fit(ds, 3000)
    first = net.plan(0, 1, method="dijkstra")
    assert first.groups == net.groups and first.periods == net.column_periods
    batch = stragen.plan_many(net, [0, 2], [1, 3], method="dijkstra")
    assert all(p.groups == net.groups and p.periods == net.column_periods for p in batch)
    other = np.column_stack([ds.data, ds.data[:, :1]])  # one more column, other groups
    groups = {"effector": net.groups["effector"], "extra": [other.shape[1] - 1]}
    net.fit(other, 3000, groups=groups)
    again = net.plan(0, 1, method="dijkstra")
    assert again.groups == net.groups == groups
    assert len(again.periods) == other.shape[1] and again.states.shape[1] == other.shape[1]


def test_node_targets_of_every_integer_kind_and_the_whole_path(two_link_net):
    """Python and numpy integers name nodes (a bool does not), and a path
    made by the core carries every field of ``Path``, as its constructor
    would set them."""
    ds, net = two_link_net
    p = net.plan(0, 5, method="dijkstra")
    for start in (np.int64(0), np.uint8(0), np.array(0)):
        assert np.array_equal(net.plan(start, np.int32(5), method="dijkstra").nodes, p.nodes)
    with pytest.raises((TypeError, ValueError)):
        net.plan(True, 5)
    fields = {f.name for f in dataclasses.fields(stragen.plan.Path)}
    assert set(vars(p)) == fields
    rebuilt = stragen.plan.Path(**{name: getattr(p, name) for name in fields})
    assert rebuilt == p and rebuilt.nodes.dtype == np.int64 and isinstance(p.length, float)
