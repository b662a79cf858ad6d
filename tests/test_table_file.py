"""The table file: where the default one is found, and one clear error for a bad one."""

from __future__ import annotations

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import h5py
import numpy as np
import pytest

from airbag_tables import Status, TableError, open_tables
from airbag_tables.cli import main
from airbag_tables.table.coords import LOOKUP_VARS
from airbag_tables.table.location import ENV_VAR, default_output, default_table, packaged_table
from airbag_tables.table.schema import LOOKUP_LAYOUT, SCHEMA_VERSION

POINT = ["--Q", "1.2", "--R", "0.2", "--S", "12"]


@pytest.fixture
def copy(tmp_path) -> Path:
    path = tmp_path / "t.h5"
    shutil.copy(packaged_table(), path)
    return path


def _cli_error(capsys, path: Path) -> str:
    assert main(["lookup", *POINT, "--table", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err  # one line
    assert "Traceback" not in err
    return err


def test_missing_truncated_and_foreign_files(tmp_path, capsys) -> None:
    with pytest.raises(TableError, match="does not exist; rebuild it with"):
        open_tables(tmp_path / "none.h5")
    trunc = tmp_path / "trunc.h5"
    trunc.write_bytes(packaged_table().read_bytes()[:100_000])
    with pytest.raises(TableError, match="cannot be read"):
        open_tables(trunc)
    assert "cannot be read" in _cli_error(capsys, trunc)
    text = tmp_path / "notes.h5"
    text.write_text("my notes, not a table")
    with pytest.raises(TableError, match="cannot be read"):
        open_tables(text)
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f["x"] = np.arange(3)
    with pytest.raises(TableError, match="not an airbag_tables table"):
        open_tables(foreign)
    assert "not an airbag_tables table" in _cli_error(capsys, foreign)


@pytest.mark.parametrize("name", list(LOOKUP_LAYOUT))
def test_a_missing_variable_is_named(name, copy, capsys) -> None:
    with h5py.File(copy, "r+") as f:
        del f[name]
    with pytest.raises(TableError, match=rf"incomplete: {name} is missing; rebuild it with"):
        open_tables(copy)
    assert f"{name} is missing" in _cli_error(capsys, copy)


def test_a_variable_of_the_wrong_shape_is_named(copy) -> None:
    with h5py.File(copy, "r+") as f:
        del f["lookup_grade"]
        f["lookup_grade"] = np.zeros((3, 4), dtype=np.uint8)
    with pytest.raises(TableError, match=r"lookup_grade has shape \(3, 4\), expected"):
        open_tables(copy)


def test_newer_and_older_schema_versions_and_missing_attributes(copy, capsys) -> None:
    with h5py.File(copy, "r+") as f:
        f.attrs["schema_version"] = SCHEMA_VERSION + 1
    with pytest.raises(TableError, match="written by a newer airbag_tables"):
        open_tables(copy)
    assert f"schema version {SCHEMA_VERSION + 1}" in _cli_error(capsys, copy)
    with h5py.File(copy, "r+") as f:
        f.attrs["schema_version"] = 0
    with pytest.raises(TableError, match="schema version 0, this package reads"):
        open_tables(copy)
    with h5py.File(copy, "r+") as f:
        f.attrs["schema_version"] = SCHEMA_VERSION
        del f.attrs["solver"]
    with pytest.raises(TableError, match=r"lacks the attributes \['solver'\]"):
        open_tables(copy)


def test_the_environment_variable_names_the_default_table(copy, monkeypatch, capsys) -> None:
    monkeypatch.setenv(ENV_VAR, str(copy))
    assert default_table() == (f"${ENV_VAR}", copy)
    assert default_output() == copy  # a build without --out writes where lookups look
    assert open_tables().path == copy
    assert main(["info", "--json"]) == 0
    assert str(copy) in capsys.readouterr().out
    # set but missing: an error naming the variable, no silent fallback to another table
    monkeypatch.setenv(ENV_VAR, str(copy.parent / "none.h5"))
    with pytest.raises(TableError, match=rf"default table \(\${ENV_VAR}\)"):
        open_tables()
    assert main(["lookup", *POINT]) == 2
    assert ENV_VAR in capsys.readouterr().err


def test_only_the_lookup_variables_are_read(copy) -> None:
    tables = open_tables(copy)
    assert tables._dataset is None  # the grid cubes are read only on demand
    N = tables.dataset["N"]
    assert N.dims == ("Q", "R", "S", "k", "burst_psi")
    assert tables.dataset is tables.dataset


def test_the_landed_side_read_chunk_by_chunk_is_the_stored_one(copy) -> None:
    # open_tables packs the landed side one HDF5 chunk (k, eta) at a time from the open
    # file; here the same packing is derived from each variable read whole by xarray:
    # log(N + 1), sigma^2, log T1, E_res of the one-stroke landings, a cell unusable
    # (NaN in every quantity) where any is not finite
    import xarray as xr

    with xr.open_dataset(copy, engine="h5netcdf", phony_dims="sort") as ds:
        v = {name: ds[f"{name}_landed"].values.astype(np.float64) for name in LOOKUP_VARS}
        landed = ds["status_landed"].values == Status.LANDED
    with np.errstate(invalid="ignore", divide="ignore"):
        expected = np.stack(
            [np.log(v["N"] + 1.0), v["sigma"] ** 2, np.log(v["T1"]), v["residual_energy"]],
            axis=-1,
        )
    expected[~landed] = np.nan
    usable = np.isfinite(expected).all(axis=-1)
    expected[~usable] = np.nan
    tables = open_tables(copy)
    packed, ok = tables._land[:2]
    assert np.array_equal(ok, usable)
    assert np.array_equal(packed, expected.astype(np.float32), equal_nan=True)
    assert 0.3 * ok.size < np.count_nonzero(ok) < ok.size
    # the check points' surplus, read one k check point at a time, is the stored one
    with xr.open_dataset(copy, engine="h5netcdf") as ds:
        surplus = ds["lookup_surplus"].values
    assert surplus.dtype == np.float32
    assert np.array_equal(tables._surplus, surplus, equal_nan=True)
    assert 0.3 * surplus.size < np.count_nonzero(np.isfinite(surplus)) < surplus.size


def test_a_written_table_is_readable_by_others_as_the_umask_allows(tmp_path) -> None:
    # write_table goes through a private temporary file (mkstemp: 0600); the table it
    # renames into place has the permissions of any new file (0666 less the umask), and
    # the same numbers as the shipped one
    import os
    import stat

    import xarray as xr

    from airbag_tables.table.schema import write_table

    out = tmp_path / "w.h5"
    old = os.umask(0o022)
    try:
        with xr.open_dataset(packaged_table(), engine="h5netcdf") as ds:
            write_table(ds.load(), out)
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o644
    assert not list(tmp_path.glob("*.partial"))
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert np.array_equal(ds["lookup_surplus"].values, open_tables()._surplus, equal_nan=True)


def test_a_damaged_landed_chunk_is_named(copy, capsys) -> None:
    # the landed side is read chunk by chunk after the checks: a bad chunk there is the
    # same one-line TableError as a bad variable read whole
    with h5py.File(copy, "r") as f:
        info = f["T1_landed"].id.get_chunk_info(17)
    with copy.open("r+b") as fh:
        fh.seek(info.byte_offset + 8)
        fh.write(b"\xff" * 64)
    with pytest.raises(TableError, match=r"t\.h5' is damaged .*rebuild it with"):
        open_tables(copy)
    assert "is damaged" in _cli_error(capsys, copy)


@pytest.mark.slow
def test_a_wheel_installs_the_table_and_builds_outside_site_packages(tmp_path) -> None:
    # pip wheel, an install outside the source tree, a lookup from another folder; a
    # build without --out goes to the per-user data folder, and lookups then find it
    root = Path(__file__).resolve().parents[1]
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(wheels), str(root)],
        check=True,
        capture_output=True,
    )
    (wheel,) = wheels.glob("airbag_tables-*.whl")
    with zipfile.ZipFile(wheel) as z:
        assert "airbag_tables/data/airbag_tables.h5" in z.namelist()
    target = tmp_path / "site"
    install = ["install", "-q", "--no-deps", "--target", str(target), str(wheel)]
    subprocess.run(
        [sys.executable, "-m", "pip", *install],
        check=True,
        capture_output=True,
    )
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {
        "PYTHONPATH": str(target),
        "XDG_DATA_HOME": str(tmp_path / "xdg"),
        "HOME": str(tmp_path),
        "PATH": "/usr/bin:/bin",
    }

    def run(*args: str) -> str:
        out = subprocess.run(
            [sys.executable, *args], cwd=work, env=env, capture_output=True, text=True, timeout=900
        )
        assert out.returncode == 0, out.stderr
        return out.stdout

    where = run("-c", "import airbag_tables.table.location as l; print(l.default_table()[1])")
    assert where.strip() == str(target / "airbag_tables" / "data" / "airbag_tables.h5")
    looked_up = run("-m", "airbag_tables", "lookup", *POINT, "--json")
    assert '"N": 5.96' in looked_up
    run("-m", "build_tables", "--quick", "--no-progress", "--no-exports")
    user = tmp_path / "xdg" / "airbag_tables" / "airbag_tables.h5"
    assert user.is_file()
    assert not (target / "data").exists()
    info = run("-m", "airbag_tables", "info")
    assert str(user) in info
    assert "matches the installed code" in info
