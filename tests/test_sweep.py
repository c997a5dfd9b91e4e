"""Sweeps (stragen.sweep, docs/sweeps.md): configuration checks, cells and
their ids, the serial and Dask backends, failures, resume.

The Dask tests run a LocalCluster of two worker processes on the loopback
interface (one for the module) and one a sweep starts itself."""

from __future__ import annotations

import csv
import json
import os
import signal

import pytest

import stragen.sweep
from stragen.cli import main
from stragen.exceptions import InvalidParameterError, ParameterTypeError, SchedulerError
from stragen.sweep.cells import expand
from stragen.sweep.store import LOG

distributed = pytest.importorskip("distributed")
pa = pytest.importorskip("pyarrow")
import pyarrow.parquet as pq  # noqa: E402

SMALL = {
    "seeds": 2,
    "t_max": [1500],
    "datasets": [
        {"robot": "two-link"},
        {"name": "disc", "robot": "two-link", "obstacles": [{"type": "disc", "center": [2.2, 0.9], "radius": 0.5}]},
    ],
    "models": [
        {"model": "stragen", "params": {"history_every": 0}, "grid": {"p": [0.02, 0.03]}},
        {"model": "gwr", "params": {"features": "effector", "history_every": 0}},
    ],
    "measure": {"validation_iterations": 2000, "queries": 12},
}
"""12 cells of a few milliseconds each."""

TIMING = ("fit_seconds", "measure_seconds")


def untimed(rows):
    """The rows without their timing columns."""
    return [{k: v for k, v in row.items() if k not in TIMING} for row in rows]


