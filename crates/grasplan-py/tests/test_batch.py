"""grasplan.batch on Ray: the same reports and table as ``grasplan batch``, failures kept to
their rows, and a stopped batch resumed without redoing a finished item."""

import csv
import io
import json
import shutil
import signal
import subprocess

import pytest

import grasplan
from grasplan import batch
from conftest import EXAMPLES, REPO, without_timing

ray = pytest.importorskip("ray")

BATCH = EXAMPLES / "batch" / "batch.toml"
TEMPLATE = EXAMPLES / "batch" / "template.toml"
MESHES = EXAMPLES / "batch" / "meshes"


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray of two CPUs for the module (its start takes seconds)."""
    handler = signal.getsignal(signal.SIGINT)
    ray.init(num_cpus=2, include_dashboard=False, logging_level="warning")
    yield
    ray.shutdown()
    # Ray may leave Ctrl-C ignored in this process (and so in every process it starts).
    signal.signal(signal.SIGINT, handler)


def table_without_times(text: str):
    """The rows of a results table without the `time_s` column (each run's own times)."""
    rows = list(csv.DictReader(io.StringIO(text)))
    for r in rows:
        r.pop("time_s")
    return rows


def reports(out):
    return {
        p.stem: without_timing(json.loads(p.read_text()))
        for p in sorted((out / "reports").glob("*.json"))
    }


def test_ray_batch_with_two_workers_gives_the_clis_table_and_reports(cli, local_ray, tmp_path):
    cli_out, ray_out = tmp_path / "cli", tmp_path / "ray"
    done = subprocess.run(
        [str(cli), "batch", str(BATCH), "--out", str(cli_out), "--threads", "2"],
        cwd=REPO,
        capture_output=True,
    )
    # Exit code 3: every item planned, some without an optimum (the example's tori, its
    # smallest ball).
    assert done.returncode == 3, done.stderr
    result = batch.run(BATCH, ray_out, workers=2)
    assert result.planned == 21 and result.resumed == 0 and result.failed == 0
    cli_table = (cli_out / "results.csv").read_text()
    assert result.table == (ray_out / "results.csv").read_text()
    assert table_without_times(result.table) == table_without_times(cli_table)
    assert [r["item"] for r in result.rows] == [it.name for it in batch.load(BATCH)]
    got, want = reports(ray_out), reports(cli_out)
    assert len(want) == 21
    assert got == want


def test_the_items_of_a_folder_are_the_clis(tmp_path):
    items = batch.folder(TEMPLATE, MESHES)
    assert [it.name for it in items] == sorted(p.stem for p in MESHES.glob("*.obj"))
    assert all(it.template == str(TEMPLATE) and it.scale == 1.0 for it in items)


def broken_batch(tmp_path):
    """Three items of the example's meshes and one whose mesh file is broken."""
    meshes = tmp_path / "meshes"
    meshes.mkdir()
    for name in ("box_0", "sphere_1", "lblock_0"):
        shutil.copy(MESHES / f"{name}.obj", meshes)
    (meshes / "broken.obj").write_text("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    return batch.folder(TEMPLATE, meshes)


def test_an_item_that_fails_is_reported_and_the_others_finish(local_ray, tmp_path):
    items = broken_batch(tmp_path)
    seen = []
    result = batch.run(items, tmp_path / "out", workers=2, progress=lambda d, t, r: seen.append((d, t)))
    by_item = {r["item"]: r for r in result.rows}
    assert by_item["broken"]["status"] == "error"
    assert by_item["broken"]["input_error"]
    assert "broken.obj" in by_item["broken"]["error"]
    assert {by_item[n]["status"] for n in ("box_0", "sphere_1", "lblock_0")} <= {"ok", "empty"}
    assert result.planned == 3 and result.failed == 1
    assert sorted(p.stem for p in (tmp_path / "out" / "reports").glob("*.json")) == [
        "box_0",
        "lblock_0",
        "sphere_1",
    ]
    assert seen == [(1, 4), (2, 4), (3, 4), (4, 4)]
    rows = table_without_times(result.table)
    assert [r["item"] for r in rows] == ["box_0", "broken", "lblock_0", "sphere_1"]
    assert rows[1]["status"] == "error" and "broken.obj" in rows[1]["error"]


def test_a_batch_started_again_redoes_no_finished_item(local_ray, tmp_path):
    items = broken_batch(tmp_path)
    out = tmp_path / "out"
    first = batch.run(items, out, workers=2)
    # As after a stop in the middle: one finished item's report is gone.
    (out / "reports" / "sphere_1.json").unlink()
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "reports").glob("*.json")}
    second = batch.run(items, out, workers=2)
    assert second.planned == 1 and second.resumed == 2 and second.failed == 1
    assert {p.name: p.stat().st_mtime_ns for p in (out / "reports").glob("*.json") if p.name in stamps} == stamps
    resumed = {r["item"] for r in second.rows if r["resumed"]}
    assert resumed == {"box_0", "lblock_0"}
    # Resumed rows are read from the reports, times included: the tables agree but for the
    # time of the item planned again.
    a, b = table_without_times(first.table), table_without_times(second.table)
    assert a == b
    # A third run plans only the item that fails (it is tried again each time).
    third = batch.run(items, out, workers=2)
    assert third.planned == 0 and third.resumed == 3 and third.failed == 1


def test_plan_item_needs_no_ray_and_writes_nothing(tmp_path):
    item = batch.folder(TEMPLATE, MESHES)[0]
    row, text = batch.plan_item(item, threads=1)
    assert row["item"] == item.name and row["status"] in ("ok", "empty")
    report = json.loads(text)
    assert report["feasible_count"] == row["feasible"]
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize(
    "kwargs, field",
    [({"threads": 0}, "threads"), ({"workers": 0}, "workers")],
)
def test_bad_arguments_raise_input_errors(tmp_path, kwargs, field):
    with pytest.raises(grasplan.InputError) as e:
        batch.run(BATCH, tmp_path, **kwargs)
    assert e.value.field == field


def test_two_items_of_one_name_are_an_input_error(tmp_path):
    item = batch.load(BATCH)[0]
    with pytest.raises(grasplan.InputError) as e:
        batch.run([item, item], tmp_path)
    assert e.value.field == "items"


def test_a_bad_batch_file_names_its_field(tmp_path):
    bad = tmp_path / "b.toml"
    bad.write_text('schema = "grasplan-batch/1"\n[[item]]\nname = "x"\n')
    with pytest.raises(grasplan.InputError) as e:
        batch.load(bad)
    assert e.value.file == str(bad)
    assert "item[0]" in (e.value.field or "")


def test_the_table_holds_the_rows_done_while_the_batch_runs(local_ray, tmp_path, monkeypatch):
    monkeypatch.setattr(batch, "TABLE_INTERVAL_S", 0.0)
    items = broken_batch(tmp_path)
    out = tmp_path / "out"
    seen = []

    def progress(done, total, row):
        if done < total:
            table = list(csv.DictReader(io.StringIO((out / "results.csv").read_text())))
            seen.append((done, len(table), row["item"] in {r["item"] for r in table}))

    batch.run(items, out, workers=2, progress=progress)
    assert seen == [(1, 1, True), (2, 2, True), (3, 3, True)]
