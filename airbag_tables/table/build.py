"""The offline build of the chart database: solve every grid cell, write one HDF5 file.

The grid's cells are cut into blocks of consecutive cells (C order) and solved with
joblib, on local processes (``loky``) or on a Dask cluster (``dask``). Each finished
block is saved atomically in a checkpoint folder beside the output, so a killed build
resumes where it stopped and gives the same file (the folder is named by the code's
fingerprint; on a first build it is computed beside the workers, and the blocks
finished meanwhile wait in memory until then: :class:`_Checkpoints`). The table is written to
a temporary file in the output's folder and moved over the output only when complete:
an interrupted or failed build never leaves a half-written table and never damages the
one that was there.
"""

from __future__ import annotations

import collections
import concurrent.futures
import contextlib
import glob
import hashlib
import json
import os
import shutil
import tempfile
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..solver import Status
from .check import CellCheck
from .compute import (
    BLOCK_CELLS,
    BLOCK_LINES,
    assemble,
    burst_thresholds,
    lookup_side,
    solve_block,
    solve_lines,
)
from .fingerprint import fingerprint
from .grid import DEFAULT_GRID, Grid
from .location import default_output
from .schema import GRADE_UNCHECKED, read_attrs, write_table
from .warmup import warm_kernels

#: joblib backends a build runs on.
BACKENDS: tuple[str, ...] = ("loky", "dask", "threading", "sequential")


class BuildError(Exception):
    """A build that cannot start or finish; its message says why and what to do."""


@dataclass
class BuildSummary:
    """What a build did."""

    path: Path
    cells: int
    solved: int
    wall_time: float
    status_counts: dict[str, int]
    file_size: int
    resumed_blocks: int = 0
    up_to_date: bool = False
    peak_memory_mb: float = field(default=0.0)
    checked_cells: int = 0
    rechecked_cells: int = 0
    rough_cells: int = 0

    def report(self) -> str:
        """Aligned human-readable summary."""
        if self.up_to_date:
            return f"{self.path}: up to date ({self.cells} cells); use --force to rebuild"
        rate = self.solved / self.wall_time if self.wall_time > 0 else float("nan")
        lines = [
            f"table      {self.path}",
            f"cells      {self.cells} ({self.solved} solved now, "
            f"{self.resumed_blocks} blocks resumed)",
            f"wall time  {self.wall_time:.1f} s ({rate:.0f} cells/s)",
            f"file size  {self.file_size / 1e6:.1f} MB",
            f"memory     {self.peak_memory_mb:.0f} MB peak (this process)",
            "status     " + ", ".join(f"{k} {v}" for k, v in self.status_counts.items()),
            f"checked    {self.checked_cells} lookup cells at their midpoints (and k = 0, "
            f"no-patch faces), {self.rechecked_cells} again with the surplus, "
            f"{self.rough_cells} rough (solved directly by a lookup)",
        ]
        return "\n".join(lines)


def _build_key(grid: Grid, block_cells: int, table_fingerprint: str) -> str:
    text = json.dumps(
        {"grid": grid.digest, "block": block_cells, "fingerprint": table_fingerprint},
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _run_task(grid: Grid, kind: str, block: int, block_cells: int, thresholds: np.ndarray):
    if kind == "cells":
        return kind, *solve_block(grid, block, block_cells)
    return kind, *solve_lines(grid, block, thresholds)


class _Checkpoints:
    """The checkpoint folder of a build, named by the grid, the block size and the
    code's fingerprint, where each finished block is saved atomically.

    The fingerprint builds and looks up a small probe table: about 4 s once its
    kernels are compiled (:mod:`.warmup`), and it was 35 s of a fresh install's first
    build when it compiled them. Where nothing is there to compare it with (no table at
    the output, or ``force``, and no checkpoint folder of this output) it is computed in
    a background thread while the workers solve (:meth:`in_background`), and the
    finished blocks wait in memory until it is known. A build killed before then has
    saved nothing and starts again from the beginning; an error in the fingerprint is
    raised where the build next saves a block, or at its end.
    """

    def __init__(self, out: Path, grid: Grid, block_cells: int, value: Any, force: bool) -> None:
        self._out, self._grid, self._block_cells = out, grid, block_cells
        self._value = value  # the fingerprint, or a Future of it
        self._force = force  # empty an existing folder of the same key first
        self._folder: Path | None = None
        self._waiting: dict[tuple[str, int], dict[str, np.ndarray]] = {}

    @classmethod
    def in_background(
        cls, out: Path, grid: Grid, block_cells: int, force: bool, compute: Any
    ) -> _Checkpoints:
        """Checkpoints whose fingerprint ``compute()`` runs in a daemon thread (an
        interrupted build does not wait for it to exit)."""
        future: concurrent.futures.Future = concurrent.futures.Future()

        def run() -> None:
            try:
                future.set_result(compute())
            except BaseException as exc:  # re-raised where the build asks for it
                future.set_exception(exc)

        threading.Thread(target=run, name="fingerprint", daemon=True).start()
        return cls(out, grid, block_cells, future, force)

    @property
    def known(self) -> bool:
        """The fingerprint is known (computed, or done in its thread)."""
        return isinstance(self._value, str) or self._value.done()

    def fingerprint(self) -> str:
        """The code's fingerprint (waits for its thread; a failure there raises here)."""
        if not isinstance(self._value, str):
            self._value = self._value.result()
        return self._value

    def folder(self) -> Path | None:
        """The folder, created once the fingerprint is known (and the blocks that waited
        for it saved); None before."""
        if self._folder is None and self.known:
            key = _build_key(self._grid, self._block_cells, self.fingerprint())
            folder = self._out.parent / f".build-{self._out.name}-{key}"
            if self._force and folder.exists():
                shutil.rmtree(folder)
            folder.mkdir(exist_ok=True)
            self._folder = folder
            for (kind, block), arrays in self._waiting.items():
                _save_block(folder, kind, block, arrays)
            self._waiting.clear()
        return self._folder

    def save(self, kind: str, block: int, arrays: dict[str, np.ndarray]) -> None:
        """Save a finished block, or keep it until the folder is known."""
        folder = self.folder()
        if folder is None:
            self._waiting[(kind, block)] = arrays
        else:
            _save_block(folder, kind, block, arrays)

    def remove(self) -> None:
        """Remove the folder once the table is written (blocks still waiting are
        dropped: they are in the table)."""
        self._waiting.clear()
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)


