"""Where the chart database is found, and where a build writes it by default.

The default table is searched in this order (the first that applies wins):

1. an explicit path (``open_tables(path)``, ``airbag ... --table FILE``);
2. the environment variable :data:`ENV_VAR` (``AIRBAG_TABLES_FILE``): a path that must
   exist when the variable is set;
3. the default build output, if a build has written it: ``data/airbag_tables.h5`` of
   the source tree when the package runs from a checkout (an editable install), else
   the per-user data folder (``~/.local/share/airbag_tables/airbag_tables.h5`` on
   Linux; platformdirs' ``user_data_dir`` elsewhere);
4. the copy packaged with the installed package (``airbag_tables/data/`` of a wheel).

``python -m build_tables`` without ``--out`` writes the default build output, so a
lookup finds what the last build wrote, and never writes into an installed package.

The lookup's packed arrays of each table opened are kept in the per-user cache folder
(:func:`pack_cache_dir`, :mod:`.packed`), which :data:`CACHE_ENV_VAR` moves or turns off.
"""

from __future__ import annotations

import os
from pathlib import Path

#: File name of the default table.
TABLE_NAME: str = "airbag_tables.h5"
#: Environment variable naming a table file to use by default.
ENV_VAR: str = "AIRBAG_TABLES_FILE"
#: Environment variable naming the folder of the packed-array cache, or ``off``.
CACHE_ENV_VAR: str = "AIRBAG_TABLES_CACHE"

_PACKAGE = Path(__file__).resolve().parents[1]  # airbag_tables/


def source_tree() -> Path | None:
    """The source checkout the package runs from (an editable install), or None."""
    root = _PACKAGE.parent
    if (root / "pyproject.toml").is_file() and (root / "build_tables.py").is_file():
        return root
    return None


def packaged_table() -> Path:
    """The table shipped with the package: ``data/`` of the checkout, or of the wheel."""
    root = source_tree()
    return (root / "data" if root is not None else _PACKAGE / "data") / TABLE_NAME


def user_table() -> Path:
    """The per-user table path (``platformdirs.user_data_path("airbag_tables")``)."""
    from platformdirs import user_data_path

    return user_data_path("airbag_tables", appauthor=False) / TABLE_NAME


def default_output() -> Path:
    """Where ``python -m build_tables`` writes without ``--out``: where lookups look.

    The path in :data:`ENV_VAR` when it is set; else ``data/airbag_tables.h5`` of the
    source tree when the package runs from a checkout, else :func:`user_table`: never
    inside an installed package.
    """
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env).expanduser()
    root = source_tree()
    return root / "data" / TABLE_NAME if root is not None else user_table()


def search_order() -> list[tuple[str, Path]]:
    """The default table's candidates, in the order they are tried (steps 2 to 4).

    Returns
    -------
    list of (str, Path)
        ``(where, path)``: the environment variable's alone when it is set; else the
        default build output and the packaged copy (one path in a checkout).
    """
    if os.environ.get(ENV_VAR):
        return [(f"${ENV_VAR}", default_output())]
    order = [("default build output", default_output())]
    packaged = packaged_table()
    if packaged != order[-1][1]:
        order.append(("packaged copy", packaged))
    return order


def default_table() -> tuple[str, Path]:
    """The default table: the first existing candidate of :func:`search_order`.

    The environment variable, when set, is taken as it is (a missing file there is an
    error of the caller, not a reason to fall back to another table).

    Returns
    -------
    (str, Path)
        Where it was found, and its path; the last candidate when none exists.
    """
    order = search_order()
    for where, path in order:
        if path.is_file():
            return where, path
    return order[-1]


def pack_cache_dir() -> Path | None:
    """The folder of the lookup's packed-array cache (:mod:`.packed`), or None when off.

    The folder in :data:`CACHE_ENV_VAR` when it is set and not blank (``off`` turns the
    cache off; a relative path is taken from the working directory of the call), else
    ``packed/`` of the per-user cache folder (``~/.cache/airbag_tables/packed`` on
    Linux; platformdirs' ``user_cache_dir`` elsewhere).
    """
    env = os.environ.get(CACHE_ENV_VAR, "").strip()
    if env:
        return None if env.lower() == "off" else Path(env).expanduser().resolve()
    from platformdirs import user_cache_path

    return (user_cache_path("airbag_tables", appauthor=False) / "packed").resolve()
