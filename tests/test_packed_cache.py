"""The packed-array cache: a second open maps the same numbers, and any change to the
table, the cache file or the code is read and packed afresh."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from airbag_tables import TableError, open_tables
from airbag_tables.table import packed
from airbag_tables.table.grid import Grid
from airbag_tables.table.location import CACHE_ENV_VAR, packaged_table
from airbag_tables.table.schema import open_lookup_arrays


@pytest.fixture
def folder(tmp_path, monkeypatch) -> Path:
    path = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV_VAR, str(path))
    return path


def _aged_copy(path: Path) -> Path:
    """A copy of the shipped table, last modified a minute ago (older than the racy
    window, so that it is cached)."""
    shutil.copy(packaged_table(), path)
    _age(path)
    return path


def _age(path: Path, seconds: float = 60.0) -> None:
    t = time.time() - seconds
    os.utime(path, (t, t))


@pytest.fixture
def temporary(tmp_path, monkeypatch) -> Path:
    """The system's temporary folder for the test: an empty folder of its own."""
    path = tmp_path / "tmp"
    path.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(path))
    return path


@pytest.fixture
def copy(tmp_path) -> Path:
    return _aged_copy(tmp_path / "t.h5")


@pytest.fixture(autouse=True)
def reads(monkeypatch) -> list[Path]:
    """The tables read (not mapped from the cache) by ``open_tables`` in a test."""
    from airbag_tables.table import lookup

    seen: list[Path] = []
    real = lookup.open_lookup_arrays

    def counted(path):
        seen.append(Path(path))
        return real(path)

    monkeypatch.setattr(lookup, "open_lookup_arrays", counted)
    return seen


def _mapped(tables) -> bool:
    return isinstance(tables._land[0].base, np.memmap)


def _hit(path: Path, reads: list[Path]) -> bool:
    """Whether opening ``path`` now maps the cache's file without reading the table."""
    before = len(reads)
    tables = open_tables(path)
    return len(reads) == before and _mapped(tables)


def _arrays(tables) -> list[np.ndarray]:
    return [
        *tables._bt[:2], *tables._qb[:2], *tables._lines, *tables._land[:2],
        tables._grade, tables._plain_grade, tables._surplus,
    ]  # fmt: skip


def _points(tables, n: int, seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(*tables.range(a), n) for a in ("Q", "R", "S", "k", "burst_psi")]


def _signatures() -> int:
    """Compiled specialisations of the lookup's kernels so far."""
    from numba.core.registry import CPUDispatcher

    from airbag_tables.table import coords, interpolation, per_line, stencil, surplus

    return sum(
        len(f.signatures)
        for m in (coords, interpolation, per_line, stencil, surplus)
        for f in vars(m).values()
        if isinstance(f, CPUDispatcher)
    )


def test_a_second_open_maps_the_same_arrays_and_lookups(copy, folder, reads) -> None:
    first = open_tables(copy)
    assert reads == [copy]
    assert _mapped(first)  # packed into the cache's file as it was read, and mapped
    assert len(list(folder.glob("*.pack"))) == 1
    pts = _points(first, 5000, seed=3)
    want = {refine: first.lookup(*pts, refine=refine) for refine in (False, True)}
    compiled = _signatures()
    second = open_tables(copy)
    assert reads == [copy]
    assert _mapped(second)
    assert second.attrs == first.attrs
    for a, b in zip(_arrays(second), _arrays(first), strict=True):
        assert a.dtype == b.dtype
        assert a.flags.c_contiguous
        assert a.flags.writeable
        assert np.array_equal(a, b, equal_nan=True)
    for refine in (False, True):
        got = second.lookup(*pts, refine=refine)
        for name in ("N", "sigma", "T1", "residual_energy", "source"):
            assert np.array_equal(getattr(got, name), getattr(want[refine], name), equal_nan=True)
        assert np.isfinite(got.N).mean() > 0.2
    assert _signatures() == compiled  # the mapped arrays are the same types to numba
    # the mapping outlives its file (pruned, or replaced by another process's write)
    for file in folder.glob("*.pack"):
        file.unlink()
    assert np.array_equal(second.lookup(*pts).N, want[True].N, equal_nan=True)


