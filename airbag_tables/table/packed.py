"""The lookup's packed arrays: made from a table's stored variables, and kept on disk.

:func:`pack` turns what :func:`.schema.open_lookup_arrays` reads into the arrays the
compiled interpolation takes (:class:`.lookup.Tables`): float32 rows of the smooth
quantities (:func:`.coords.to_smooth`), a usable-cell mask beside each, the bounce
lines' per-line view, the cell check's grades and surplus. Packing the default table
takes about half the time of ``open_tables`` in a fresh process (its zlib chunks
inflated, then converted), and the packed arrays (64 MB) are the bulk of its memory.

So the packed arrays of a table file are written once to the per-user cache
(:func:`.location.pack_cache_dir`), one file per table path, and later opens map that
file into memory (``numpy.memmap``, copy on write) instead of reading the table: the
open then costs milliseconds, and a lookup's memory holds only the pages its stencils
touch. The cache file is named by the table's path, and holds a key: the table file's
size, modification and change times and inode, and a digest of this package's source
files, so that a rebuilt or replaced table (or another version of the code) is packed
afresh, and its file is then replaced. A cache that cannot be written (a read-only
home) or read (truncated, foreign) is skipped: the table is read and packed as before,
with the same numbers bit for bit.

Cache file layout (native byte order): the 8 bytes :data:`MAGIC`, a little-endian
uint64 header length, the header (UTF-8 JSON: the key, the table's attributes and,
per array, its name, dtype, shape and byte offset), then each array's bytes at its
offset (a multiple of :data:`ALIGN`), up to the end of the file.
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
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..solver.status import Status
from .coords import LOOKUP_VARS, landed_values, lines_log_bounce, to_smooth
from .per_line import mixed_blocks, xi_stencils
from .schema import GRADE_UNCHECKED
from .surplus import surplus_shape

#: First bytes of a cache file (the layout's version in its last byte).
MAGIC: bytes = b"ABPACK\x00\x01"
#: Alignment of each array in a cache file [bytes] (a cache line; numpy needs 16).
ALIGN: int = 64
#: Cache files kept in the folder: a write removes those of missing or changed tables,
#: then the oldest beyond this many (64 MB each for the default grid).
MAX_FILES: int = 4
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


def pack(arrays: Mapping[str, Any], grid: Any) -> dict[str, np.ndarray]:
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
    out: dict[str, np.ndarray] = {}
    # stage 0: log of the burst threshold b* over (R, S_line, k), dummy first and last axes
    lbt = np.log(np.asarray(arrays["burst_threshold_psi"], dtype=np.float64))
    out["bt"], out["bt_ok"] = _stage(lbt[None, ..., None, None])
    # stage 1: log Q of the bounce line over (R, S_line, k, eta), a dummy first axis
    lqb = np.log(np.asarray(arrays["Q_bounce"], dtype=np.float64))
    out["qb"], out["qb_ok"] = _stage(lqb[None, ..., None])
    # each line's own bounce line and the xi nodes' stencils, for the per-line read of
    # mixed stencils
    q_min = grid.axis("Q").values[0]
    out["lines_lqb"] = lines_log_bounce(arrays["Q_bounce"], q_min)
    out["mixed"] = mixed_blocks(out["lines_lqb"], math.log(q_min))
    out["xi_index"], out["xi_weights"] = xi_stencils(np.asarray(grid.xi, dtype=np.float64))
    # stage 2: the landed side over (xi, R, S_line, k, eta); only one-stroke landings
    # count. Packed one (k, eta) at a time, the file's chunk (every xi, R, S_line): the
    # stored arrays, read from the open file chunk by chunk, and the float64
    # intermediates are never all in memory beside the packed table (the same numbers
    # as packing it whole)
    status = arrays["status_landed"]
    shape = tuple(status.shape)
    land = np.empty((*shape, len(LOOKUP_VARS)), dtype=np.float32)
    ok = np.empty(shape, dtype=bool)
    for key in _k_eta_chunks(len(shape) - 2, *shape[-2:]):
        landed = landed_values(arrays, key)
        landed[np.asarray(status[key]) != Status.LANDED] = np.nan
        land[key], ok[key] = _stage(to_smooth(landed))
    out["land"], out["land_ok"] = land, ok
    # the checked error of every landed-side cell, and the interpolation's own (the
    # inversion's plane, read without the surplus)
    cells = tuple(max(n - 1, 1) for n in shape)
    for name, stored in (("grade", "lookup_grade"), ("plain_grade", "interpolation_grade")):
        out[name] = (
            np.ascontiguousarray(arrays[stored], dtype=np.uint8)
            if stored in arrays
            else np.full(cells, GRADE_UNCHECKED, dtype=np.uint8)
        )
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
        surplus = np.full((0, 1, 1, 1, 1, len(LOOKUP_VARS)), np.nan, dtype=np.float32)
    out["surplus"] = surplus
    return {name: np.ascontiguousarray(out[name]) for name in NAMES}


@functools.lru_cache(maxsize=1)
def code_digest() -> str | None:
    """A digest of this package's source files and numpy's version: the packed arrays
    of another version of the code are not reused. None (no cache) when the sources are
    not files (a package imported from a zip)."""
    h = hashlib.sha256(np.__version__.encode())
    package = Path(__file__).resolve().parents[1]
    sources = sorted(package.rglob("*.py"))
    if not sources:
        return None
    for path in sources:
        h.update(str(path.relative_to(package)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:32]


def _key(table: Path) -> dict[str, Any]:
    st = table.stat()
    return {
        "table": str(table),
        "size": st.st_size,
        "mtime_ns": st.st_mtime_ns,
        "ctime_ns": st.st_ctime_ns,
        "inode": st.st_ino,
        "code": code_digest(),
        "byteorder": sys.byteorder,
    }


def cache_file(table: Path, folder: Path) -> Path:
    """The cache file of the table at ``table`` (its resolved path's digest)."""
    return folder / f"{hashlib.sha256(str(table).encode()).hexdigest()[:24]}.pack"


def _data_start(header_length: int) -> int:
    """Offset of the first array in a cache file with a header of that length [bytes]."""
    return -(-(16 + header_length) // ALIGN) * ALIGN


def _header(f: Any) -> tuple[dict[str, Any], int] | None:
    """The header of the open cache file ``f`` and the file's size, or None when it is
    not one."""
    try:
        head = f.read(16)
        if len(head) != 16 or head[:8] != MAGIC:
            return None
        length = int.from_bytes(head[8:], "little")
        header = json.loads(f.read(length))
        header["data_start"] = _data_start(length)
        return header, os.fstat(f.fileno()).st_size
    except (OSError, ValueError):
        return None


def _prune(folder: Path, keep: Path) -> None:
    """Remove the cache files of tables that are gone or changed, then the oldest beyond
    :data:`MAX_FILES` (``keep`` aside); a file another process has mapped stays mapped."""
    files = []
    for path in folder.glob("*.pack"):
        if path == keep:
            continue
        try:
            with open(path, "rb") as f:
                got = _header(f)
            stale = got is None or got[0]["key"] != _key(Path(got[0]["key"]["table"]))
        except (OSError, KeyError, TypeError):  # the table is gone
            stale = True
        with contextlib.suppress(OSError):
            if stale:
                path.unlink()
            else:
                files.append((path.stat().st_mtime_ns, path))
    for _, path in sorted(files, reverse=True)[MAX_FILES - 1 :]:
        with contextlib.suppress(OSError):
            path.unlink()


def load_cached(
    table: Path, folder: Path | None
) -> tuple[dict[str, np.ndarray], dict[str, Any]] | None:
    """The packed arrays and attributes of ``table`` mapped from its cache file, or None.

    None when the cache is off (``folder`` None), has no file for this table, or holds
    one of another key (the table or the code changed), or one that is unreadable.

    Parameters
    ----------
    table : Path
        The table file (resolved).
    folder : Path or None
        The cache folder.

    Returns
    -------
    (dict of ndarray, dict) or None
        The arrays (copy-on-write views of the mapped file) and the table's attributes.
    """
    if folder is None or code_digest() is None:
        return None
    try:
        # the header and the data from one open file: a file renamed over it meanwhile
        # (another process's write) is not mixed in
        with open(cache_file(table, folder), "rb") as f:
            got = _header(f)
            if got is None:
                return None
            header, size = got
            start = header["data_start"]
            if header["key"] != _key(table) or size != start + header["data_bytes"]:
                return None
            mapped = np.memmap(f, dtype=np.uint8, mode="c")
        arrays = {}
        for name, dtype, shape, offset in header["arrays"]:
            dt = np.dtype(dtype)
            at = start + offset
            view = mapped[at : at + math.prod(shape) * dt.itemsize].view(dt).reshape(shape)
            arrays[name] = np.asarray(view)  # an ndarray on the mapping, as numba takes it
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if tuple(arrays) != NAMES:
        return None
    return arrays, header["attrs"]


def store_cached(
    table: Path, folder: Path | None, arrays: Mapping[str, np.ndarray], attrs: Mapping[str, Any]
) -> None:
    """Write the cache file of ``table`` (a temporary file renamed into place, so that a
    reader never maps a partial one); nothing when the cache is off or not writable.

    Parameters
    ----------
    table : Path
        The table file (resolved), read and checked.
    folder : Path or None
        The cache folder.
    arrays : mapping of ndarray
        :func:`pack`'s arrays.
    attrs : mapping
        The table's global attributes.
    """
    if folder is None or code_digest() is None:
        return
    entries, offset = [], 0
    for name in NAMES:
        offset = -(-offset // ALIGN) * ALIGN
        a = arrays[name]
        entries.append([name, a.dtype.str, list(a.shape), offset])
        offset += a.nbytes
    try:
        text = json.dumps(
            {"key": _key(table), "attrs": dict(attrs), "arrays": entries, "data_bytes": offset}
        ).encode()
    except (TypeError, ValueError, OSError):  # attributes JSON cannot hold
        return
    start = _data_start(len(text))
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".partial")
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(MAGIC + len(text).to_bytes(8, "little") + text)
            for name, _, _, at in entries:
                f.write(b"\0" * (start + at - f.tell()))
                f.write(np.ascontiguousarray(arrays[name]).data)
        os.replace(tmp, cache_file(table, folder))
    except OSError:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        return
    _prune(folder, cache_file(table, folder))
