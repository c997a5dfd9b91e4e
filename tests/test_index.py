"""The core's nearest-neighbour index, seen from Python."""

import numpy as np
import pytest

from stragen import _core
from stragen.exceptions import NonFiniteError, StragenError


def brute_filter(points: np.ndarray, min_dist: float) -> list[int]:
    kept: list[int] = []
    for i, p in enumerate(points):
        if all(np.sum((points[k] - p) ** 2) > min_dist**2 for k in kept):
            kept.append(i)
    return kept


@pytest.mark.parametrize("dim", [2, 3])
def test_min_dist_filter_matches_brute_force(dim):
    rng = np.random.default_rng(0)
    pts = rng.uniform(-2, 2, size=(800, dim))
    kept = _core.min_dist_filter(pts, 0.3)
    assert kept.dtype == np.int64
    assert kept.tolist() == brute_filter(pts, 0.3)


def test_nearest_two_matches_numpy():
    rng = np.random.default_rng(1)
    pts = rng.uniform(size=(500, 3))
    qs = rng.uniform(size=(50, 3))
    got = _core.nearest_two(pts, qs)
    d = ((qs[:, None, :] - pts[None, :, :]) ** 2).sum(-1)
    order = np.argsort(d, axis=1, kind="stable")[:, :2]
    assert got.shape == (50, 2)
    assert np.array_equal(got, order)


def test_bad_input_raises_value_error():
    with pytest.raises(NonFiniteError, match="non-finite"):
        _core.min_dist_filter(np.array([[0.0, np.nan]]), 0.1)
    with pytest.raises(ValueError, match="min_dist"):
        _core.min_dist_filter(np.zeros((3, 2)), -1.0)
    with pytest.raises(StragenError, match="columns"):
        _core.nearest_two(np.zeros((3, 2)), np.zeros((1, 3)))