def with_failures(tmp_path):
    """SMALL with a STRAGEN neighbourhood the two-link data lacks (those
    cells fail when they fit) and a dataset file (scattered to workers)."""
    from stragen import datasets

    datasets.two_link(seed=3).save(tmp_path / "data.npz")
    return {
        **SMALL,
        "datasets": [{"file": str(tmp_path / "data.npz"), "robot": "two-link"}],
        "models": [{"model": "stragen", "params": {"history_every": 0}, "grid": {"neighborhood": ["effector", "wrist"]}}],
    }


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """SMALL run serially: the reference table."""
    return stragen.sweep.run(SMALL, tmp_path_factory.mktemp("serial") / "out", progress=False)


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster of two single-threaded worker processes on loopback."""
    from stragen.sweep.cluster import local_cluster

    with local_cluster(2) as c:
        yield c


@pytest.fixture()
def client(cluster):
    with distributed.Client(cluster, set_as_default=False) as c:
        yield c


# --- the serial run ------------------------------------------------------------------


def test_a_serial_sweep_writes_every_cell_once(serial):
    assert serial.complete and serial.cells == serial.finished == serial.ran == 12
    assert serial.failed == serial.lost == 0
    out = serial.out
    rows = list(csv.DictReader(open(out / "results.csv", encoding="utf-8")))
    assert [r["cell_id"] for r in rows] == [r["cell_id"] for r in serial.rows]
    assert len({r["cell_id"] for r in rows}) == 12
    table = pq.read_table(out / "results.parquet")
    assert table.num_rows == 12 and table.column_names == list(rows[0])
    assert table.schema.field("nodes").type == pa.int64() and table.schema.field("param.p").type == pa.float64()
    assert table.column("validation_error").to_pylist() == [r["validation_error"] for r in serial.rows]
    for row in serial.rows:
        assert row["status"] == "ok" and row["nodes"] > 0 and row["edges"] > 0
        assert 0 < row["validation_error"] < 1 and row["e1"] > 0 and row["e2"] > 0
        assert 0 <= row["executable"] <= row["answered"] <= 1
        # Without obstacles every path found is executable; the disc blocks some.
        if row["dataset"] == "two-link":
            assert row["executable"] == row["answered"]
    assert any(r["executable"] < r["answered"] for r in serial.rows if r["dataset"] == "disc")
    # One figure per swept setting (dataset, model, p), none for fixed ones.
    assert sorted(p.name for p in serial.plots) == ["dataset.png", "model.png", "param-p.png"]
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in serial.plots)


def test_cell_ids_depend_on_what_the_result_depends_on_only():
    cells = expand(stragen.sweep.load_config(SMALL))
    renamed = {**SMALL, "datasets": [dict(SMALL["datasets"][1], name="other"), SMALL["datasets"][0]], "models": SMALL["models"][::-1]}
    assert {c.id for c in expand(stragen.sweep.load_config(renamed))} == {c.id for c in cells}
    # p = 1 and p = 1.0 are the same cell; another value, seed or t_max another.
    one = {**SMALL, "models": [{"model": "stragen", "params": {"p": 1}}]}
    one_f = {**SMALL, "models": [{"model": "stragen", "params": {"p": 1.0}}]}
    ids = {c.id for c in expand(stragen.sweep.load_config(one))}
    assert ids == {c.id for c in expand(stragen.sweep.load_config(one_f))}
    for change in ({"seeds": [0, 5]}, {"t_max": [1600]}, {"measure": {"queries": 3}}):
        assert {c.id for c in expand(stragen.sweep.load_config({**one, **change}))} != ids


def test_random_search_draws_are_stable_and_keep_their_prefix():
    def draws(samples, seed=0):
        cfg = {**SMALL, "random_seed": seed, "models": [{"model": "gwr", "random": {"samples": samples, "a_T": {"uniform": [0.5, 0.9]}, "max_age": {"integers": [10, 90]}}}]}
        return [(c.params["a_T"], c.params["max_age"]) for c in expand(stragen.sweep.load_config(cfg)) if c.seed == 0 and c.dataset.name == "two-link"]

    four, eight = draws(4), draws(8)
    assert four == draws(4) and eight[:4] == four and len(set(eight)) == 8
    assert all(0.5 <= a <= 0.9 and 10 <= m <= 90 and isinstance(m, int) for a, m in eight)
    assert draws(4, seed=1) != four


# --- the Dask backend ------------------------------------------------------------------


def test_local_cluster_workers_run_the_core_single_threaded(client):
    assert set(client.run(lambda: os.environ.get("RAYON_NUM_THREADS")).values()) == {"1"}
    assert set(client.nthreads().values()) == {1}


def test_one_worker_two_workers_and_serial_give_the_same_table(serial, cluster, tmp_path):
    # workers=1: a LocalCluster the sweep starts; the module's cluster has two.
    one = stragen.sweep.run(SMALL, tmp_path / "one", workers=1, progress=False)
    two = stragen.sweep.run(SMALL, tmp_path / "two", scheduler=cluster.scheduler_address, progress=False)
    assert one.complete and two.complete
    assert untimed(one.rows) == untimed(two.rows) == untimed(serial.rows)
    strip = [c for c in pq.read_table(serial.out / "results.parquet").column_names if c not in TIMING]
    tables = [pq.read_table(r.out / "results.parquet").select(strip) for r in (serial, one, two)]
    assert tables[0].equals(tables[1]) and tables[0].equals(tables[2])


def test_cells_go_several_to_a_task_large_ones_first():
    from stragen.sweep.cluster import MAX_CHUNK, chunks

    for n, workers in [(1, 2), (12, 2), (80, 2), (200, 2), (10_000, 2), (200, 0), (37, 5)]:
        sizes = [len(task) for task in chunks(list(range(n)), workers)]
        assert sum(sizes) == n and sizes == sorted(sizes, reverse=True), (n, workers)
        assert max(sizes) <= MAX_CHUNK and sizes[-1] == 1
        assert [c for task in chunks(list(range(n)), workers) for c in task] == list(range(n))
    assert [len(t) for t in chunks(list(range(200)), 2)][:3] == [16, 16, 16]
    assert len(chunks(list(range(200)), 2)) < 200 / 4


def test_tasks_of_several_cells_give_the_serial_table(cluster, tmp_path):
    """80 cells on two workers, up to 10 a task, with a scattered dataset
    file and failing cells among them."""
    config = {**with_failures(tmp_path), "seeds": 20, "t_max": [200], "measure": {"validation_iterations": 200, "queries": 0}}
    config["models"][0]["grid"]["p"] = [0.02, 0.03]
    result = stragen.sweep.run(config, tmp_path / "cluster", scheduler=cluster.scheduler_address, progress=False)
    reference = stragen.sweep.run(config, tmp_path / "serial", progress=False)
    assert len(result.rows) == 80 and result.failed == 40
    assert untimed(result.rows) == untimed(reference.rows)


@pytest.mark.parametrize("backend", ["serial", "cluster"])
def test_a_failing_cell_is_recorded_and_the_rest_complete(cluster, tmp_path, backend):
    config = with_failures(tmp_path)
    scheduler = cluster.scheduler_address if backend == "cluster" else None
    result = stragen.sweep.run(config, tmp_path / "out", scheduler=scheduler, progress=False)
    assert result.complete and result.cells == 4 and result.failed == 2
    for row in result.rows:
        if row["param.neighborhood"] == "wrist":
            assert row["status"] == "error" and row["error"].startswith("UnknownGroupError") and "wrist" in row["error"]
            assert row["nodes"] is None
        else:
            assert row["status"] == "ok" and row["error"] == "" and row["nodes"] > 0
    # An error is a function of the cell: a resume does not run it again.
    again = stragen.sweep.run(config, tmp_path / "out", scheduler=scheduler, progress=False)
    assert again.ran == 0 and untimed(again.rows) == untimed(result.rows)


def test_killing_a_worker_loses_nothing(cluster, client, tmp_path):
    config = {**SMALL, "seeds": 4, "t_max": [40_000], "datasets": SMALL["datasets"][:1], "measure": {"validation_iterations": 40_000, "queries": 12}}
    before = dict(client.run(os.getpid))
    victim = sorted(before)[0]

    killed = []

    def kill_once(row):
        if not killed:  # after the first row: the other worker is busy with a cell
            os.kill(before[victim], signal.SIGKILL)
            killed.append(row)

    result = stragen.sweep.run(config, tmp_path / "killed", scheduler=cluster.scheduler_address, progress=False, on_row=kill_once)
    client.wait_for_workers(2, timeout=30)
    assert before[victim] not in client.run(os.getpid).values()  # the worker did die
    assert result.complete and result.lost == 0 and result.failed == 0
    reference = stragen.sweep.run(config, tmp_path / "serial", progress=False)
    assert untimed(result.rows) == untimed(reference.rows)


def test_resuming_skips_finished_cells(serial, cluster, tmp_path):
    out = tmp_path / "out"
    seen = []

    def interrupt_after_five(row):
        seen.append(row["cell_id"])
        if len(seen) == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stragen.sweep.run(SMALL, out, progress=False, on_row=interrupt_after_five)
    assert len((out / LOG).read_bytes().splitlines()) == 5
    assert len(list(csv.DictReader(open(out / "results.csv", encoding="utf-8")))) == 5
    # A crash mid-write leaves a torn last line: it is dropped, not misread.
    with open(out / LOG, "ab") as f:
        f.write(b'{"cell_id": "torn", "sta')
    ran = []
    resumed = stragen.sweep.run(SMALL, out, progress=False, on_row=lambda row: ran.append(row["cell_id"]))
    assert resumed.ran == 7 and not set(ran) & set(seen)
    assert untimed(resumed.rows) == untimed(serial.rows)
    assert (out / LOG).read_bytes().count(b"\n") == 12 and b"torn" not in (out / LOG).read_bytes()
    # Interrupted on the cluster too: the queued tasks are cancelled, and a resume finishes.
    out2 = tmp_path / "cluster"
    seen.clear()
    with pytest.raises(KeyboardInterrupt):
        stragen.sweep.run(SMALL, out2, scheduler=cluster.scheduler_address, progress=False, on_row=interrupt_after_five)
    resumed = stragen.sweep.run(SMALL, out2, scheduler=cluster.scheduler_address, progress=False)
    assert resumed.ran == 7 and untimed(resumed.rows) == untimed(serial.rows)


# --- bad configurations: one clear error each, before any work -----------------------------

BAD = [
    ('[[models]]\nmodel = "stragn"', InvalidParameterError, r"models\[0\]\.model: unknown model 'stragn'; expected one of stragen, gng"),
    ('[[models]]\nmodel = "stragen"\ngrid = { pp = [0.1] }', InvalidParameterError, r"unknown parameter 'pp' of stragen; its parameters: neighborhood"),
    ('[[models]]\nmodel = "stragen"\ngrid = { q = [10, "many"] }', ParameterTypeError, r"grid\.q\[1\] = 'many': expected an integer, got str"),
    ('[[models]]\nmodel = "gwr"\nparams = { a_T = true }', ParameterTypeError, r"params\.a_T = True: expected a number \(float\), got bool"),
    ('[[models]]\nmodel = "stragen"\ngrid = { p = [] }', InvalidParameterError, r"grid\.p: an empty list: the sweep would have no cells"),
    ('seeds = []\n[[models]]\nmodel = "stragen"', InvalidParameterError, r"seeds: an empty list"),
    ('[[models]]\nmodel = "stragen"\ngrid = { p = [0.02, -1.0] }', InvalidParameterError, r"grid\.p\[1\]: invalid parameter p = -1"),
]


def write_config(tmp_path, body):
    """A TOML file: ``seeds = 2`` (unless ``body`` starts with its own
    seeds), the two-link dataset, then ``body``."""
    head, rest = body.split("\n", 1) if body.startswith("seeds") else ("seeds = 2", body)
    path = tmp_path / "sweep.toml"
    path.write_text(f'{head}\n[[datasets]]\nrobot = "two-link"\n{rest}\n', encoding="utf-8")
    return path


@pytest.mark.parametrize("body, cls, match", BAD)
def test_bad_configs_fail_before_any_work(tmp_path, capsys, body, cls, match):
    path = write_config(tmp_path, body)
    with pytest.raises(cls, match=match) as info:
        stragen.sweep.run(path, tmp_path / "out", workers=2)
    assert type(info.value) is cls
    assert not (tmp_path / "out").exists()
    # The command line: one line, exit code 2, no traceback.
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--workers", "2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("stragen: error: sweep config ") and "Traceback" not in err[0]
    assert not (tmp_path / "out").exists()


def test_an_unreachable_scheduler_fails_before_any_work(tmp_path, monkeypatch):
    path = write_config(tmp_path, '[[models]]\nmodel = "stragen"')
    with pytest.raises(SchedulerError, match=r"no Dask scheduler answers at tcp://127\.0\.0\.1:9 within 1 s"):
        stragen.sweep.run(path, tmp_path / "out", scheduler="tcp://127.0.0.1:9", connect_timeout=1)
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", "tcp://127.0.0.1:9")
    with pytest.raises(SchedulerError):
        stragen.sweep.run(path, tmp_path / "out", connect_timeout=1)
    with pytest.raises(InvalidParameterError, match="expected SCHEME://HOST:PORT"):
        stragen.sweep.run(path, tmp_path / "out", scheduler="tcp://nowhere")
    assert not (tmp_path / "out").exists()


def test_the_command_line_runs_and_resumes_a_sweep(tmp_path, capsys):
    body = '[[models]]\nmodel = "stragen"\nparams = { history_every = 0 }\ngrid = { p = [0.02, 0.03] }\n[measure]\nqueries = 4'
    path = write_config(tmp_path, body)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    assert "4 of 4 cells finished (4 run now" in capsys.readouterr().out
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    assert "4 of 4 cells finished (0 run now" in capsys.readouterr().out
    saved = json.loads((out / "sweep.json").read_text())
    assert saved["cells"] == 4 and saved["config"]["seeds"] == [0, 1]
