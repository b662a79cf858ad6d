"""The lookup's packed arrays: made from a table's stored variables, and kept on disk.

:func:`pack` turns what :func:`.schema.open_lookup_arrays` reads into the arrays the
compiled interpolation takes (:class:`.lookup.Tables`): float32 rows of the smooth
quantities (:func:`.coords.to_smooth`), a usable-cell mask beside each, the bounce
lines' per-line view, the cell check's grades and surplus. Packing the default table
takes about half the time of ``open_tables`` in a fresh process (its zlib chunks
inflated, then converted), and the packed arrays (78 MB) are the bulk of its memory.

So :func:`cached_pack` writes the packed arrays of a table file once to the per-user
cache (:func:`.location.pack_cache_dir`), and later opens map that file into memory
(``numpy.memmap``, copy on write) instead of reading the table: the open then costs
milliseconds, and a process holds only the pages its lookups touch. The first open
writes each array to the file as :func:`pack_items` packs it and then maps the file
too, so it holds one packed array at a time (37 MB, not 78); with the cache off the
file is an unnamed temporary one, gone when the arrays are freed.

A cache file is named by a digest of its key (:func:`table_key`): the table's resolved
path, size, modification and change times and inode, and a digest of this package's
source files and numpy's version. So a rebuilt, replaced or edited table, or another
version of the code, finds no file and is read and packed afresh; a file is never
overwritten while another process may map it, only added beside the others, and the
least recently used beyond :data:`MAX_FILES` are removed once unused for
:data:`GRACE_SECONDS`. The key is taken before the table is read and again after it is
packed, and the arrays are cached only when both agree and the table was last modified
more than :data:`RACY_SECONDS` before (so that a later change in place gets another
modification time even on a file system with coarse times). A cache that cannot be
written (a read-only home) or read (truncated, foreign) is passed over: the table is
read and packed as without it, with the same numbers bit for bit. Not seen: a table
rewritten in place with its size and modification time set back by hand
(``rsync --inplace --times``); ``AIRBAG_TABLES_CACHE=off`` reads every table afresh.

Cache file layout (native byte order): the 8 bytes :data:`MAGIC`, the header's byte
offset and length (little-endian uint64 each), zeros up to :data:`ALIGN`, where the
data start; each array's bytes at its offset from there (a multiple of :data:`ALIGN`);
then zeros up to the next multiple of :data:`ALIGN` and the header, up to the end of
the file (UTF-8 JSON: the key, the table's
attributes, per array its name, dtype, shape and offset, and the data's length). The
header comes last because the arrays are written before all of them are known.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import math
import os
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import AbstractContextManager
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO

import numpy as np

from ..solver.status import Status
from .coords import LOOKUP_VARS, landed_values, lines_log_bounce, to_smooth
from .location import pack_cache_dir
from .per_line import mixed_blocks, xi_stencils
from .schema import GRADE_UNCHECKED, lookup_shapes
from .surplus import surplus_shape

if TYPE_CHECKING:
    from .grid import Grid

#: The arrays and attributes of a table, as :func:`pack` and the file give them.
Packed = tuple[dict[str, np.ndarray], dict[str, Any]]

#: First bytes of a cache file (the layout's version in its last byte).
MAGIC: bytes = b"ABPACK\x00\x03"
#: Bytes before the data: the magic, the header's offset and its length.
_PREFIX: int = len(MAGIC) + 16
#: Alignment of each array in a cache file [bytes] (a cache line; numpy needs 16).
ALIGN: int = 64
#: Where a packed file's arrays start [bytes].
_DATA_START: int = ALIGN
#: Cache files kept in the folder, the most recently used (78 MB each for the default
#: grid); the others are removed when unused for :data:`GRACE_SECONDS`.
MAX_FILES: int = 4
#: Time a cache file unused, or a partial one, is left alone by the pruning [s] (a
#: process of another machine may map it, on a shared home).
GRACE_SECONDS: float = 3600.0
#: A table modified less than this long ago is not cached yet [s].
RACY_SECONDS: float = 2.0
#: Shape of the packed surplus of a table being built (none yet: a first axis of 0).
_NO_SURPLUS: tuple[int, ...] = (0, 1, 1, 1, 1, len(LOOKUP_VARS))
#: The packed arrays, by name, in the order a cache file holds them.
NAMES: tuple[str, ...] = (
    "bt", "bt_ok", "qb", "qb_ok", "lines_lqb", "mixed", "xi_index", "xi_weights",
    "land", "land_ok", "grade", "plain_grade", "surplus",
)  # fmt: skip


def _stage(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(values[..., q], usable cells) as the compiled pipeline takes them: float32 (as
    stored) halves the memory traffic of random lookups, and an unusable cell is NaN in
    every quantity."""
    ok = np.isfinite(values).all(axis=-1)
    values = np.ascontiguousarray(values, dtype=np.float32)
    values[~ok] = np.nan
    return values, np.ascontiguousarray(ok)


