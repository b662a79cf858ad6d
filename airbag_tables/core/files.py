"""Writing a file whole or not at all."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def replaced_atomically(path: Path) -> Iterator[str]:
    """A temporary file beside ``path``, renamed over it once the block completes.

    The file gets the permissions of a new file under the umask (``mkstemp`` makes it
    private, 0600; a table or an export is a data file), is synced to disk and then
    renamed in one step, so that a reader sees the old file or the new one, never a
    part. If the block raises, the temporary file is removed and ``path`` is left as
    it was.

    Parameters
    ----------
    path : Path
        The file to write.

    Yields
    ------
    str
        The temporary file's path, to write to.
    """
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".partial")
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield tmp
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
