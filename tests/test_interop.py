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


def test_robot_file_json_and_toml(tmp_path):
    from stragen import cli
    from stragen.robots import TwoLink, load_robot

    toml = tmp_path / "arm.toml"
    toml.write_text(
        'name = "planar"\nunit = "cm"\naxes = "xy"\ndegrees = true\n'
        "[[links]]\na = 2.0\nalpha = 0\nd = 0\n[[links]]\na = 1.5\nalpha = 0\nd = 0\nqlim = [0, 330]\n"
    )
    robot = load_robot(toml)
    q = np.array([[0.3, 1.1], [2.0, -0.4]])
    np.testing.assert_allclose(robot.fk(q), TwoLink().fk(q), atol=1e-12)
    assert robot.qlim[1, 1] == pytest.approx(np.radians(330))
    js = tmp_path / "arm.json"
    js.write_text('{"links": [{"a": 1.0, "alpha": 1.5707963267948966, "d": 0.5}, {"a": 1.0, "alpha": 0, "d": 0}]}')
    assert load_robot(js).dof == 2
    out = tmp_path / "arm.npz"
    assert cli.main(["dataset", "file", "--robot", str(toml), "--n", "500", "--out", str(out), "--quiet"]) == 0
    ds = stragen.Dataset.load(out)
    assert ds.data.shape[0] == 500
    bad = tmp_path / "bad.toml"
    bad.write_text("links = 3")
    with pytest.raises(ValueError, match="links"):
        load_robot(bad)
    bad.write_text("[[links]]\na = 'x'\nalpha = 0\nd = 0\n")
    with pytest.raises(ValueError):
        load_robot(bad)
    bad.write_text("not toml [")
    with pytest.raises(ValueError, match="not a valid"):
        load_robot(bad)
    assert cli.main(["dataset", "file", "--out", str(out)]) == 2
