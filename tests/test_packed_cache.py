"""The packed-array cache: a second open maps the same numbers, and any change to the
table, the cache file or the code is packed afresh."""

from __future__ import annotations

import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest

from airbag_tables import TableError, open_tables
from airbag_tables.table import packed
from airbag_tables.table.location import CACHE_ENV_VAR, packaged_table


@pytest.fixture
def folder(tmp_path, monkeypatch) -> Path:
    path = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV_VAR, str(path))
    return path


@pytest.fixture
def copy(tmp_path) -> Path:
    path = tmp_path / "t.h5"
    shutil.copy(packaged_table(), path)
    return path


def _mapped(tables) -> bool:
    return isinstance(tables._land[0].base, np.memmap)


def _arrays(tables) -> list[np.ndarray]:
    return [
        *tables._bt[:2], *tables._qb[:2], *tables._lines, *tables._land[:2],
        tables._grade, tables._plain_grade, tables._surplus,
    ]  # fmt: skip


def _points(tables, n: int, seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(*tables.range(a), n) for a in ("Q", "R", "S", "k", "burst_psi")]


def test_a_second_open_maps_the_same_arrays_and_lookups(copy, folder, monkeypatch) -> None:
    first = open_tables(copy)
    assert not _mapped(first)
    assert len(list(folder.glob("*.pack"))) == 1
    second = open_tables(copy)
    assert _mapped(second)
    assert second.attrs == first.attrs
    monkeypatch.setenv(CACHE_ENV_VAR, "off")
    plain = open_tables(copy)
    assert not _mapped(plain)
    for a, b in zip(_arrays(second), _arrays(plain), strict=True):
        assert a.dtype == b.dtype
        assert a.flags.c_contiguous
        assert a.flags.writeable
        assert np.array_equal(a, b, equal_nan=True)
    pts = _points(plain, 5000, seed=3)
    for refine in (False, True):
        got, want = second.lookup(*pts, refine=refine), plain.lookup(*pts, refine=refine)
        for name in ("N", "sigma", "T1", "residual_energy", "source"):
            assert np.array_equal(getattr(got, name), getattr(want, name), equal_nan=True)
        assert np.isfinite(got.N).mean() > 0.2


def test_a_changed_table_is_read_again(copy, folder) -> None:
    # one landed node's N rewritten in place (same size and inode): the next open packs
    # the new number, log(N + 1) as float32
    open_tables(copy)
    tables = open_tables(copy)
    assert _mapped(tables)
    land, ok = tables._land[:2]
    node = tuple(int(i) for i in np.argwhere(ok)[len(np.argwhere(ok)) // 2])
    with h5py.File(copy, "r+") as f:
        f["N_landed"][node] = 7.5
    again = open_tables(copy)
    assert not _mapped(again)
    assert again._land[0][node][0] == np.float32(np.log(8.5))
    assert land[node][0] != again._land[0][node][0]
    # and a chunk damaged after the table was cached is the usual TableError
    with h5py.File(copy, "r") as f:
        info = f["T1_landed"].id.get_chunk_info(17)
    with copy.open("r+b") as fh:
        fh.seek(info.byte_offset + 8)
        fh.write(b"\xff" * 64)
    with pytest.raises(TableError, match="is damaged"):
        open_tables(copy)


@pytest.mark.parametrize("damage", ["truncated", "foreign", "empty"])
def test_a_bad_cache_file_is_ignored_and_replaced(copy, folder, damage) -> None:
    want = open_tables(copy).lookup(*_points(open_tables(copy), 500, seed=5))
    (file,) = folder.glob("*.pack")
    data = file.read_bytes()
    file.write_bytes(
        {"truncated": data[: len(data) // 2], "foreign": b"x" * 4096, "empty": b""}[damage]
    )
    tables = open_tables(copy)
    assert not _mapped(tables)
    got = tables.lookup(*_points(tables, 500, seed=5))
    assert np.array_equal(got.N, want.N, equal_nan=True)
    assert _mapped(open_tables(copy))  # written again


def test_another_version_of_the_code_packs_afresh(copy, folder, monkeypatch) -> None:
    open_tables(copy)
    assert _mapped(open_tables(copy))
    packed.code_digest.cache_clear()
    monkeypatch.setattr(packed, "code_digest", lambda: "another version")
    assert not _mapped(open_tables(copy))
    assert _mapped(open_tables(copy))


def test_the_cache_off_or_unwritable(copy, tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(CACHE_ENV_VAR, "off")
    open_tables(copy)
    assert not _mapped(open_tables(copy))
    assert not list(tmp_path.rglob("*.pack"))
    blocker = tmp_path / "a file"
    blocker.write_text("")
    monkeypatch.setenv(CACHE_ENV_VAR, str(blocker / "cache"))  # cannot be made
    tables = open_tables(copy)
    assert not _mapped(tables)
    assert np.isfinite(tables.lookup(1.2, 0.2, 12.0).N)
    assert not list(tmp_path.rglob("*.partial"))


def test_the_folder_keeps_the_newest_files_of_existing_tables(tmp_path, folder, monkeypatch):
    monkeypatch.setattr(packed, "MAX_FILES", 2)
    tables = []
    for i in range(3):
        path = tmp_path / f"t{i}.h5"
        shutil.copy(packaged_table(), path)
        open_tables(path)
        tables.append(path)
    kept = {packed.cache_file(p.resolve(), folder) for p in tables[1:]}
    assert set(folder.glob("*.pack")) == kept
    tables[2].unlink()  # a table that is gone loses its file at the next write
    shutil.copy(packaged_table(), tables[0])
    open_tables(tables[0])
    assert set(folder.glob("*.pack")) == {
        packed.cache_file(p.resolve(), folder) for p in tables[:2]
    }
