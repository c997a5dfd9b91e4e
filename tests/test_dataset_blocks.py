"""Large datasets in bounded memory: ``uniform`` draws and fills blocks of
rows into the one output array, and a Dataset checks its values block by
block; any block size gives the same rows, bit for bit."""

import numpy as np
import pytest

from stragen import datasets
from stragen.datasets import generators, table
from stragen.exceptions import NonFiniteError
from stragen.obstacles import Disc
from stragen.robots import Puma560, TwoLink


@pytest.mark.parametrize(
    "make",
    [
        lambda: datasets.uniform(Puma560.corke(), 5000, seed=4),
        lambda: datasets.uniform(Puma560.corke(), 5000, seed=4, degrees=True, torques=True),
        # Rows left out: the output is trimmed (in place) to the free ones.
        lambda: datasets.uniform(TwoLink(), 5000, seed=4, obstacles=[Disc((2.2, 0.9), 0.5)]),
    ],
    ids=["puma", "puma-degrees-torques", "two-link-obstacles"],
)
def test_blocks_of_any_size_give_the_one_shot_rows(make, monkeypatch):
    monkeypatch.setattr(generators, "UNIFORM_BLOCK", 10**9)  # one block
    whole = make()
    monkeypatch.setattr(generators, "UNIFORM_BLOCK", 37)
    blocks = make()
    assert blocks.data.shape == whole.data.shape
    assert blocks.data.tobytes() == whole.data.tobytes()
    assert blocks.meta == whole.meta
    if "in_collision" in whole.meta:
        assert 0 < whole.meta["in_collision"] < 5000
    assert blocks.data.flags.c_contiguous and blocks.data.flags.owndata


def test_the_first_non_finite_value_is_found_whatever_the_blocks(monkeypatch):
    data = np.ones((100, 3))
    data[23, 2] = np.nan
    data[71, 0] = np.inf
    monkeypatch.setattr(table, "FINITE_CHECK_ROWS", 7)
    with pytest.raises(NonFiniteError, match=r"\(nan\) at row 23, column 2"):
        datasets.Dataset(data, ["a", "b", "c"], {"all": [0, 1, 2]})
    data[23, 2] = 0.0
    with pytest.raises(NonFiniteError, match=r"\(inf\) at row 71, column 0"):
        datasets.Dataset(data, ["a", "b", "c"], {"all": [0, 1, 2]})