def _save_block(folder: Path, kind: str, block: int, arrays: dict[str, np.ndarray]) -> None:
    final = folder / f"{kind}_{block:06d}.npz"
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
    with os.fdopen(fd, "wb") as fh:
        np.savez(fh, **arrays)
    os.replace(tmp, final)


def _load_blocks(folder: Path, kind: str, n_blocks: int) -> dict[int, dict[str, np.ndarray]]:
    done = {}
    for path in folder.glob(f"{kind}_*.npz"):
        block = int(path.stem.split("_")[1])
        if block < n_blocks:
            try:
                with np.load(path) as z:
                    done[block] = {k: z[k] for k in z.files}
            except (OSError, ValueError, EOFError):
                path.unlink(missing_ok=True)  # a damaged checkpoint is solved again
    return done


def _check_output(path: Path) -> None:
    parent = path.parent
    if path.is_dir():
        msg = f"--out {str(path)!r} is a directory; give a file path inside it"
        raise BuildError(msg)
    if parent.exists() and not parent.is_dir():
        msg = f"cannot create the output folder {str(parent)!r}: a file of that name exists"
        raise BuildError(msg)
    if not parent.exists():
        try:
            parent.mkdir(parents=True)
        except OSError as exc:
            msg = f"cannot create the output folder {str(parent)!r}: {exc.strerror}"
            raise BuildError(msg) from None
    if not os.access(parent, os.W_OK | os.X_OK):
        msg = f"the output folder {str(parent)!r} is not writable"
        raise BuildError(msg)


