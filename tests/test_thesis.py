"""`stragen thesis --quick` end to end, and `stragen train`."""

import re

import stragen
from stragen import cli, thesis


def test_thesis_quick_writes_every_file(tmp_path):
    out = tmp_path / "results"
    assert cli.main(["thesis", "--out", str(out), "--quick", "--quiet"]) == 0
    report = (out / "report.md").read_text()
    for title in ("Table 7", "Table 8", "PUMA 560"):
        assert title in report
    figures = re.findall(r"\]\((figure[^)]+\.png)\)", report)
    assert len(figures) == 8
    for name in figures:
        assert (out / name).stat().st_size > 1000
    # Every model of Table 7 has a row with the thesis's value beside it.
    for model, ref in thesis.THESIS["table7"].items():
        assert re.search(rf"\| {model} \|.*\| {ref['nodes']} \|", report)


def test_thesis_rejects_zero_seeds(tmp_path, capsys):
    assert cli.main(["thesis", "--out", str(tmp_path), "--seeds", "0", "--quiet"]) == 2
    assert "seeds" in capsys.readouterr().err


def test_train_command(tmp_path, capsys):
    data = tmp_path / "two.npz"
    assert cli.main(["dataset", "two-link", "--out", str(data)]) == 0
    for model in ("stragen", "gng", "gwr"):
        out = tmp_path / f"{model}.json"
        args = ["train", str(data), "--model", model, "--t-max", "3000", "--out", str(out)]
        args += ["--validation-iterations", "1000"]
        assert cli.main(args) == 0
        net = stragen.load(out)
        assert net.n_nodes > 2 and net.params["seed"] == 0
        assert f"wrote {out}" in capsys.readouterr().out
    assert cli.main(["train", str(data), "--model", "gng", "--offline", "--out", str(out)]) == 2
    assert cli.main(["train", str(tmp_path / "nope.npz"), "--out", str(out)]) == 2
    assert cli.main(["train", str(data), "--groups", "wrist", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "wrist" in err and "Traceback" not in err
