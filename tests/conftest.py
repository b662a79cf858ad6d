"""Shared test fixtures."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

HERE = Path(__file__).parent
DATA = HERE / "data"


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
