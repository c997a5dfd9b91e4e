"""save/load for every model type: exact round trips."""

import numpy as np
import pytest

import stragen


@pytest.mark.parametrize(
    "make",
    [
        lambda: stragen.Stragen(seed=1),
        lambda: stragen.Stragen(online=False, seed=1),
        lambda: stragen.GNG(features=["effector"], seed=1),
        lambda: stragen.GWR(features=["effector"], seed=1),
    ],
    ids=["stragen-online", "stragen-offline", "gng", "gwr"],
)
def test_round_trip_every_model(make, cloud, tmp_path):
    data, groups = cloud
    net = make().fit(data, 5000, groups=groups)
    path = tmp_path / "model.json"
    net.save(path)
    back = stragen.load(path)
    assert type(back) is type(net)
    assert np.array_equal(back.nodes, net.nodes)
    assert np.array_equal(back.edges, net.edges)
    assert back.groups == net.groups
    for key in ("iteration", "nodes", "edges", "validation_error", "validation_error_winner"):
        assert np.array_equal(back.history[key], net.history[key])
    assert back.validation_error(data, 3000, group="effector") == net.validation_error(data, 3000, group="effector")
    # Saving the loaded model gives the same file.
    again = tmp_path / "again.json"
    back.save(again)
    assert again.read_text() == path.read_text()


def test_untrained_round_trip(tmp_path):
    path = tmp_path / "fresh.json"
    stragen.GWR(a_T=0.9).save(path)
    back = stragen.load(path)
    assert isinstance(back, stragen.GWR) and back.n_nodes == 0


def test_save_never_leaves_a_partial_file(cloud, tmp_path):
    data, groups = cloud
    net = stragen.Stragen().fit(data, 2000, groups=groups)
    path = tmp_path / "model.json"
    net.save(path)
    before = path.read_text()
    with pytest.raises(OSError):
        net.save(tmp_path / "missing-dir" / "model.json")
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["model.json"]