def _k_eta_chunks(n_lead: int, n_k: int, n_eta: int) -> Iterator[tuple]:
    """Index keys of a stored array's (k, eta) chunks, ``n_lead`` whole axes before them
    (the landed side's and the surplus's chunks in the file)."""
    for k_i, eta_i in np.ndindex(n_k, n_eta):
        yield (*(slice(None),) * n_lead, k_i, eta_i)


def pack(arrays: Mapping[str, Any], grid: Grid) -> dict[str, np.ndarray]:
    """The lookup's arrays from a table's stored variables.

    Parameters
    ----------
    arrays : mapping
        The variables of :data:`.schema.LOOKUP_LAYOUT` as stored (arrays, or the chunked
        variables of :func:`.schema.open_lookup_arrays`, read one (k, eta) chunk at a
        time); ``lookup_grade``, ``interpolation_grade`` and ``lookup_surplus`` may be
        missing (a table being built: every cell unchecked, and not corrected).
    grid : Grid
        The table's grid.

    Returns
    -------
    dict of ndarray
        By the names of :data:`NAMES`, each C-contiguous and writable.
    """
    return dict(pack_items(arrays, grid))


def pack_items(arrays: Mapping[str, Any], grid: Grid) -> Iterator[tuple[str, np.ndarray]]:
    """:func:`pack`'s arrays one at a time, in the order of :data:`NAMES`.

    The generator keeps no packed array once it has yielded it, so a caller that writes
    each to a file (:func:`cached_pack`) holds at most one of the large ones in memory:
    the landed side's 37 MB of the default table, not all 78 MB.

    Parameters
    ----------
    arrays : mapping
        As :func:`pack`.
    grid : Grid
        The table's grid.

    Yields
    ------
    (str, ndarray)
        A name of :data:`NAMES` and its C-contiguous, writable array.
    """
    # stage 0: log of the burst threshold b* over (R, S_line, k), dummy first and last axes
    lbt = np.log(np.asarray(arrays["burst_threshold_psi"], dtype=np.float64))
    values, ok = _stage(lbt[None, ..., None, None])
    yield "bt", values
    yield "bt_ok", ok
    # stage 1: log Q of the bounce line over (R, S_line, k, eta), a dummy first axis
    lqb = np.log(np.asarray(arrays["Q_bounce"], dtype=np.float64))
    values, ok = _stage(lqb[None, ..., None])
    yield "qb", values
    yield "qb_ok", ok
    # each line's own bounce line and the xi nodes' stencils, for the per-line read of
    # mixed stencils
    q_min = grid.axis("Q").values[0]
    lines = np.ascontiguousarray(lines_log_bounce(arrays["Q_bounce"], q_min))
    yield "lines_lqb", lines
    yield "mixed", np.ascontiguousarray(mixed_blocks(lines, math.log(q_min)))
    for name, array in zip(
        ("xi_index", "xi_weights"), xi_stencils(np.asarray(grid.xi, dtype=np.float64)), strict=True
    ):
        yield name, np.ascontiguousarray(array)
    del values, ok, lines
    # stage 2: the landed side over (xi, R, S_line, k, eta); only one-stroke landings
    # count. Packed one (k, eta) at a time, the file's chunk (every xi, R, S_line): the
    # stored arrays, read from the open file chunk by chunk, and the float64
    # intermediates are never all in memory beside the packed table (the same numbers
    # as packing it whole)
    status = arrays["status_landed"]
    shape = tuple(status.shape)
    land = np.empty((*shape, len(LOOKUP_VARS)), dtype=np.float32)
    land_ok = np.empty(shape, dtype=bool)
    for key in _k_eta_chunks(len(shape) - 2, *shape[-2:]):
        landed = landed_values(arrays, key)
        landed[np.asarray(status[key]) != Status.LANDED] = np.nan
        land[key], land_ok[key] = _stage(to_smooth(landed))
    yield "land", land
    del land
    yield "land_ok", land_ok
    del land_ok
    # the checked error of every landed-side cell, and the interpolation's own (the
    # inversion's plane, read without the surplus)
    cells = lookup_shapes(grid)["lookup_grade"]
    for name, stored in (("grade", "lookup_grade"), ("plain_grade", "interpolation_grade")):
        grade = (
            np.ascontiguousarray(arrays[stored], dtype=np.uint8)
            if stored in arrays
            else np.full(cells, GRADE_UNCHECKED, dtype=np.uint8)
        )
        yield name, grade
    # the interpolation's error at the check points, added back inside each cell
    # (.surplus); read one (k, eta) check point at a time, the file's chunk; none for a
    # table being built (a first axis of length 0)
    if "lookup_surplus" in arrays:
        stored = arrays["lookup_surplus"]
        expected = surplus_shape(cells)
        if tuple(stored.shape) != expected:  # the compiled correction does not check
            msg = f"lookup_surplus has shape {tuple(stored.shape)}, expected {expected}"
            raise ValueError(msg)
        surplus = np.empty(expected, dtype=np.float32)
        for key in _k_eta_chunks(3, *expected[3:5]):
            surplus[key] = np.asarray(stored[key], dtype=np.float32)
    else:
        surplus = np.full(_NO_SURPLUS, np.nan, dtype=np.float32)
    yield "surplus", surplus


