"""Streaming into STRAGEN: ``partial_fit`` with new states adds them to its
Motor Babbling pool, a batch given again is not added twice, and bad batches
are refused leaving the model as it was (docs/design.md, "Streaming")."""

import numpy as np
import pytest

import stragen
from stragen.exceptions import EmptyDataError, InvalidParameterError, LayoutError, NonFiniteError

GROUPS = {"effector": [0, 1], "angles": [2]}


def square(n: int, seed: int, dx: float = 0.0) -> np.ndarray:
    """``n`` effector positions uniform in the unit square moved ``dx`` right, and an angle."""
    xy = np.random.default_rng(seed).random((n, 2)) + [dx, 0.0]
    return np.column_stack([xy, np.arctan2(xy[:, 1], xy[:, 0])])


def model(**kw) -> stragen.Stragen:
    # A uniform history: every call below ends on a record, so runs split
    # into calls record what one call does.
    return stragen.Stragen(
        p=0.05, sigma_f=8.0, history_every=500, history_spacing="uniform", history_samples=200, seed=3, **kw
    )


def fitted(data: np.ndarray, t: int) -> stragen.Stragen:
    return model().fit(data, t, groups=GROUPS)


def same(a: stragen.Stragen, b: stragen.Stragen) -> bool:
    """Bit for bit: nodes, edges, wins, origins, history."""
    return (
        np.array_equal(a.nodes, b.nodes)
        and np.array_equal(a.edges, b.edges)
        and np.array_equal(a.wins, b.wins)
        and np.array_equal(a._model.origins, b._model.origins)
        and np.array_equal(a.history["validation_error"], b.history["validation_error"])
    )


def test_streamed_states_grow_the_map_where_they_are():
    here, there = square(2000, 1), square(2000, 2, dx=3.0)
    net = fitted(here, 6000)
    before = net.n_nodes
    assert (net.nodes[:, 0] > 2.0).sum() == 0
    net.partial_fit(there, 12_000, groups=GROUPS)
    far = net.nodes[:, 0] > 2.9
    assert far.sum() >= 50, f"{far.sum()} nodes on the new states ({before} before)"
    assert (~far).sum() >= before // 2, "the first states keep their nodes"
    # Their origins are rows of the new states, numbered after the first.
    origins = net._model.origins[far]
    assert np.all((origins == -1) | ((origins >= 2000) & (origins < 4000)))
    assert net.history["iteration"][-1] == 18_000


def test_a_batch_given_again_is_not_added_twice():
    here, there = square(1500, 4), square(1500, 5, dx=2.0)
    once = fitted(here, 3000).partial_fit(there, 6000, groups=GROUPS)
    again = fitted(here, 3000).partial_fit(there, 2000, groups=GROUPS)
    again.partial_fit(there, 1500, groups=GROUPS).partial_fit(here, 2500, groups=GROUPS)
    assert same(once, again)
    # Streaming is deterministic: the same seed, the same map.
    assert same(once, fitted(here, 3000).partial_fit(there, 6000, groups=GROUPS))


def test_batches_streamed_together_equal_their_concatenation():
    here, b, c = square(1500, 6), square(400, 7, dx=2.0), square(600, 8, dx=-2.0)
    parts = fitted(here, 2500).partial_fit(b, 0, groups=GROUPS).partial_fit(c, 5000, groups=GROUPS)
    whole = fitted(here, 2500).partial_fit(np.vstack([b, c]), 5000, groups=GROUPS)
    assert same(parts, whole)


@pytest.mark.parametrize(
    ("batch", "groups", "error", "match"),
    [
        (square(50, 9)[:, :2], {"effector": [0, 1]}, LayoutError, "same layout"),
        (square(50, 9), {"effector": [0, 1], "joints": [2]}, LayoutError, "same layout"),
        (np.array([[0.1, np.nan, 0.2], [0.3, 0.4, 0.5]]), GROUPS, NonFiniteError, "row 0, column 1"),
        (np.empty((0, 3)), GROUPS, EmptyDataError, "got 0"),
        (square(1, 9), GROUPS, EmptyDataError, "got 1"),
    ],
)
def test_bad_batches_are_refused_and_change_nothing(batch, groups, error, match):
    here = square(1000, 10)
    net, untouched = fitted(here, 2000), fitted(here, 2000)
    with pytest.raises(error, match=match):
        net.partial_fit(batch, 500, groups=groups)
    assert same(net, untouched)
    # Training goes on as if the call had not been made.
    net.partial_fit(here, 1000, groups=GROUPS)
    untouched.partial_fit(here, 1000, groups=GROUPS)
    assert same(net, untouched)


def test_an_offline_stragen_streams_and_shows_its_map_pruned():
    here = square(1000, 11)
    net = model(online=False).fit(here, 2000, groups=GROUPS)
    assert not np.any(net.nodes[:, 0] > 1.9)
    net.partial_fit(square(1000, 12, dx=2.0), 4000, groups=GROUPS)
    assert np.any(net.nodes[:, 0] > 1.9)
    assert net.prune_report is not None