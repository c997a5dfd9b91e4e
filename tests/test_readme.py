"""The README's Python tour runs as written, and its printed numbers hold."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_tour_runs(tmp_path, monkeypatch):
    text = README.read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "the README has a Python tour"
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    net = namespace["net"]
    # The planning block continues the tour.
    exec(compile(blocks[1], "README.md", "exec"), namespace)
    assert len(namespace["paths"]) == 100 and namespace["traj"].q.shape[1] == 2
    assert (tmp_path / "path.png").exists()
    # The values the tour prints in its comments.
    assert (net.n_nodes, net.n_edges) == (422, 879)
    assert net.nodes.shape == (422, 6)
    assert round(net.validation_error(namespace["ds"], iterations=40_000), 4) == 0.0946
    assert (tmp_path / "map.png").exists() and (tmp_path / "two_link.json").exists()