def _consistent(arrays: Mapping[str, np.ndarray], grid: Grid) -> bool:
    """True when mapped arrays have the dtypes and shapes :func:`pack` gives on ``grid``
    (so that the compiled lookup, which does not check, reads inside them)."""
    f4, f8, i8 = np.dtype(np.float32), np.dtype(np.float64), np.dtype(np.int64)
    b1, u1 = np.dtype(bool), np.dtype(np.uint8)
    want = {"bt": f4, "bt_ok": b1, "qb": f4, "qb_ok": b1, "lines_lqb": f8, "mixed": b1,
            "xi_index": i8, "xi_weights": f8, "land": f4, "land_ok": b1, "grade": u1,
            "plain_grade": u1, "surplus": f4}  # fmt: skip
    if any(arrays[name].dtype != dt for name, dt in want.items()):
        return False
    shapes = lookup_shapes(grid)
    cells = shapes["lookup_grade"]
    return (
        arrays["land_ok"].shape == shapes["status_landed"]
        and arrays["land"].shape == (*arrays["land_ok"].shape, len(LOOKUP_VARS))
        and arrays["lines_lqb"].shape == shapes["Q_bounce"]
        and arrays["grade"].shape == arrays["plain_grade"].shape == cells
        and arrays["surplus"].shape in (surplus_shape(cells), _NO_SURPLUS)
    )


