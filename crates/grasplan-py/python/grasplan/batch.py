"""Batch planning over a dataset on Ray: the batch of ``grasplan batch``, with items as Ray
tasks on this machine or a cluster.

The items are those of a batch file (``grasplan-batch/1``, :func:`load`) or of a folder of
meshes planned in one scene template (:func:`folder`). :func:`run` plans each item not yet
finished as a Ray task, writes its report to ``OUT/reports/ITEM.json`` as each result comes
back (whole or not at all), and ``OUT/results.csv`` at the end: the same files, and the
same table, as ``grasplan batch`` (only the ``time_s`` column differs between runs). While
it runs, ``results.csv`` holds the rows of the items done so far (rewritten at most once a
second, whole or not at all).

- An item that fails (a broken mesh, a bad scene) gets its error in its row; the others
  go on. It is tried again by the next run.
- An item whose report is in ``OUT`` already is not planned again (its row is read from
  the report), so a batch stopped and started again redoes no finished item.
- The reports are written by the process that calls :func:`run`; a worker needs the
  item's input files (scene, hand, mesh) at the same paths, so on a cluster put them on a
  shared file system or the same paths on every node, with grasplan installed there.

Ray is an optional dependency (``pip install 'grasplan[ray]'``), imported only by
:func:`run`.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

from grasplan import _grasplan

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["Item", "BatchResult", "load", "folder", "plan_item", "run"]

#: While a batch runs, ``OUT/results.csv`` holds the rows of the items done so far, written
#: at most this often (s); at the end it holds every item's row.
TABLE_INTERVAL_S = 1.0


@dataclass(frozen=True)
class Item:
    """One item: a whole ``scene``, or a ``mesh`` planned in a ``template`` scene (its
    object replaced; mesh coordinates × ``scale`` in the template's length unit). ``name``
    names its report and its row."""

    name: str
    scene: Optional[str] = None
    template: Optional[str] = None
    mesh: Optional[str] = None
    scale: float = 1.0

    def _tuple(self) -> Tuple[str, Optional[str], Optional[str], Optional[str], float]:
        return (self.name, self.scene, self.template, self.mesh, float(self.scale))


def _item(t: Sequence[Any]) -> Item:
    name, scene, template, mesh, scale = t
    return Item(
        name=name,
        scene=None if scene is None else str(scene),
        template=None if template is None else str(template),
        mesh=None if mesh is None else str(mesh),
        scale=scale,
    )


def load(path: PathLike) -> List[Item]:
    """The items of a batch file (``grasplan-batch/1``; paths relative to it), checked as
    ``grasplan batch`` checks them (:class:`grasplan.InputError` naming the field)."""
    return [_item(t) for t in _grasplan._batch_load(os.fspath(path))]


def folder(template: PathLike, meshes: PathLike) -> List[Item]:
    """An item for every ``.stl`` and ``.obj`` file of the folder ``meshes`` (in file-name
    order, named by file stem), each planned in the scene ``template`` at scale 1."""
    return [_item(t) for t in _grasplan._batch_folder(os.fspath(template), os.fspath(meshes))]


def plan_item(item: Item, threads: int = 1) -> Tuple[Dict[str, Any], Optional[str]]:
    """Plans one item on ``threads`` threads and returns its row (a dict: ``item``,
    ``status`` = ``ok`` | ``empty`` | ``error``, ``feasible``, ``time_s``, ``tasks`` as
    ``(task, grasp, q)``, ``error``, ``resumed``, ``input_error``) and its report's JSON
    text (``None`` for an item that failed). Writes nothing; never raises for the item's
    own failure."""
    return _grasplan._batch_plan(item._tuple(), threads)


@dataclass
class BatchResult:
    """What :func:`run` did: one row per item in batch order (see :func:`plan_item`), the
    table's text (``OUT/results.csv``) and its path."""

    rows: List[Dict[str, Any]]
    table: str
    table_path: Path
    planned: int = 0
    resumed: int = 0
    failed: int = field(default=0)


def _ray():
    try:
        import ray  # noqa: PLC0415 (optional: imported only when a batch runs)
    except ImportError as e:
        raise ImportError(
            "grasplan.batch.run needs Ray: pip install 'grasplan[ray]' (or pip install ray)"
        ) from e
    return ray


def run(
    items: Union[PathLike, Sequence[Item]],
    out: PathLike,
    *,
    address: Optional[str] = None,
    workers: Optional[int] = None,
    threads: int = 1,
    progress: Optional[Callable[[int, int, Dict[str, Any]], None]] = None,
) -> BatchResult:
    """Plans the ``items`` (a batch file's path, or a list of :class:`Item`) into the
    folder ``out`` (made if missing) as Ray tasks, and returns the rows and the table.

    ``address`` is a Ray cluster's address (``"auto"``, ``"ray://host:10001"``); ``None``
    starts a local Ray with ``workers × threads`` CPUs (default: every core) unless Ray is
    initialised already, and shuts it down at the end. Each task plans one item on
    ``threads`` threads and asks Ray for that many CPUs; at most ``workers`` tasks are in
    flight (default: as many as Ray schedules). ``progress(done, total, row)`` is called
    in this process as each item ends (finished items first). Ctrl-C cancels the tasks in
    flight and raises ``KeyboardInterrupt``; the reports written stay, so the next run goes
    on from there.
    """
    if isinstance(items, (str, os.PathLike)):
        items = load(items)
    items = list(items)
    if not all(isinstance(it, Item) for it in items):
        raise TypeError("items: expected a batch file's path or a list of grasplan.batch.Item")
    names = [it.name for it in items]
    if len(set(names)) != len(names):
        raise _argument_error("items", "two items have the same name")
    if threads < 1:
        raise _argument_error("threads", f"must be at least 1, got {threads}")
    if workers is not None and workers < 1:
        raise _argument_error("workers", f"must be at least 1, got {workers}")
    out = Path(out)
    (out / "reports").mkdir(parents=True, exist_ok=True)

    total = len(items)
    rows: List[Optional[Dict[str, Any]]] = [None] * total
    done = 0
    result = BatchResult(rows=[], table="", table_path=out / "results.csv")

    last_table = time.monotonic()

    def finish(i: int, row: Dict[str, Any]) -> None:
        nonlocal done, last_table
        rows[i] = row
        done += 1
        if row["status"] == "error":
            result.failed += 1
        # The table so far (the rows of the items done, in batch order), at most once a
        # second while the batch runs: a long batch can be watched. The end writes it whole.
        now = time.monotonic()
        if now - last_table >= TABLE_INTERVAL_S and done < total:
            last_table = now
            _grasplan._batch_write_table(os.fspath(out), [r for r in rows if r is not None])
        if progress is not None:
            progress(done, total, row)

    todo = []
    for i, it in enumerate(items):
        row = _grasplan._batch_finished(os.fspath(out), it.name)
        if row is None:
            todo.append(i)
        else:
            result.resumed += 1
            finish(i, row)

    if todo:
        ray = _ray()
        started = False
        if not ray.is_initialized():
            cpus = None if workers is None else workers * threads
            if address is None:
                ray.init(num_cpus=cpus, include_dashboard=False, logging_level="warning")
            else:
                ray.init(address=address, logging_level="warning")
            started = True
        try:
            task = ray.remote(num_cpus=threads)(plan_item)
            pending: Dict[Any, int] = {}
            queue = list(todo)
            limit = workers if workers is not None else len(queue)
            try:
                while queue or pending:
                    while queue and len(pending) < limit:
                        i = queue.pop(0)
                        pending[task.remote(items[i], threads)] = i
                    ready, _ = ray.wait(list(pending), num_returns=1)
                    for ref in ready:
                        i = pending.pop(ref)
                        try:
                            row, text = ray.get(ref)
                        except Exception as e:  # a worker that died, a task Ray could not run
                            row, text = _error_row(items[i].name, f"the Ray task failed: {e}"), None
                        if text is not None:
                            _grasplan._batch_write_report(os.fspath(out), items[i].name, text)
                            result.planned += 1
                        finish(i, row)
            except KeyboardInterrupt:
                for ref in pending:
                    ray.cancel(ref, force=True)
                raise
        finally:
            if started:
                ray.shutdown()

    result.rows = [r for r in rows if r is not None]
    result.table = _grasplan._batch_write_table(os.fspath(out), result.rows)
    return result


def _argument_error(field: str, message: str) -> Exception:
    e = _grasplan.InputError(f"`{field}`: {message}")
    e.field = field
    return e


def _error_row(name: str, error: str) -> Dict[str, Any]:
    return {
        "item": name,
        "status": "error",
        "feasible": None,
        "time_s": None,
        "tasks": [],
        "error": error,
        "resumed": False,
        "input_error": False,
    }
