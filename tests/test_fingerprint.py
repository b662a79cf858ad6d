"""A table is valid exactly while its numbers are: the fingerprint of the code's numbers."""

from __future__ import annotations

import functools
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import airbag_tables.table.compute as compute_module
import airbag_tables.table.packed as packing_module
from airbag_tables import open_tables, solve_many
from airbag_tables.table.fingerprint import (
    SIGNIFICANT_DIGITS,
    digest,
    fingerprint,
    is_current,
    probe_values,
    settings,
)


@pytest.fixture(scope="module")
def probe():
    return probe_values()


def test_shipped_table_is_current() -> None:
    # the guard: a change of the numbers (equations, tolerances, events, interpolation,
    # cell check) without rebuilding the shipped table fails here. Rebuild with
    # `python -m build_tables --force` and commit the table only then.
    tables = open_tables()
    assert tables.fingerprint == fingerprint(), (
        "the shipped table was built by code that computes other numbers; "
        "rebuild it: python -m build_tables --force"
    )
    assert is_current(tables)


def test_probe_covers_every_regime(probe) -> None:
    # the probe crosses the model's branches, so a change to any of them shows
    statuses = set(np.unique(probe["status"]).tolist())
    assert {0, 1, 2, 5} <= statuses  # landed, after bounce, not landed, sealed rebound
    assert np.any(probe["bounces"] > 0)
    assert np.any(np.isnan(probe["Q_bounce"]))
    assert np.any(np.isfinite(probe["Q_bounce"]))
    # lookups of every kind: cubic, 2-point and beyond the bounce line (no cell
    # checked), rough (table only) and solved (refined)
    assert {0, 1, 5} <= set(np.unique(probe["interpolated_source"]).tolist())
    assert {2, 5} <= set(np.unique(probe["table_only_source"]).tolist())
    assert 3 in set(np.unique(probe["lookup_source"]).tolist())
    # graded cells that are neither unchecked nor failed (159 of 288: every probe cell
    # lies on the k = 0 face and half on the no-patch face, each checked there too,
    # and the probe's coarse bounce line misplaces some of those points)
    g = probe["lookup_grade"]
    assert np.count_nonzero(g < 250) >= 150


def test_digest_follows_numbers_not_noise() -> None:
    rng = np.random.default_rng(7)
    values = {"a": rng.uniform(0.5, 2.0, 50), "b": np.array([1, 2, 3], dtype=np.int8)}
    values["a"][3] = np.nan
    base = digest(values, {"x": 1})
    assert base == digest({k: v.copy() for k, v in values.items()}, {"x": 1})
    moved = {**values, "a": values["a"].copy()}
    moved["a"][0] *= 1.0 + 10.0 ** -(SIGNIFICANT_DIGITS - 2)  # a real change
    assert digest(moved, {"x": 1}) != base
    noise = {**values, "a": values["a"].copy()}
    noise["a"][0] = np.nextafter(noise["a"][0], 3.0)  # one ulp: last-bit noise
    assert digest(noise, {"x": 1}) == digest(values, {"x": 1}) or (
        # the rare value that sits on a rounding boundary
        f"{values['a'][0]:.{SIGNIFICANT_DIGITS}g}" != f"{noise['a'][0]:.{SIGNIFICANT_DIGITS}g}"
    )
    assert digest(values, {"x": 2}) != base
    assert digest({**values, "b": np.array([1, 2, 4], dtype=np.int8)}, {"x": 1}) != base


def test_a_changed_tolerance_changes_the_fingerprint(monkeypatch, probe) -> None:
    # the probe's solves at a tighter tolerance move its numbers (not only the settings)
    monkeypatch.setattr(compute_module, "solve_many", functools.partial(solve_many, rtol=1e-9))
    assert digest(probe_values(), settings()) != digest(probe, settings())


def test_a_changed_interpolation_changes_the_fingerprint(monkeypatch, probe) -> None:
    # sigma interpolated as it is instead of as sigma^2 (and the square root taken
    # on the way back as before): the lookups and the cell grades move
    original = packing_module.to_smooth

    def linear_sigma(v):
        out = original(v)
        out[..., 1] = v[..., 1]
        return out

    monkeypatch.setattr(packing_module, "to_smooth", linear_sigma)
    changed = probe_values()
    assert digest(changed, settings()) != digest(probe, settings())
    # the table itself (solves) is unchanged: only what the lookup computes moved
    for name in ("N", "sigma", "T1", "status", "Q_bounce", "N_landed"):
        np.testing.assert_array_equal(changed[name], probe[name])
    assert not np.array_equal(changed["lookup_grade"], probe["lookup_grade"])


def _fingerprint_of_copy(tmp_path: Path, edit) -> str:
    """The fingerprint computed by an edited copy of the package, in a fresh process."""
    src = Path(packing_module.__file__).resolve().parents[1]
    root = tmp_path / "copy"
    shutil.copytree(src, root / "airbag_tables", ignore=shutil.ignore_patterns("__pycache__"))
    edit(root / "airbag_tables")
    code = "from airbag_tables.table.fingerprint import fingerprint; print(fingerprint())"
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
        env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)},
        timeout=900,
    )
    return out.stdout.strip().splitlines()[-1]


def _comment_everything(pkg: Path) -> None:
    for path in pkg.rglob("*.py"):
        text = path.read_text()
        # a comment at the end, a docstring sentence changed, blank lines added
        text = text.replace('"""', '"""Reworded. ', 1) + "\n# an appended comment\n"
        path.write_text(text.replace("\n\n\ndef ", "\n\n\n# moved code\n\n\ndef "))


def _change_discharge_law(pkg: Path) -> None:
    model = pkg / "core" / "model.py"
    text = model.read_text()
    law = "return 0.9 - 0.3 / pressure_ratio"
    assert law in text
    model.write_text(text.replace(law, "return 0.9 - 0.29 / pressure_ratio"))


@pytest.mark.slow
def test_comments_keep_and_equations_change_the_fingerprint(tmp_path) -> None:
    # each copy compiles the solver afresh (about a minute)
    here = fingerprint()
    assert _fingerprint_of_copy(tmp_path / "a", _comment_everything) == here
    assert _fingerprint_of_copy(tmp_path / "b", _change_discharge_law) != here
