"""Exports: networkx, rustworkx (when installed), CSV."""

import networkx as nx
import numpy as np
import pytest

import stragen


@pytest.fixture(scope="module")
def net(cloud):
    data, groups = cloud
    return stragen.Stragen(seed=0).fit(data, 5000, groups=groups)


def test_networkx_export(net):
    g = net.to_networkx()
    assert g.number_of_nodes() == net.n_nodes and g.number_of_edges() == net.n_edges
    a, b = net.edges[0]
    eff = net.nodes[:, net.groups["effector"]]
    assert g.edges[int(a), int(b)]["weight"] == pytest.approx(np.linalg.norm(eff[a] - eff[b]))
    assert np.array_equal(g.nodes[3]["angles"], net.nodes[3, net.groups["angles"]])
    p = net.plan(0, net.n_nodes - 1, method="dijkstra")
    assert p.length == pytest.approx(nx.dijkstra_path_length(g, 0, net.n_nodes - 1))
    hops = net.to_networkx(weight="hops")
    assert {d["weight"] for _, _, d in hops.edges(data=True)} == {1.0}


def test_rustworkx_export(net):
    import rustworkx as rx
    g = net.to_rustworkx()
    assert isinstance(g, rx.PyGraph) and g.num_nodes() == net.n_nodes and g.num_edges() == net.n_edges


def test_csv_export(net, tmp_path):
    nodes_file, edges_file = net.to_csv(tmp_path)
    nodes = np.loadtxt(nodes_file, delimiter=",", skiprows=1)
    edges = np.loadtxt(edges_file, delimiter=",", skiprows=1, dtype=np.int64)
    assert np.array_equal(nodes[:, 1:], net.nodes) and np.array_equal(edges, net.edges)
    header = nodes_file.read_text().splitlines()[0]
    assert header.startswith("id,elbow_0,elbow_1,effector_0,effector_1,angles_0,angles_1")
