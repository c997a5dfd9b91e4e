"""Shared fixtures: small datasets built in numpy, independent of stragen.datasets."""

import numpy as np
import pytest


def two_link_cloud(seed: int = 0) -> tuple[np.ndarray, dict[str, list[int]]]:
    """A two-link cloud like thesis 2.2.3 (radians): elbow, effector, angles."""
    rng = np.random.default_rng(seed)
    t1 = np.radians(np.arange(0, 360, 3.0))
    inc = rng.random((t1.size, 40)) * 30
    t2 = np.concatenate([np.zeros((t1.size, 1)), np.cumsum(inc, axis=1)], axis=1)
    keep = t2 <= 330
    q1 = np.broadcast_to(t1[:, None], t2.shape)[keep]
    q2 = np.radians(t2[keep])
    ex, ey = 2.0 * np.cos(q1), 2.0 * np.sin(q1)
    fx, fy = ex + 1.5 * np.cos(q1 + q2), ey + 1.5 * np.sin(q1 + q2)
    data = np.column_stack([ex, ey, fx, fy, q1, q2])
    return data, {"elbow": [0, 1], "effector": [2, 3], "angles": [4, 5]}


@pytest.fixture(scope="session")
def cloud():
    return two_link_cloud(0)


@pytest.fixture(scope="session")
def small_net(cloud):
    import stragen

    data, groups = cloud
    return stragen.Stragen(seed=0).fit(data, 3000, groups=groups)


@pytest.fixture(scope="session")
def small_model_text(small_net, tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "small.json"
    small_net.save(path)
    return path.read_text()