def _peak_memory_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def build(
    grid: Grid = DEFAULT_GRID,
    out: str | Path | None = None,
    *,
    jobs: int = 2,
    backend: str = "loky",
    scheduler: str | None = None,
    resume: bool = False,
    force: bool = False,
    progress: bool = True,
    block_cells: int = BLOCK_CELLS,
) -> BuildSummary:
    """Solve every cell of ``grid`` and write the table to ``out``.

    Parameters
    ----------
    grid : Grid, optional
        The grid; the default table's if omitted.
    out : path, optional
        Output HDF5 file; :func:`.location.default_output` if omitted (where lookups
        find it).
    jobs : int, optional
        Parallel workers (joblib ``n_jobs``).
    backend : {"loky", "dask", "threading", "sequential"}, optional
        joblib backend; ``dask`` runs on the Dask cluster at ``scheduler``, or on a
        local cluster of ``jobs`` workers when no scheduler is given.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:8786``), for ``backend="dask"``.
    resume : bool, optional
        Continue an interrupted build from its checkpoints, and write the finished table
        over whatever is at ``out`` (even a table of another grid or other numbers: the
        usual case is a ``force`` rebuild that was interrupted).
    force : bool, optional
        Discard any checkpoint and rebuild, replacing an existing table.
    progress : bool, optional
        Show a progress bar with an estimate of the time left.
    block_cells : int, optional
        Cells per parallel task (and per checkpoint).

    Returns
    -------
    BuildSummary

    Raises
    ------
    BuildError
        Unwritable output, an existing table of another grid without ``resume`` or
        ``force``, bad options; raised before any work.
    """
    out = Path(out) if out is not None else default_output()
    _check_options(backend, jobs, scheduler, resume, force, block_cells)
    _check_output(out)
    t0 = time.perf_counter()
    compare = out.exists() and not force
    checkpoints = None
    if compare or any(out.parent.glob(f".build-{glob.escape(out.name)}-*")):
        checkpoints = _Checkpoints(out, grid, block_cells, fingerprint(), force)
    if compare:
        current = _existing_table(out, grid, checkpoints.fingerprint(), resume)
        if current is not None:
            return current
    n_blocks = -(-grid.size // block_cells)
    n_line_blocks = -(-grid.n_lines // BLOCK_LINES)
    with _joblib_config(backend, scheduler, jobs) as config:
        if backend in ("loky", "dask") and scheduler is None and jobs > 1:
            # local worker processes, sharing numba's cache with this one: the kernels
            # compiled once, side by side among them (on a fresh install), then only
            # loaded by every process, this one included (.warmup)
            warm_kernels(config, progress=progress)
        if checkpoints is None:  # nothing to compare with: computed while the workers solve
            checkpoints = _Checkpoints.in_background(out, grid, block_cells, force, fingerprint)
        folder = checkpoints.folder()
        thresholds = burst_thresholds(grid)
        done: dict[str, dict[int, dict[str, np.ndarray]]] = {"cells": {}, "lines": {}}
        if folder is not None:
            done = {
                "cells": _load_blocks(folder, "cells", n_blocks),
                "lines": _load_blocks(folder, "lines", n_line_blocks),
            }
        todo = [("cells", b) for b in range(n_blocks) if b not in done["cells"]]
        todo += [("lines", b) for b in range(n_line_blocks) if b not in done["lines"]]
        resumed = len(done["cells"]) + len(done["lines"])
        solved_now, checked = _solve_blocks(
            grid, todo, done, checkpoints, thresholds, block_cells, config, progress=progress
        )
    ds = assemble(grid, done["cells"], done["lines"], thresholds, checked=checked)
    ds.attrs["fingerprint"] = checkpoints.fingerprint()
    write_table(ds, out)
    checkpoints.remove()
    return _summary(ds, out, grid, solved_now, resumed, time.perf_counter() - t0)


def _check_options(
    backend: str, jobs: Any, scheduler: str | None, resume: bool, force: bool, block_cells: Any
) -> None:
    if backend not in BACKENDS:
        msg = f"invalid backend {backend!r}; choose one of {', '.join(map(repr, BACKENDS))}"
        raise BuildError(msg)
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        msg = f"--jobs must be an integer >= 1, got {jobs!r}"
        raise BuildError(msg)
    if scheduler is not None and backend != "dask":
        msg = "--scheduler is only used with --backend dask"
        raise BuildError(msg)
    if resume and force:
        msg = "--resume and --force contradict each other; give one"
        raise BuildError(msg)
    if isinstance(block_cells, bool) or not isinstance(block_cells, int) or block_cells < 1:
        msg = f"--block-cells must be an integer >= 1, got {block_cells!r}"
        raise BuildError(msg)


def _existing_table(
    out: Path, grid: Grid, table_fingerprint: str, resume: bool
) -> BuildSummary | None:
    """The summary of an up-to-date table at ``out``; None to build; BuildError to stop."""
    attrs = read_attrs(out)
    same = (
        attrs is not None
        and attrs.get("grid_digest") == grid.digest
        and attrs.get("fingerprint") == table_fingerprint
    )
    if resume:
        return None
    if same:
        return BuildSummary(out, grid.n_built, 0, 0.0, {}, out.stat().st_size, up_to_date=True)
    what = (
        "not a readable table"
        if attrs is None
        else (
            "a table of another grid or of other numbers "
            f"(grid {attrs.get('grid_digest', '?')[:12]}, "
            f"fingerprint {attrs.get('fingerprint', 'none')}; this code's "
            f"{table_fingerprint})"
        )
    )
    msg = (
        f"{str(out)!r} exists and is {what}; nothing was overwritten. "
        "Use --force to replace it, --resume to continue a build into it, "
        "or --out for another path"
    )
    raise BuildError(msg)


@contextlib.contextmanager
def _joblib_config(backend: str, scheduler: str | None, jobs: int) -> Iterator[dict[str, Any]]:
    """joblib's configuration for ``backend``; a Dask client (and local cluster) meanwhile."""
    if backend != "dask":
        yield {"backend": backend, "n_jobs": jobs}
        return
    from distributed import Client, LocalCluster

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(
            n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=None
        )
    client = Client(cluster if cluster is not None else scheduler)
    try:
        yield {"backend": "dask"}
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _cells_of(kind: str, arrays: dict[str, np.ndarray]) -> int:
    return len(arrays["status"]) if kind == "cells" else len(arrays["status_landed"])


def _solve_blocks(
    grid: Grid,
    todo: list[tuple[str, int]],
    done: dict[str, dict[int, dict[str, np.ndarray]]],
    checkpoints: _Checkpoints,
    thresholds: np.ndarray,
    block_cells: int,
    config: dict[str, Any],
    *,
    progress: bool,
) -> tuple[int, dict[str, np.ndarray] | None]:
    """Solve the blocks ``todo`` in parallel, checkpointing each, and check the cells.

    The line blocks go first: once they are all solved the cell check
    (:class:`.check.CellCheck`) is planned here, its chunks go out ahead of the grid
    blocks still waiting, and the cells are graded here while the workers finish the
    grid, so that neither the check nor its grading waits for the whole grid; the same
    for the re-check's chunks, planned once the midpoints are in. (With the dask
    backend every task of a pass goes out at its start, so the check's rounds run in
    passes of their own after the grid.)

    Returns
    -------
    tuple
        The cells solved now, and the cell check's results
        (:meth:`.check.CellCheck.results`).
    """
    from joblib import Parallel, delayed, parallel_config
    from tqdm.auto import tqdm

    n_lines = -(-grid.n_lines // BLOCK_LINES)
    todo = sorted(todo, key=lambda t: t[0] != "lines")  # lines first, then cells in order
    ready: collections.deque[int] = collections.deque()  # check chunks to send
    state: dict[str, Any] = {"check": None, "checked": None}

    def start_check() -> None:
        check = CellCheck(lookup_side(grid, done["lines"], thresholds))
        state["check"] = check
        if check.complete:  # nothing to solve: no cell with a check point in the table
            state["checked"] = check.results()
        ready.extend(check.pending())
        bar.total = base_total + check.size
        bar.refresh()

    def tasks(blocks: list[tuple[str, int]]) -> Iterator[Any]:
        for kind, b in blocks:
            while ready:  # the check's chunks, as soon as they can go
                yield state["check"].task(ready.popleft())
            yield delayed(_run_task)(grid, kind, b, block_cells, thresholds)
        while ready:
            yield state["check"].task(ready.popleft())

    solved_now = 0
    base_total = grid.n_built
    bar = tqdm(
        total=base_total,
        initial=sum(_cells_of(kind, a) for kind in done for a in done[kind].values()),
        unit="cell",
        unit_scale=True,
        desc="solving",
        disable=not progress,
        smoothing=0.05,
    )
    with bar, parallel_config(**config):
        # passes: the blocks (and the check's chunks as soon as they are planned), then
        # the chunks that were planned too late to go out with them (the re-check's,
        # planned once the midpoints are in; or all of them, when every line block was
        # resumed from a checkpoint), until none is left
        blocks = todo
        while True:
            if state["check"] is None and len(done["lines"]) == n_lines:
                start_check()
            runner = Parallel(
                return_as="generator_unordered",
                batch_size=1,
                pre_dispatch="all" if config["backend"] == "dask" else "2*n_jobs",
            )
            for result in runner(tasks(blocks)):
                checkpoints.folder()  # the blocks that waited, once the fingerprint is in
                if len(result) == 2:  # a chunk of the cell check
                    check = state["check"]
                    bar.update(check.record(*result))
                    ready.extend(check.pending())  # the re-check, after the midpoints
                    bar.total = base_total + check.size
                    if check.complete:
                        state["checked"] = check.results()
                    continue
                kind, block, arrays = result
                checkpoints.save(kind, block, arrays)
                done[kind][block] = arrays
                bar.update(_cells_of(kind, arrays))
                solved_now += _cells_of(kind, arrays)
                if kind == "lines" and len(done["lines"]) == n_lines:
                    start_check()
            blocks = []
            if not ready:
                break
    return solved_now, state["checked"]


def _summary(
    ds: Any, out: Path, grid: Grid, solved_now: int, resumed: int, wall_time: float
) -> BuildSummary:
    from .interpolation import is_rechecked, is_rough

    status = ds["status"].values
    grade, plain = ds["lookup_grade"].values, ds["interpolation_grade"].values
    return BuildSummary(
        out,
        grid.n_built,
        solved_now,
        wall_time,
        {s.name: int(np.count_nonzero(status == s)) for s in Status},
        out.stat().st_size,
        resumed_blocks=resumed,
        peak_memory_mb=_peak_memory_mb(),
        checked_cells=int(np.count_nonzero(grade != GRADE_UNCHECKED)),
        rechecked_cells=int(np.count_nonzero(is_rechecked(plain))),
        rough_cells=int(np.count_nonzero(is_rough(grade))),
    )