@functools.lru_cache(maxsize=1)
def code_digest() -> str | None:
    """A digest of this package's source files and numpy's version.

    Returns
    -------
    str or None
        32 hex digits; None when the sources are not files (a package imported from a
        zip), and then nothing is cached.
    """
    h = hashlib.sha256(np.__version__.encode())
    package = Path(__file__).resolve().parents[1]
    sources = sorted(package.rglob("*.py"))
    if not sources:
        return None
    for path in sources:
        h.update(str(path.relative_to(package)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:32]


def table_key(table: Path) -> dict[str, Any] | None:
    """What a cache file of ``table`` is valid for (see the module's docstring).

    Parameters
    ----------
    table : Path
        The table file, resolved.

    Returns
    -------
    dict or None
        None when the table cannot be stat'ed or the code has no digest.
    """
    code = code_digest()
    try:
        st = table.stat()
    except OSError:
        return None
    if code is None:
        return None
    return {
        "table": str(table), "size": st.st_size, "mtime_ns": st.st_mtime_ns,
        "ctime_ns": st.st_ctime_ns, "inode": st.st_ino, "code": code,
        "byteorder": sys.byteorder,
    }  # fmt: skip


def cache_file(key: Mapping[str, Any], folder: Path) -> Path:
    """The cache file of ``key`` (:func:`table_key`) in ``folder``: its digest's name.

    Parameters
    ----------
    key : mapping
        A table's key.
    folder : Path
        The cache folder.

    Returns
    -------
    Path
    """
    text = json.dumps(dict(key), sort_keys=True).encode()
    return folder / f"{hashlib.sha256(text).hexdigest()[:32]}.pack"


def _aligned(offset: int) -> int:
    """``offset`` rounded up to a multiple of :data:`ALIGN` [bytes]."""
    return -(-offset // ALIGN) * ALIGN


def _header(f: BinaryIO) -> dict[str, Any] | None:
    """The header of the open cache file ``f``; None when it is not a whole cache file
    (its size is not the header's end)."""
    try:
        head = f.read(_PREFIX)
        if len(head) != _PREFIX or head[: len(MAGIC)] != MAGIC:
            return None
        at = int.from_bytes(head[len(MAGIC) : len(MAGIC) + 8], "little")
        length = int.from_bytes(head[len(MAGIC) + 8 :], "little")
        if at < _DATA_START or os.fstat(f.fileno()).st_size != at + length:
            return None
        f.seek(at)
        header = json.loads(f.read(length))
        return header if header["data_bytes"] <= at - _DATA_START else None
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _map(path: Path, key: Mapping[str, Any] | None) -> Packed | None:
    """The arrays and attributes mapped from the packed file ``path`` (copy on write),
    or None when it is not a whole, consistent one (or, given ``key``, not that key's)."""
    try:
        with open(path, "rb") as f:  # the header and the data from one open file
            return _map_open(f, key)
    except OSError:
        return None


def _map_open(f: BinaryIO, key: Mapping[str, Any] | None) -> Packed | None:
    """:func:`_map` of the open file ``f`` (read from its start; it may be closed after)."""
    from .grid import Grid

    try:
        f.seek(0)
        header = _header(f)
        if header is None or (key is not None and header["key"] != dict(key)):
            return None
        mapped = np.memmap(f, dtype=np.uint8, mode="c")
        arrays = {}
        for name, dtype, shape, offset in header["arrays"]:
            dt = np.dtype(dtype)
            at = _DATA_START + offset
            view = mapped[at : at + math.prod(shape) * dt.itemsize].view(dt).reshape(shape)
            arrays[name] = np.asarray(view)  # an ndarray on the mapping, as numba takes it
        attrs = header["attrs"]
        if tuple(arrays) != NAMES or not _consistent(arrays, Grid.from_json(attrs["grid_spec"])):
            return None
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return arrays, attrs


def _load(key: Mapping[str, Any], folder: Path) -> Packed | None:
    """The arrays and attributes mapped from ``key``'s cache file, or None when there is
    none or it is not a whole, consistent one; a hit marks the file used."""
    path = cache_file(key, folder)
    got = _map(path, key)
    if got is not None:
        with contextlib.suppress(OSError):
            os.utime(path)  # most recently used (the pruning keeps these)
    return got


def _write(f: BinaryIO, items: Iterator[tuple[str, np.ndarray]], text: str) -> None:
    """Write a packed file to the open, empty ``f``: each array of ``items`` as it comes
    (so that only one is in memory at a time), then the header, whose JSON (without its
    ``arrays`` and ``data_bytes``) is ``text``."""
    f.write(b"\0" * _DATA_START)
    entries, offset = [], 0
    for name, array in items:
        offset = _aligned(offset)
        f.seek(_DATA_START + offset)
        f.write(array.data)
        entries.append([name, array.dtype.str, list(array.shape), offset])
        offset += array.nbytes
        del array  # the next array is packed without this one
    at = _DATA_START + _aligned(offset)
    f.seek(at)
    whole = f'{text[:-1]}, "arrays": {json.dumps(entries)}, "data_bytes": {offset}}}'.encode()
    f.write(whole)
    f.seek(0)
    f.write(MAGIC + at.to_bytes(8, "little") + len(whole).to_bytes(8, "little"))
    f.flush()


def _partial(folder: Path | None) -> tuple[BinaryIO, Path | None] | None:
    """A new file to write a packed file to, open for reading and writing, with its
    path: a temporary file in ``folder`` (the cache's), to be renamed into place; else
    (None, or a folder that cannot be written) an unnamed temporary file in the
    system's temporary folder, which no other process sees and which goes when it is
    closed and unmapped (path None). None when neither can be made."""
    if folder is not None:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(dir=folder, suffix=".partial")
            return os.fdopen(fd, "w+b"), Path(name)
        except OSError:
            pass
    try:
        return tempfile.TemporaryFile(prefix="airbag_tables-", suffix=".partial"), None
    except OSError:
        return None


def _discard(partial: tuple[BinaryIO, Path | None]) -> None:
    """Close a :func:`_partial` file and remove its path, if it has one."""
    f, path = partial
    with contextlib.suppress(OSError):
        f.close()
    if path is not None:
        _remove(path)


def _remove(path: Path) -> None:
    """Remove ``path`` if it can be (a file still mapped cannot be on some systems)."""
    with contextlib.suppress(OSError):
        path.unlink(missing_ok=True)


def _prune(folder: Path, keep: Path) -> None:
    """Remove partial files and cache files beyond the :data:`MAX_FILES` most recently
    used (``keep`` is one of them) that have not been used for :data:`GRACE_SECONDS`."""
    now = time.time()
    files = []
    for path in [*folder.glob("*.pack"), *folder.glob("*.partial")]:
        with contextlib.suppress(OSError):
            files.append((path.stat().st_mtime, path))
    packs = sorted((f for f in files if f[1].suffix == ".pack" and f[1] != keep), reverse=True)
    old = packs[MAX_FILES - 1 :] + [f for f in files if f[1].suffix == ".partial"]
    for mtime, path in old:
        if now - mtime > GRACE_SECONDS:
            with contextlib.suppress(OSError):
                path.unlink()


#: What :func:`cached_pack` reads a table with: a context manager giving the arrays one
#: at a time (:func:`pack_items`) and the table's global attributes, the file open.
Reader = Callable[[], AbstractContextManager[tuple[Iterator[tuple[str, np.ndarray]], dict]]]


def cached_pack(table: Path, read: Reader, folder: Path | None = None) -> Packed:
    """A table's packed arrays and attributes: mapped from the cache, or read and cached.

    On a miss the arrays are written to a new file as they are packed, one at a time,
    and then mapped from it, so a first open holds at most one packed array in memory,
    not all of them. The file is a temporary one in the cache folder, renamed into
    place when the table did not change while it was read and was last modified more
    than :data:`RACY_SECONDS` before, else removed once mapped; with the cache off (or
    a cache folder that cannot be written) it is an unnamed temporary file. Where no
    file can be made, or the disk fills while it is written, the arrays are packed in
    memory (the table read again). An interrupt or an error leaves no file behind but a
    complete cache file.

    Parameters
    ----------
    table : Path
        The table file.
    read : callable
        Opens, checks and reads the table (its errors propagate): ``with read() as
        (items, attrs)`` gives :func:`pack_items` of the open file and its attributes.
    folder : Path, optional
        The cache folder; :func:`.location.pack_cache_dir` when omitted (None there:
        the cache is off).

    Returns
    -------
    (dict of ndarray, dict)
        :func:`pack`'s arrays and the table's global attributes, the same bit for bit
        whichever way they came.
    """
    folder = pack_cache_dir() if folder is None else folder
    resolved = table.resolve()
    key = table_key(resolved) if folder is not None else None
    if key is not None:
        got = _load(key, folder)
        if got is not None:
            return got
    partial = None
    try:
        with read() as (items, attrs):
            try:
                text = json.dumps({"key": dict(key or {}), "attrs": dict(attrs)})
            except (TypeError, ValueError):  # attributes JSON cannot hold: in memory
                return dict(items), attrs
            partial = _partial(folder if key is not None else None)
            if partial is None:
                return dict(items), attrs
            try:
                _write(partial[0], items, text)
            except OSError:  # a full disk: read again below, packing in memory
                _discard(partial)
                partial = None
        got = None if partial is None else _place(*partial, resolved, key, folder)
    except BaseException:  # an interrupt too: no partial file is left
        if partial is not None:
            _discard(partial)
        raise
    if got is None:  # not written, or (unexpected) not mapped back: packed in memory
        with read() as (items, attrs):
            return dict(items), attrs
    return got


def _place(f: BinaryIO, tmp: Path | None, table: Path, key: Mapping[str, Any] | None,
           folder: Path | None) -> Packed | None:  # fmt: skip
    """Map the packed file just written to ``f``, then close ``f``: first, when it has
    a path ``tmp`` in the cache folder, flushed to the disk and renamed into place if
    the table did not change while it was read and was not modified just now
    (:data:`RACY_SECONDS`), else its path removed. None if it does not map back."""
    final = None
    if tmp is not None:
        if (
            key is not None
            and folder is not None
            and table_key(table) == key
            and time.time() - key["mtime_ns"] * 1e-9 > RACY_SECONDS
        ):
            try:
                os.fsync(f.fileno())  # on the disk before the rename
                os.replace(tmp, cache_file(key, folder))
                final = cache_file(key, folder)
            except OSError:
                pass
        if final is None:
            _remove(tmp)
    got = _map_open(f, key if final is not None else None)
    f.close()
    if got is not None and final is not None and folder is not None:
        _prune(folder, final)
    return got