def test_a_changed_table_is_read_again(copy, folder, reads) -> None:
    # one landed node's N rewritten in place (same size and inode): the next open packs
    # the new number, log(N + 1) as float32
    open_tables(copy)
    assert _hit(copy, reads)
    tables = open_tables(copy)
    land, ok = tables._land[:2]
    node = tuple(int(i) for i in np.argwhere(ok)[len(np.argwhere(ok)) // 2])
    with h5py.File(copy, "r+") as f:
        f["N_landed"][node] = 7.5
    again = open_tables(copy)
    assert reads == [copy, copy]
    assert not list(folder.glob("*.partial"))
    assert not _hit(copy, reads)  # and not cached: modified just now
    assert again._land[0][node][0] == np.float32(np.log(8.5))
    assert land[node][0] != again._land[0][node][0]
    _age(copy)
    open_tables(copy)
    assert open_tables(copy)._land[0][node][0] == np.float32(np.log(8.5))
    # a chunk damaged after the table was cached is the usual TableError
    with h5py.File(copy, "r") as f:
        info = f["T1_landed"].id.get_chunk_info(17)
    with copy.open("r+b") as fh:
        fh.seek(info.byte_offset + 8)
        fh.write(b"\xff" * 64)
    with pytest.raises(TableError, match="is damaged"):
        open_tables(copy)


def test_each_part_of_the_key_is_seen(copy, tmp_path, folder, reads) -> None:
    open_tables(copy)
    assert _hit(copy, reads)
    # the same bytes and times, another inode and change time: a build's rename
    other = tmp_path / "other.h5"
    shutil.copy2(copy, other)
    os.replace(other, copy)
    assert not _hit(copy, reads)
    _age(copy)
    open_tables(copy)
    assert _hit(copy, reads)
    # rewritten in place with its modification time set back: the change time moves
    st = copy.stat()
    copy.write_bytes(copy.read_bytes())
    os.utime(copy, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert copy.stat().st_mtime_ns == st.st_mtime_ns
    assert not _hit(copy, reads)


def test_a_table_replaced_while_it_is_read_is_not_cached(copy, tmp_path, folder, reads) -> None:
    # the build's atomic rename lands between the read and the write of the cache
    edited = _aged_copy(tmp_path / "edited.h5")
    with h5py.File(edited, "r+") as f:
        f.attrs["fingerprint"] = "0" * 16
    _age(edited)

    @contextlib.contextmanager
    def read():
        with open_lookup_arrays(copy) as (arrays, attrs):
            yield packed.pack_items(arrays, Grid.from_json(attrs["grid_spec"])), attrs
        os.replace(edited, copy)

    arrays, _ = packed.cached_pack(copy, read, folder)
    assert isinstance(arrays["land"].base, np.memmap)  # from a temporary file, removed
    assert not list(folder.glob("*"))
    assert open_tables(copy).fingerprint == "0" * 16
    assert _hit(copy, reads)


@pytest.mark.parametrize("damage", ["truncated", "foreign", "empty"])
def test_a_bad_cache_file_is_ignored_and_replaced(copy, folder, damage, reads) -> None:
    want = open_tables(copy).lookup(*_points(open_tables(copy), 500, seed=5))
    (file,) = folder.glob("*.pack")
    data = file.read_bytes()
    file.write_bytes(
        {"truncated": data[: len(data) // 2], "foreign": b"x" * 4096, "empty": b""}[damage]
    )
    tables = open_tables(copy)
    assert len(reads) == 2  # read again, not mapped from the damaged file
    got = tables.lookup(*_points(tables, 500, seed=5))
    assert np.array_equal(got.N, want.N, equal_nan=True)
    assert _hit(copy, reads)  # written again


def test_another_version_of_the_code_packs_afresh(copy, folder, monkeypatch, reads) -> None:
    open_tables(copy)
    assert _hit(copy, reads)
    monkeypatch.setattr(packed, "code_digest", lambda: "another version")
    assert not _hit(copy, reads)
    assert _hit(copy, reads)


def test_the_cache_off_or_unwritable(copy, tmp_path, monkeypatch, reads, temporary) -> None:
    # the arrays are packed into a temporary file, mapped and the file removed at once
    want = open_tables(copy).lookup(*_points(open_tables(copy), 500, seed=7)).N
    monkeypatch.setenv(CACHE_ENV_VAR, "off")
    tables = open_tables(copy)
    assert not _hit(copy, reads)
    assert _mapped(tables)
    assert not list(temporary.iterdir())
    blocker = tmp_path / "a file"
    blocker.write_text("")
    monkeypatch.setenv(CACHE_ENV_VAR, str(blocker / "cache"))  # cannot be made
    tables = open_tables(copy)
    assert _mapped(tables)
    assert not list(temporary.iterdir())
    # nowhere to write: packed in memory, the same numbers
    monkeypatch.setattr(tempfile, "tempdir", str(blocker / "tmp"))
    tables = open_tables(copy)
    assert not _mapped(tables)
    got = tables.lookup(*_points(tables, 500, seed=7)).N
    assert np.array_equal(got, want, equal_nan=True)
    assert np.isfinite(got).mean() > 0.2


@pytest.mark.parametrize("error", [OSError(28, "No space left on device"), KeyboardInterrupt])
def test_a_failed_write_leaves_no_file(copy, folder, monkeypatch, error) -> None:
    def fail(*args):
        raise error

    monkeypatch.setattr(packed.os, "replace", fail)
    if isinstance(error, OSError):
        assert np.isfinite(open_tables(copy).lookup(1.2, 0.2, 12.0).N)
    else:
        with pytest.raises(KeyboardInterrupt):
            open_tables(copy)
    assert folder.is_dir()
    assert not list(folder.iterdir())


def test_the_folder_keeps_the_most_recently_used(tmp_path, folder, monkeypatch) -> None:
    monkeypatch.setattr(packed, "MAX_FILES", 2)
    tables = [_aged_copy(tmp_path / f"t{i}.h5") for i in range(4)]
    files = []
    for path in tables[:3]:  # every file within the grace time: all kept
        open_tables(path)
        files.append(max(folder.glob("*.pack"), key=lambda f: f.stat().st_mtime_ns))
    assert set(folder.glob("*.pack")) == set(files)
    for i, file in enumerate(files):  # used 3, 2 and 1 hours ago
        _age(file, 3600.0 * (3 - i) + 60.0)
    open_tables(tables[0])  # a hit: now the most recently used
    partial = folder / "x.partial"  # left by a process killed while writing
    partial.write_bytes(b"")
    _age(partial, 7200.0)
    open_tables(tables[3])  # the write prunes all but itself and the most recent
    assert set(folder.glob("*")) == {files[0], *(set(folder.glob("*.pack")) - set(files))}
    assert len(list(folder.glob("*.pack"))) == 2


@pytest.mark.parametrize("cache", ["on", "off"])
def test_a_first_open_holds_one_packed_array_at_a_time(copy, folder, monkeypatch, cache) -> None:
    # numpy's allocations as tracemalloc counts them; a mapped file's pages are not
    import tracemalloc

    if cache == "off":
        monkeypatch.setenv(CACHE_ENV_VAR, "off")
    total = sum(a.nbytes for a in _arrays(open_tables(packaged_table())))
    tracemalloc.start()
    try:
        tables = open_tables(copy)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    largest = tables._land[0].nbytes
    assert _mapped(tables)
    # every array at once (the old way) is ``total``: 78 MB against 37 MB for the largest
    assert largest < peak < largest + 0.5 * (total - largest)


def _failing_write(monkeypatch, error, after: int = 9) -> None:
    """Make the packed file's write fail with ``error`` after ``after`` arrays."""
    real = packed._write

    def failing(f, items, text):
        def some():
            for i, item in enumerate(items):
                if i == after:
                    raise error
                yield item

        real(f, some(), text)

    monkeypatch.setattr(packed, "_write", failing)


@pytest.mark.parametrize("cache", ["on", "off"])
@pytest.mark.parametrize("error", [OSError(28, "No space left on device"), KeyboardInterrupt])
def test_a_write_that_fails_midway(
    copy, folder, monkeypatch, reads, temporary, cache, error
) -> None:
    if cache == "off":
        monkeypatch.setenv(CACHE_ENV_VAR, "off")
    with open_lookup_arrays(copy) as (arrays, attrs):
        want = packed.pack(arrays, Grid.from_json(attrs["grid_spec"]))
    _failing_write(monkeypatch, error)
    if isinstance(error, OSError):  # a full disk: read again and packed in memory
        tables = open_tables(copy)
        assert reads == [copy, copy]
        assert not _mapped(tables)
        for got, name in zip(_arrays(tables), packed.NAMES, strict=True):
            assert np.array_equal(got, want[name], equal_nan=True)
    else:
        with pytest.raises(KeyboardInterrupt):
            open_tables(copy)
    assert not list(temporary.iterdir())
    assert not folder.exists() or not list(folder.iterdir())


@pytest.mark.parametrize("cache", ["on", "off"])
def test_an_interrupt_after_the_write_leaves_no_file(
    copy, tmp_path, monkeypatch, temporary, cache
) -> None:
    # while the table is closed, after the last array is written
    folder = tmp_path / "cache" if cache == "on" else None

    @contextlib.contextmanager
    def read():
        with open_lookup_arrays(copy) as (arrays, attrs):
            yield packed.pack_items(arrays, Grid.from_json(attrs["grid_spec"])), attrs
        raise KeyboardInterrupt

    if folder is None:
        monkeypatch.setenv(CACHE_ENV_VAR, "off")
    with pytest.raises(KeyboardInterrupt):
        packed.cached_pack(copy, read, folder)  # None: the folder of the environment
    assert not list(temporary.iterdir())
    assert folder is None or not list(folder.iterdir())
