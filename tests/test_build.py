"""The table build: file layout, equality with direct solves, resume, atomicity, Dask."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

import build_tables
from airbag_tables import Status, solve_many
from airbag_tables.table.build import BuildError, build
from airbag_tables.table.coords import CAP_BEND
from airbag_tables.table.fingerprint import fingerprint
from airbag_tables.table.grid import AXES, DEFAULT_GRID, QUICK_GRID, Grid
from airbag_tables.table.schema import FLOAT_VARS, INT_VARS, SCHEMA_VERSION

from .conftest import burst_cap_psi, check_rough_point_is_solved

SMALL = {
    "Q": {"start": 0.3, "stop": 3.0, "num": 5},
    "R": {"start": 0.05, "stop": 0.5, "num": 4},
    "S": {"values": [2.0, 10.0, 30.0]},
    "k": {"values": [0.0, 0.5]},
    "burst_psi": {"values": [0.0, 5.0]},
    "eta": {"values": [0.0, 0.5, 1.0]},
    # the lookup side on loading and fabric nodes of its own (as the default grid)
    "S_line": {"values": [2.0, 4.0, 10.0, 30.0]},
    "k_line": {"values": [0.0, 0.2, 0.5]},
}
SMALL_TOML = """
[Q]
start = 0.3
stop = 3.0
num = 5
[R]
start = 0.05
stop = 0.5
num = 4
[S]
values = [2.0, 10.0, 30.0]
[k]
values = [0.0, 0.5]
[burst_psi]
values = [0.0, 5.0]
[eta]
values = [0.0, 0.5, 1.0]
[S_line]
values = [2.0, 4.0, 10.0, 30.0]
[k_line]
values = [0.0, 0.2, 0.5]
"""


def _data(path: Path) -> dict[str, np.ndarray]:
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        # every stored variable: grid cubes, bounce line, landed side, cell grades
        assert "lookup_grade" in ds
        return {v: ds[v].values.copy() for v in ds.data_vars}


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def small_table(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("small") / "t.h5"
    build(Grid.from_spec(SMALL), out, jobs=2, progress=False, block_cells=37)
    return out


def test_file_is_self_describing_and_matches_direct_solves(small_table: Path) -> None:
    grid = Grid.from_spec(SMALL)
    with xr.open_dataset(small_table, engine="h5netcdf") as ds:
        assert ds.N.dims == AXES
        assert ds.N.shape == grid.shape
        for name in [*FLOAT_VARS, *INT_VARS, *AXES]:
            assert ds[name].attrs["units"], name
            assert ds[name].attrs["long_name"], name
        assert list(ds.status.attrs["flag_values"]) == [s.value for s in Status]
        assert ds.status.attrs["flag_meanings"].split() == [s.name.lower() for s in Status]
        for key in (
            "package_version",
            "git_commit",
            "solver",
            "grid_spec",
            "grid_digest",
            "created",
            "schema_version",
            "references",
            "fingerprint",
        ):
            assert key in ds.attrs, key
        assert ds.attrs["fingerprint"] == fingerprint()
        assert int(ds.attrs["schema_version"]) == SCHEMA_VERSION
        assert Grid.from_json(ds.attrs["grid_spec"]).digest == grid.digest
        pts = grid.cell_points(0, grid.size)
        ref = solve_many(*(pts[a] for a in AXES))
        for name in FLOAT_VARS:
            np.testing.assert_allclose(
                ds[name].values.ravel(), getattr(ref, name).astype(np.float32), rtol=0, atol=0
            )
        np.testing.assert_array_equal(ds.status.values.ravel(), ref.status)
        np.testing.assert_array_equal(ds.bounces.values.ravel(), ref.bounces)
        # the burst threshold: just below it the patch bursts, just above it never does
        bt = ds.burst_threshold_psi.values
        assert ds.burst_threshold_psi.dims == ("R", "S_line", "k_line")
        np.testing.assert_array_equal(ds.S_line.values, grid.line_s)
        np.testing.assert_array_equal(ds.k_line.values, grid.line_k)
        for i, j, m in [(0, 0, 0), (1, 1, 1), (3, 2, 0)]:
            R, S, k = grid.axis("R").values[i], grid.line_s[j], grid.line_k[m]
            below = solve_many(2.0, R, S, k, bt[i, j, m] * (1 - 1e-6))
            above = solve_many(2.0, R, S, k, bt[i, j, m] * (1 + 1e-6))
            if above.status != Status.LANDED:  # (not a load that lands on the sealed spring)
                assert above.status == Status.SEALED_REBOUND
                assert below.status != Status.SEALED_REBOUND
        # the bounce line: just above Q_bounce the load lands in one stroke, just below
        # it comes to rest first (an independent check of the build's bisection)
        qb = ds.Q_bounce.values
        assert ds.Q_bounce.dims == ("R", "S_line", "k_line", "eta")
        b_max = grid.axis("burst_psi").values[-1]

        def line(idx):
            i, j, m, e = idx
            burst = ds.eta.values[e] * burst_cap_psi(bt[i, j, m], b_max, CAP_BEND)
            return (
                grid.axis("R").values[i],
                grid.line_s[j],
                grid.line_k[m],
                burst,
            )

        lines = np.argwhere(np.isfinite(qb) & (qb > grid.axis("Q").values[0]))
        assert len(lines) >= 5
        for idx in lines[:: max(1, len(lines) // 8)]:
            R, S, k, b = line(idx)
            q = qb[tuple(idx)]
            above = solve_many(q * (1 + 1e-6), R, S, k, b)
            below = solve_many(q * (1 - 1e-6), R, S, k, b)
            assert above.status == Status.LANDED
            assert below.status != Status.LANDED
        # landed-side cells are solves at Q = Q_b (Q_max / Q_b)^xi
        xi = ds.xi.values
        for idx in lines[:3]:
            R, S, k, b = line(idx)
            q = qb[tuple(idx)]
            Q = q * (grid.axis("Q").values[-1] / q) ** xi
            sol = solve_many(Q, R, S, k, b)
            sel = (slice(None), *idx)
            np.testing.assert_array_equal(ds.N_landed.values[sel], sol.N.astype(np.float32))
            np.testing.assert_array_equal(ds.status_landed.values[sel], sol.status)
        for name in ("N_landed", "sigma_landed", "T1_landed", "residual_energy_landed", "xi"):
            assert ds[name].attrs["units"]
    with h5py.File(small_table, "r") as f:  # plain h5py reads it too
        assert f["N"].shape == grid.shape
        assert f["N"].compression == "gzip"


def test_build_is_deterministic(small_table: Path, tmp_path: Path) -> None:
    out = tmp_path / "again.h5"
    build(Grid.from_spec(SMALL), out, jobs=1, backend="sequential", progress=False, block_cells=100)
    a, b = _data(small_table), _data(out)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_fingerprint_computed_beside_the_workers_names_table_and_checkpoints(
    tmp_path: Path, monkeypatch
) -> None:
    # a build with nothing to compare with computes the fingerprint in a thread while
    # the blocks are solved: here the fingerprint waits until a block is solved (it
    # would wait in vain, and fail, if it were computed first), the blocks finished
    # meanwhile are saved only once it is known, in the folder it names, the table
    # records it and the folder is removed at the end
    import threading

    import airbag_tables.table.build as build_module

    solved = threading.Event()
    waited: list[bool] = []
    known_at: list[float] = []
    saves: list[tuple[str, float]] = []
    run_task, save_block = build_module._run_task, build_module._save_block

    def counting_task(*args):
        result = run_task(*args)
        solved.set()
        return result

    def slow_fingerprint():
        waited.append(solved.wait(timeout=60))
        known_at.append(time.perf_counter())
        return fingerprint()

    def recording_save(folder, kind, block, arrays):
        saves.append((folder.name, time.perf_counter()))
        save_block(folder, kind, block, arrays)

    monkeypatch.setattr(build_module, "_run_task", counting_task)
    monkeypatch.setattr(build_module, "fingerprint", slow_fingerprint)
    monkeypatch.setattr(build_module, "_save_block", recording_save)
    out = tmp_path / "fresh.h5"
    grid = Grid.from_spec(SMALL)
    build(grid, out, jobs=1, backend="sequential", progress=False, block_cells=100)
    assert waited == [True]  # a block was solved before the fingerprint was known
    key = build_module._build_key(grid, 100, fingerprint())
    assert saves
    assert {name for name, _ in saves} == {f".build-fresh.h5-{key}"}
    assert min(t for _, t in saves) >= known_at[0]
    assert xr.open_dataset(out).attrs["fingerprint"] == fingerprint()
    assert not list(tmp_path.glob(".build-*"))


def test_existing_table_of_same_grid_is_up_to_date(small_table: Path) -> None:
    before = _sha(small_table)
    summary = build(Grid.from_spec(SMALL), small_table, progress=False, block_cells=37)
    assert summary.up_to_date
    assert _sha(small_table) == before
    # the cells it reports are the table's, as a build reports them: grid and lookup cells
    with xr.open_dataset(small_table, engine="h5netcdf") as ds:
        assert summary.cells == ds.N.size + ds.N_landed.size


def _cli(*args: str, cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "build_tables", *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )


def test_killed_build_resumes_to_the_same_table_and_never_damages_the_old(tmp_path: Path) -> None:
    grid_file = tmp_path / "g.toml"
    grid_file.write_text(SMALL_TOML.replace("num = 5", "num = 40"))  # 960 * 8 cells
    out = tmp_path / "t.h5"
    # an existing table (of another grid) at the output path
    build(Grid.from_spec(SMALL), out, progress=False)
    old = _sha(out)
    args = (
        "--grid",
        str(grid_file),
        "--out",
        str(out),
        "--jobs",
        "1",
        "--block-cells",
        "60",
        "--resume",
        "--no-progress",
    )
    proc = _cli(*args, cwd=tmp_path)
    deadline = time.time() + 120
    blocks = []
    while time.time() < deadline and proc.poll() is None:
        blocks = list(tmp_path.glob(".build-t.h5-*/cells_*.npz"))
        if len(blocks) >= 5:
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the build finished before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert _sha(out) == old, "a killed build changed the existing table"
    assert not list(tmp_path.glob(".t.h5.*.partial")), "a killed build left a partial file"
    done_before = len(list(tmp_path.glob(".build-t.h5-*/cells_*.npz")))
    assert done_before >= 5
    proc = _cli(*args, cwd=tmp_path)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr.decode()
    assert "blocks resumed" in stdout.decode()
    assert not list(tmp_path.glob(".build-t.h5-*")), "checkpoints are removed when done"
    fresh = tmp_path / "fresh.h5"
    build(Grid.from_toml(grid_file), fresh, jobs=2, progress=False, block_cells=500)
    a, b = _data(out), _data(fresh)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_dask_local_cluster_equals_loky(small_table: Path, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    out = tmp_path / "dask.h5"
    build(Grid.from_spec(SMALL), out, jobs=2, backend="dask", progress=False, block_cells=37)
    a, b = _data(small_table), _data(out)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


@pytest.mark.parametrize(
    ("toml", "fragment"),
    [
        ("[Q]\nvalues = []\n", "the axis is empty"),
        ("[R]\nvalues = [0.2, 0.1]\n", "strictly increasing"),
        ("[S]\nvalues = [2.0, 2.0]\n", "strictly increasing"),
        ("[R]\nvalues = [0.0, 0.1]\n", "must be > 0"),
        ("[k]\nvalues = [-0.1, 0.1]\n", "must be >= 0"),
        ("[Z]\nvalues = [1.0]\n", "unknown grid axes"),
        ("[Q]\nstart = 0.1\nstop = 1\n", "missing ['num']"),
        ("[Q]\nvalues = [0.0, 1.0]\nscale = 'log'\n", "log-scale axis needs values > 0"),
        ("[Q\n", "not valid TOML"),
        ("[eta]\nvalues = [0.0, 0.5]\n", "grid axis 'eta': values must increase strictly"),
        ("[S_line]\nvalues = [1.5, 3.0, 30.0]\n", "S axis's first value 1.5 to its last 40"),
        ("[S_line]\nvalues = [1.5, 3.0, 3.0, 40.0]\n", "grid axis 'S_line': values must increase"),
        ("[S_line]\nrefine_below = 'low'\n", "`refine_below` must be a finite number"),
        ("[S_line]\nnum = 30\n", "grid axis 'S_line': expected a table with `values`"),
        ("S_line = 4.5\n", "grid axis 'S_line': expected a table with `values`"),
        ("[k_line]\nvalues = [0.0, 0.3]\n", "k axis's first value 0.0 to its last 0.5"),
        ("[k_line]\nvalues = [0.0, 0.3, 0.2, 0.5]\n", "grid axis 'k_line': values must increase"),
        ("[k_line]\nnum = 2.5\n", "grid axis 'k_line': `num` must be an integer >= 1"),
        ("[k_line]\nrefine_below = 0.1\n", "grid axis 'k_line': expected a table with `values`"),
    ],
)
def test_bad_grid_spec_is_a_clear_error(toml, fragment, tmp_path, capsys) -> None:
    g = tmp_path / "bad.toml"
    g.write_text(toml)
    code = build_tables.main(["--grid", str(g), "--out", str(tmp_path / "x.h5"), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert fragment in err
    assert "Traceback" not in err
    assert not (tmp_path / "x.h5").exists()


def test_lookup_side_loading_nodes_refine_the_s_axis_below_the_given_loading() -> None:
    # the S axis's nodes, and the midpoint (in log S) of every interval ending at or
    # below refine_below; the grid cubes keep the S axis
    spec = {"S": {"start": 1.5, "stop": 40.0, "num": 13}, "S_line": {"refine_below": 4.5}}
    grid = Grid.from_spec(spec)
    s = np.geomspace(1.5, 40.0, 13)
    assert grid.axis("S").array == pytest.approx(s, rel=1e-12)
    n_refined = int(np.sum(s[1:] <= 4.5))
    assert n_refined == 4
    mids = np.sqrt(s[:n_refined] * s[1 : n_refined + 1])
    assert grid.line_s == pytest.approx(np.sort(np.concatenate([s, mids])), rel=1e-12)
    assert grid.line_shape == (29, len(s) + n_refined, 6, 11)
    assert grid.shape[2] == len(s)
    # the nodes survive the file's JSON, and a grid without refinement has the S axis
    again = Grid.from_json(grid.to_json())
    assert again.line_s.tolist() == grid.line_s.tolist()
    assert again.digest == grid.digest
    plain = Grid.from_spec({**spec, "S_line": {"refine_below": 1.0}})
    assert plain.line_s.tolist() == plain.axis("S").array.tolist()
    assert plain.s_line_nodes is None
    assert Grid.from_json(plain.to_json()) == plain
    # a file that gives S but not S_line gets the default refinement of its own S axis,
    # also over a base grid with explicit nodes (which fit another S axis)
    own = Grid.from_spec({"S": spec["S"]}, base=json.loads(DEFAULT_GRID.to_json()))
    assert own.line_s.tolist() == grid.line_s.tolist()
    kept = Grid.from_spec({"k": {"values": [0.0]}}, base=json.loads(DEFAULT_GRID.to_json()))
    assert kept.line_s.tolist() == DEFAULT_GRID.line_s.tolist()
    # one S node, and a linear S axis (midpoints in S itself)
    one = Grid.from_spec({"S": {"values": [5.0]}})
    assert one.line_s.tolist() == [5.0]
    assert Grid.from_json(one.to_json()) == one
    lin = Grid.from_spec({"S": {"values": [2.0, 4.0, 8.0], "scale": "linear"}})
    assert lin.line_s.tolist() == [2.0, 3.0, 4.0, 8.0]
    assert Grid.from_json(lin.to_json()).digest == lin.digest
    # the default grid: 25 S nodes for the cubes, 33 for the lookup side
    assert (len(DEFAULT_GRID.axis("S").values), len(DEFAULT_GRID.line_s)) == (25, 33)


def test_the_k_faces_of_re_checked_cells() -> None:
    # each k face of a re-checked cell once: the first node's face of each cell past the
    # first along k (shared with the cell below), the last node's face of each cell whose
    # cell above is not re-checked (or that is the last); the other coordinates at the
    # cell's middle
    from airbag_tables.table.check import _k_face_points

    cells = np.array([[0, 1, 2, 0, 4], [3, 0, 0, 2, 1], [3, 0, 0, 3, 1], [5, 5, 5, 4, 0]])
    faces, t = _k_face_points(cells, 6)  # 5 cells along k
    got = sorted(zip(map(tuple, faces.tolist()), t[:, 3].tolist(), strict=True))
    want = sorted([
        ((3, 0, 0, 2, 1), 0.0), ((3, 0, 0, 3, 1), 0.0), ((5, 5, 5, 4, 0), 0.0),  # first nodes
        ((0, 1, 2, 0, 4), 1.0), ((3, 0, 0, 3, 1), 1.0), ((5, 5, 5, 4, 0), 1.0),  # last nodes
    ])  # fmt: skip
    assert got == want
    np.testing.assert_array_equal(np.delete(t, 3, axis=1), 0.5)
    assert len(_k_face_points(cells, 1)[0]) == 0  # one k node: no face
    assert len(_k_face_points(cells[:0], 6)[0]) == 0  # no cell re-checked


def test_lookup_side_fabric_nodes_refine_the_k_axis() -> None:
    # `num` nodes evenly over the k axis's range; the grid cubes keep the k axis
    assert DEFAULT_GRID.axis("k").values == (0.0, 0.125, 0.25, 0.375, 0.5)
    assert DEFAULT_GRID.line_k.tolist() == pytest.approx(np.linspace(0.0, 0.5, 6).tolist())
    assert (DEFAULT_GRID.line_k[0], DEFAULT_GRID.line_k[-1]) == (0.0, 0.5)
    assert DEFAULT_GRID.line_shape == (29, 33, 6, 11)
    assert Grid.from_json(DEFAULT_GRID.to_json()).line_k.tolist() == DEFAULT_GRID.line_k.tolist()
    # a file that gives k but not k_line gets the default number over its own k range,
    # also over a base grid with explicit nodes (which fit another k axis)
    base = json.loads(DEFAULT_GRID.to_json())
    own = Grid.from_spec({"k": {"values": [0.0, 0.3]}}, base=base)
    assert own.line_k.tolist() == pytest.approx(np.linspace(0.0, 0.3, 6).tolist())
    assert Grid.from_json(own.to_json()).digest == own.digest
    # but a file's own unevenly spaced k nodes are kept (evenly spaced ones would drop
    # those near k = 0)
    uneven = Grid.from_spec({"k": {"values": [0.0, 0.07, 0.17, 0.31, 0.5]}}, base=base)
    assert uneven.line_k.tolist() == [0.0, 0.07, 0.17, 0.31, 0.5]
    assert uneven.k_line_nodes is None
    with pytest.raises(ValueError, match="are not distinct"):
        Grid.from_spec({"k": {"values": [0.0, 2e-12]}, "k_line": {"num": 6}})
    # no finer than the k axis, or one k node: the k axis itself
    for spec in ({"k": {"values": [0.0]}}, {"k_line": {"num": 3}}, {"k_line": {"num": 5}}):
        grid = Grid.from_spec(spec)
        assert grid.k_line_nodes is None
        assert grid.line_k.tolist() == grid.axis("k").array.tolist()
    listed = Grid.from_spec({"k_line": {"values": [0.0, 0.05, 0.2, 0.5]}})
    assert listed.line_k.tolist() == [0.0, 0.05, 0.2, 0.5]
    assert listed.line_shape[2] == 4
    # the quick grid keeps its two k nodes
    assert QUICK_GRID.line_k.tolist() == [0.0, 0.5]


def test_existing_table_of_another_grid_is_not_overwritten(small_table, tmp_path, capsys) -> None:
    out = tmp_path / "t.h5"
    out.write_bytes(small_table.read_bytes())
    before = _sha(out)
    code = build_tables.main(["--quick", "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert "another grid" in err
    assert "--force" in err
    assert _sha(out) == before


def test_table_of_the_same_numbers_is_up_to_date_and_of_other_numbers_is_kept(
    small_table, tmp_path
) -> None:
    out = tmp_path / "t.h5"
    out.write_bytes(small_table.read_bytes())
    before = _sha(out)
    # the same grid and the same numbers: nothing to do, whatever the comments say
    summary = build(Grid.from_spec(SMALL), out, progress=False)
    assert summary.up_to_date
    assert _sha(out) == before
    # a table of other numbers (another fingerprint) is not overwritten silently
    with h5py.File(out, "r+") as f:
        f.attrs["fingerprint"] = "0123456789abcdef"
    changed = _sha(out)
    with pytest.raises(BuildError, match="fingerprint 0123456789abcdef; this code's"):
        build(Grid.from_spec(SMALL), out, progress=False)
    assert _sha(out) == changed


def test_foreign_file_is_not_overwritten(tmp_path, capsys) -> None:
    out = tmp_path / "notes.h5"
    out.write_text("my notes")
    assert build_tables.main(["--quick", "--out", str(out), "--no-progress"]) == 2
    assert "not a readable table" in capsys.readouterr().err
    assert out.read_text() == "my notes"


def test_unwritable_output_is_a_clear_error(tmp_path, capsys, monkeypatch) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    if os.access(ro, os.W_OK):
        # root writes anywhere (CI runs as root): the folder is then unwritable only
        # as far as the permission check is told
        real = os.access
        monkeypatch.setattr(os, "access", lambda p, m: False if Path(p) == ro else real(p, m))
    try:
        code = build_tables.main(["--quick", "--out", str(ro / "t.h5"), "--no-progress"])
        assert code == 2
        assert "not writable" in capsys.readouterr().err
        assert not any(ro.iterdir())
    finally:
        ro.chmod(0o700)


def test_output_that_is_a_directory_or_under_a_file(tmp_path, capsys) -> None:
    assert build_tables.main(["--quick", "--out", str(tmp_path), "--no-progress"]) == 2
    assert "is a directory" in capsys.readouterr().err
    f = tmp_path / "file"
    f.write_text("x")
    assert build_tables.main(["--quick", "--out", str(f / "t.h5"), "--no-progress"]) == 2
    assert "cannot create the output folder" in capsys.readouterr().err


def test_bad_options(tmp_path, capsys) -> None:
    assert build_tables.main(["--quick", "--out", str(tmp_path / "t.h5"), "--jobs", "0"]) == 2
    assert "--jobs must be an integer >= 1" in capsys.readouterr().err
    assert (
        build_tables.main(["--quick", "--out", str(tmp_path / "t.h5"), "--scheduler", "tcp://x:1"])
        == 2
    )
    assert "only used with --backend dask" in capsys.readouterr().err


def test_the_cell_check_runs_in_two_rounds_as_the_build_ran_it(small_table: Path) -> None:
    # The check by hand, chunk by chunk: the midpoints, then (planned when the last
    # midpoint is in) the re-check points of the cells rough by the interpolation
    # alone; the same grades and surplus as the build's, which ran it in its pool
    # beside the grid. A chunk recorded twice, or results asked for early, is an error.
    from airbag_tables import open_tables
    from airbag_tables.table.check import CellCheck

    tables = open_tables(small_table)
    stored = tables.dataset
    check = CellCheck(stored.drop_vars(["lookup_grade", "interpolation_grade", "lookup_surplus"]))
    with pytest.raises(RuntimeError, match="not complete"):
        check.results()
    rounds = 0
    while chunks := check.pending():
        rounds += 1
        for i in chunks:
            func, args, kwargs = check.task(i)
            assert check.record(*func(*args, **kwargs)) > 0
        with pytest.raises(ValueError, match="not awaited"):
            check.record(chunks[0], {})
    assert rounds == 2
    assert check.complete
    assert tables.lookup_check["rechecked"] > 0
    out = check.results()
    for name in ("lookup_grade", "interpolation_grade", "lookup_surplus"):
        np.testing.assert_array_equal(out[name], stored[name].values, err_msg=name)


def test_single_node_axes_are_checked_and_refined(tmp_path: Path) -> None:
    # a grid with one k and one burst node (the basic theory only): the cell check
    # treats a one-node axis as one cell, and a lookup in a rough cell is the solve
    from airbag_tables import open_tables

    spec = {
        "Q": {"start": 0.1, "stop": 4.0, "num": 8, "scale": "log"},
        "R": {"start": 0.05, "stop": 0.5, "num": 6, "scale": "log"},
        "S": {"start": 5.0, "stop": 30.0, "num": 4, "scale": "log"},
        "k": {"values": [0.0]},
        "burst_psi": {"values": [0.0]},
        "xi": {"num": 9, "power": 2.0},
        "eta": {"values": [0.0, 1.0]},
    }
    out = tmp_path / "plane.h5"
    summary = build(Grid.from_spec(spec), out, jobs=1, backend="sequential", progress=False)
    tables = open_tables(out)
    assert tables.cell_shape == (8, 5, 3, 1, 1)
    check = tables.lookup_check
    assert check["checked"] == summary.checked_cells > 0
    assert 0 < check["rough"] == summary.rough_cells <= check["checked"]
    check_rough_point_is_solved(tables)
    # every midpoint's surplus is filed as a midpoint's (here each midpoint has k = 0
    # and no patch, like the faces of a grid with more nodes), and the table alone is
    # the direct solve there
    from airbag_tables import solve_many
    from airbag_tables.table.check import cell_midpoints

    _cells, points, faces = cell_midpoints(tables)
    mid = ~faces.any(axis=1) & np.isfinite(points["Q"])
    assert np.all(points["k"][mid] == 0)
    assert np.all(points["burst_psi"][mid] == 0)
    args = [points[a][mid] for a in ("Q", "R", "S", "k", "burst_psi")]
    sol, look = solve_many(*args), tables.lookup(*args, refine=False)
    ok = (sol.status == 0) & look.valid
    assert ok.sum() > 10
    np.testing.assert_allclose(look.N[ok], sol.N[ok], rtol=2e-5)


@pytest.mark.parametrize(
    ("xi", "per_line"),
    [([0.0, 1.0], False), ([0.0, 0.4, 1.0], False), ([0.0, 0.3, 0.6, 1.0], True)],
)
def test_fewer_than_four_xi_nodes_open_and_look_up_in_the_common_xi(tmp_path, xi, per_line) -> None:
    # the per-line read needs 4 xi nodes; with fewer the table opens and every point is
    # read in the common xi (per line and not give the same numbers), on a grid whose
    # heavy loads give stencils that mix lines with and without a bounce line (with 4
    # xi nodes, the same grid reads them line by line)
    from airbag_tables import open_tables
    from airbag_tables.table.coords import axis_coordinate

    spec = {
        "Q": {"start": 0.05, "stop": 4.0, "num": 6, "scale": "log"},
        "R": {"start": 0.05, "stop": 0.3, "num": 4, "scale": "log"},
        "S": {"start": 1.5, "stop": 8.0, "num": 5, "scale": "log"},
        "k": {"values": [0.0]},
        "burst_psi": {"values": [0.0]},
        "xi": {"values": xi},
        "eta": {"values": [0.0, 1.0]},
    }
    out = tmp_path / "coarse.h5"
    build(Grid.from_spec(spec), out, jobs=1, backend="sequential", progress=False)
    tables = open_tables(out)
    q_b = tables.dataset["Q_bounce"].values
    assert np.any(q_b == 0.05)  # both kinds of line
    assert np.any(q_b > 0.05)
    rng = np.random.default_rng(4)
    n = 400
    pts = {"Q": np.exp(rng.uniform(np.log(0.05), np.log(4.0), n)),
           "R": np.exp(rng.uniform(np.log(0.05), np.log(0.3), n)),
           "S": np.exp(rng.uniform(np.log(1.5), np.log(8.0), n)),
           "k": np.zeros(n), "burst_psi": np.zeros(n)}  # fmt: skip
    U = np.ascontiguousarray(np.stack([axis_coordinate(tables.grid, a, pts[a]) for a in AXES], -1))
    a, src_a = tables._interpolate(U, parallel=False)
    b, src_b = tables._interpolate(U, parallel=False, per_line=False)
    np.testing.assert_array_equal(src_a, src_b)
    assert np.isfinite(a[:, 0]).sum() > 50
    if per_line:
        assert np.mean(np.any(a != b, axis=1)[np.isfinite(b[:, 0])]) > 0.5
    else:
        np.testing.assert_array_equal(a, b)


@pytest.mark.slow
def test_the_warm_up_compiles_every_kernel_a_build_calls(tmp_path: Path) -> None:
    # numba writes a cache file for every kernel and signature it compiles. After the
    # warm-up has filled an empty cache, a whole build in a new process (every stage in
    # that process: the sequential backend), its fingerprint and lookups of its table,
    # many points and one, must compile nothing: no new file appears.
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    root = Path(__file__).resolve().parent.parent

    def run(code: str) -> None:
        subprocess.run([sys.executable, "-c", code], env=env, cwd=root, check=True)

    run("from airbag_tables.table import warmup; warmup.compile_solver(); warmup.compile_lookup()")
    cache = tmp_path / "cache"
    cached = {p.relative_to(cache) for p in cache.rglob("*.nbc")}
    assert len(cached) > 50
    run(
        "import json, numpy as np\n"
        "from airbag_tables.table.build import build\n"
        "from airbag_tables.table.grid import Grid\n"
        "from airbag_tables.table.lookup import open_tables\n"
        f"b = build(Grid.from_spec(json.loads({json.dumps(SMALL)!r})), "
        f"{str(tmp_path / 't.h5')!r}, jobs=1, backend='sequential', progress=False)\n"
        "t = open_tables(b.path)\n"
        "rng = np.random.default_rng(0)\n"
        "t.lookup(*(rng.uniform(lo, hi, 10_000) for lo, hi in "
        "[(0.3, 3), (0.05, 0.5), (2, 30), (0, 0.5), (0, 5)]))\n"
        "t.lookup(1.0, 0.2, 10.0, 0.2, 2.0)\n"
    )
    new = {p.relative_to(cache) for p in cache.rglob("*.nbc")} - cached
    assert not new, sorted(new)
