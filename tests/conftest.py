"""Shared test fixtures."""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).parent
DATA = HERE / "data"

#: The suite's longest files, longest first (``python -m pytest --durations=0``: 30-55
#: s of tests each, the next under 21 s). They are collected first, so that the
#: per-file scheduling of the two workers (``--dist loadfile``) hands them out first
#: and the short files even the workers out at the end.
LONG_FILES: tuple[str, ...] = (
    "test_build.py",
    "test_solver_accuracy.py",
    "test_cli_design.py",
    "test_cli.py",
    "test_tables.py",
    "test_solver_options.py",
    "test_inversion.py",
)


#: The suite's own cache folder, when it made one.
_CACHE_KEY = pytest.StashKey[str]()


def pytest_configure(config: pytest.Config) -> None:
    """The packed-array cache of the tables the suite opens in a folder of its own (not
    the user's), shared by the workers (they inherit the variable), removed at the end."""
    from airbag_tables.table.location import CACHE_ENV_VAR

    if CACHE_ENV_VAR not in os.environ:
        folder = tempfile.mkdtemp(prefix="airbag-tables-cache-")
        os.environ[CACHE_ENV_VAR] = folder
        config.stash[_CACHE_KEY] = folder


def pytest_unconfigure(config: pytest.Config) -> None:
    folder = config.stash.get(_CACHE_KEY, None)
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Run :data:`LONG_FILES` first (a stable sort: each file's own order is kept)."""
    rank = {name: i for i, name in enumerate(LONG_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))


def fresh_python(code: str) -> str:
    """The standard output of ``code`` run by a fresh interpreter at the checkout's root,
    so that it imports this checkout's package (not an install) and pays every import."""
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True,
        cwd=HERE.parent,
    ).stdout  # fmt: skip


def burst_cap_psi(threshold_psi: float, b_max: float, bend: float) -> float:
    """The burst pressure at the lookup's ``eta = 1`` [psi], written out here from its
    definition: the burst threshold ``b*`` up to ``b_max``, then ``b_max (1 + bend u /
    sqrt(1 + u^2))`` with ``u = (b*/b_max - 1) / bend``."""
    if b_max <= 0:
        return 0.0
    if threshold_psi <= b_max:
        return threshold_psi
    u = (threshold_psi / b_max - 1.0) / bend
    return b_max * (1.0 + bend / ((1.0 / u) ** 2 + 1.0) ** 0.5)  # u / sqrt(1 + u^2)


def read_table1() -> list[dict[str, float]]:
    """Browning (1963) Table 1, theoretical results for the RAE drop tests.

    Copied verbatim into tests/data from the project's shared validation set.
    """
    with open(DATA / "rae_table1.csv", newline="") as fh:
        rows = csv.DictReader(line for line in fh if not line.startswith("#"))
        return [{k: float(v) if v else float("nan") for k, v in r.items()} for r in rows]


@pytest.fixture(scope="session")
def table1() -> list[dict[str, float]]:
    return read_table1()


def check_rough_point_is_solved(tables) -> None:
    """At the midpoint of a rough cell inside the table, the table-only lookup says
    ``ROUGH`` and the default lookup returns exactly the direct solve."""
    from airbag_tables import Source, solve
    from airbag_tables.table.check import cell_midpoints
    from airbag_tables.table.grid import AXES
    from airbag_tables.table.interpolation import ROUGH_GRADE

    cells, points, _ = cell_midpoints(tables)
    grade = tables.dataset["lookup_grade"].values[tuple(cells.T)]
    lo, hi = tables.range("Q")
    with np.errstate(invalid="ignore"):
        ok = (grade > ROUGH_GRADE) & (grade < 250) & (points["Q"] >= lo) & (points["Q"] <= hi)
    assert ok.any()
    bag = [float(points[a][np.flatnonzero(ok)[0]]) for a in AXES]
    assert tables.lookup(*bag, refine=False).source == Source.ROUGH
    res = tables.lookup(*bag)
    sol = solve(*bag[:3], k=bag[3], burst_psi=bag[4])
    assert res.source == Source.SOLVED
    assert float(res.N) == sol.N
    assert float(res.sigma) == sol.sigma
