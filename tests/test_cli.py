"""The `stragen` command line (through main(argv)) and the dataset figures."""

import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

from stragen import plot
from stragen.cli import main
from stragen.datasets import Dataset, puma560, two_link
from stragen.exceptions import LayoutError, UnknownGroupError

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_dataset_two_link_writes_data_and_plot(tmp_path, capsys):
    out, png = tmp_path / "two.npz", tmp_path / "two.png"
    assert main(["dataset", "two-link", "--seed", "0", "--out", str(out), "--plot", str(png)]) == 0
    ds = Dataset.load(out)
    np.testing.assert_array_equal(ds.data, two_link(seed=0).data)
    assert png.read_bytes()[:8] == PNG_MAGIC
    stdout = capsys.readouterr().out
    assert f"{len(ds)} rows" in stdout and str(png) in stdout


def test_dataset_puma_options(tmp_path):
    out = tmp_path / "puma.npz"
    assert main(["dataset", "puma560", "--seed", "2", "--out", str(out), "--degrees", "--min-dist", "0.5"]) == 0
    ds = Dataset.load(out)
    ref = puma560(seed=2, min_dist=0.5, degrees=True)
    np.testing.assert_array_equal(ds.data, ref.data)
    assert ds.units["angles"] == "deg" and ds.meta["parameters"]["min_dist"] == 0.5


def test_dataset_puma_plot(tmp_path):
    png = tmp_path / "p.png"
    assert main(["dataset", "puma560", "--out", str(tmp_path / "p.npz"), "--plot", str(png), "--min-dist", "0.4"]) == 0
    assert png.read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize(
    "argv, match",
    [
        (["dataset", "scara", "--out", "x.npz"], "invalid choice: 'scara'"),
        (["dataset", "two-link", "--seed", "-1", "--out", "x.npz"], "non-negative integer"),
        (["dataset", "two-link", "--seed", "abc", "--out", "x.npz"], "non-negative integer"),
        (["dataset", "puma560", "--min-dist", "-0.2", "--out", "x.npz"], "finite number >= 0"),
        (["dataset", "puma560", "--min-dist", "nan", "--out", "x.npz"], "finite number >= 0"),
        (["dataset", "two-link", "--min-dist", "0.2", "--out", "x.npz"], "puma560 only"),
        (["dataset", "two-link"], "--out"),
        (["dataset", "two-link", "--out", "{missing}/x.npz"], "no such directory"),
        (["frobnicate"], "invalid choice"),
        ([], "COMMAND"),
    ],
)
def test_user_errors_exit_2_with_one_line(tmp_path, capsys, monkeypatch, argv, match):
    monkeypatch.chdir(tmp_path)
    argv = [a.replace("{missing}", str(tmp_path / "missing")) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("stragen: error: ")
    assert match in lines[0]
    assert "Traceback" not in err
    assert not (tmp_path / "x.npz").exists()


def test_help_and_version(capsys):
    assert main(["--help"]) == 0
    assert "dataset" in capsys.readouterr().out
    assert main(["--version"]) == 0
    assert "stragen" in capsys.readouterr().out


def test_python_dash_m(tmp_path):
    out = tmp_path / "m.npz"
    run = subprocess.run(
        [sys.executable, "-m", "stragen", "dataset", "two-link", "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    assert Dataset.load(out).n_rows > 0
    bad = subprocess.run(
        [sys.executable, "-m", "stragen", "dataset", "nope", "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2
    assert bad.stderr.startswith("stragen: error:") and "Traceback" not in bad.stderr


# --- figures ------------------------------------------------------------------


def test_scatter_two_link_is_2d():
    ds = two_link(seed=0)
    fig = plot.dataset_figure(ds)
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    assert ax.name == "rectilinear"
    (points,) = ax.collections
    np.testing.assert_array_equal(points.get_offsets(), ds.group("effector"))
    assert "effector_x (cm)" == ax.get_xlabel()


def test_scatter_puma_is_3d_and_accepts_an_ax():
    ds = puma560(seed=0, min_dist=0.5)
    fig = plot.scatter(ds, "wrist")
    assert fig.axes[0].name == "3d"
    assert fig.axes[0].get_zlabel() == "wrist_z (cm)"
    host = Figure()
    ax = host.add_subplot(projection="3d")
    assert plot.scatter(ds, ax=ax, title="mine") is host
    assert ax.get_title() == "mine"


def test_scatter_bad_groups():
    ds = puma560(seed=0, min_dist=0.5)
    with pytest.raises(UnknownGroupError, match="torques"):
        plot.scatter(ds, "torques")
    with pytest.raises(LayoutError, match="6 columns"):
        plot.scatter(ds, "angles")
    with pytest.raises(LayoutError, match="3d"):
        plot.scatter(ds, ax=Figure().add_subplot())
