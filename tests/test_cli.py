"""The ``airbag`` command line and the spreadsheet exports."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from airbag_tables import Source, open_tables, solve
from airbag_tables.cli import main
from airbag_tables.table.fingerprint import fingerprint

from .conftest import fresh_python


def _json(capsys) -> dict:
    return json.loads(capsys.readouterr().out)


def _table_point(tables, source: Source) -> tuple[float, ...]:
    """A bag (Q, R, S, k, burst_psi) whose table-only lookup has ``source``: the first
    of a fixed random sample over the table's ranges, so that the test keeps its meaning
    when the table is rebuilt (it fails, rather than tests something else, if the
    table has no such point)."""
    rng = np.random.default_rng(7)
    n = 4000
    axes = {a: tables.range(a) for a in ("Q", "R", "S", "k", "burst_psi")}
    bag = [np.exp(rng.uniform(*np.log(axes[a]), n)) for a in ("Q", "R", "S")]
    bag += [rng.uniform(*axes[a], n) for a in ("k", "burst_psi")]
    bag = [np.round(x, 4) for x in bag]  # short numbers on the command line
    found = np.flatnonzero(tables.lookup(*bag, refine=False).source == source)
    assert found.size, f"no {source.name} point in the sample"
    return tuple(float(x[found[0]]) for x in bag)


def _options(bag: tuple[float, ...]) -> list[str]:
    names = ("--Q", "--R", "--S", "--k", "--burst-psi")
    return [text for name, x in zip(names, bag, strict=True) for text in (name, repr(x))]


def test_solve_json_equals_the_library(capsys) -> None:
    assert main(["solve", "--Q", "1.38", "--R", "0.179", "--S", "22.2", "--json"]) == 0
    out = _json(capsys)
    sol = solve(1.38, 0.179, 22.2)
    assert out["N"] == sol.N
    assert out["sigma"] == sol.sigma
    assert out["status"] == "LANDED"


def test_lookup_and_invert_json(capsys) -> None:
    assert main(["lookup", "--Q", "1.2", "--R", "0.2", "--S", "12", "--k", "0.25", "--json"]) == 0
    out = _json(capsys)
    ref = open_tables().lookup(1.2, 0.2, 12.0, 0.25)
    assert out["N"] == pytest.approx(float(ref.N), rel=1e-12)
    assert out["source"] == Source(int(ref.source)).name
    assert main(["invert", "--S", "13.3", "--N", "6", "--sigma", "0.3", "--json"]) == 0
    inv = _json(capsys)
    best = solve(inv["best"]["Q"], inv["best"]["R"], 13.3)
    assert abs(best.N - 6) <= 0.01
    assert abs(best.sigma - 0.3) <= 0.001


def test_lookup_of_a_rough_cell_is_solved_unless_no_refine(capsys) -> None:
    tables = open_tables()
    bag = _table_point(tables, Source.ROUGH)
    assert tables.lookup(*bag, refine=False).source == Source.ROUGH
    assert main(["lookup", *_options(bag), "--json"]) == 0
    out = _json(capsys)
    assert out["source"] == "SOLVED"
    assert out["N"] == solve(*bag[:3], k=bag[3], burst_psi=bag[4]).N
    assert main(["lookup", *_options(bag), "--no-refine", "--json"]) == 0
    assert _json(capsys)["source"] == "ROUGH"


def test_lookup_of_a_smooth_cell_is_interpolated_either_way(capsys) -> None:
    tables = open_tables()
    bag = _table_point(tables, Source.CUBIC)
    ref = tables.lookup(*bag)
    assert ref.source == Source.CUBIC  # not solved: the cell's checked error is small
    for extra in ([], ["--no-refine"]):
        assert main(["lookup", *_options(bag), *extra, "--json"]) == 0
        out = _json(capsys)
        assert out["source"] == "CUBIC"
        assert out["N"] == pytest.approx(float(ref.N), rel=1e-12)


def test_errors_are_one_line_and_nonzero(capsys) -> None:
    assert main(["lookup", "--Q", "1.2", "--R", "0.2", "--S", "80"]) == 2
    err = capsys.readouterr().err
    assert "`S` = 80 is outside the table's range 1.5 to 40" in err
    assert "Traceback" not in err
    assert main(["solve", "--Q", "-1", "--R", "0.2", "--S", "10"]) == 2
    assert "`Q` must be finite and >= 0" in capsys.readouterr().err
    assert main(["info", "--table", "/nonexistent/t.h5"]) == 2
    assert "python -m build_tables" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["solve", "--Q", "abc", "--R", "0.2", "--S", "10"])
    assert exc.value.code == 2


# RAE drop 1 of Browning's Table 1 as a physical bag
_DROP1 = [
    "--mass", "600 lb", "--descent-speed", "24 ft/s", "--height", "38.5 in",
    "--diameter", "34 in", "--orifice-diameter", "4.5 in", "--orifice-count", "2",
]  # fmt: skip


def test_solve_and_lookup_of_a_physical_bag(capsys) -> None:
    from airbag_tables import landing, units
    from airbag_tables.core.limits import LOOKUP_TOLERANCE

    bag = units.bag(
        "600 lb", "24 ft/s", "38.5 in", diameter="34 in", orifice_diameter="4.5 in",
        orifice_count=2,
    )  # fmt: skip
    assert main(["solve", *_DROP1, "--json"]) == 0
    out = _json(capsys)
    assert out == json.loads(json.dumps(landing(bag).to_dict()))
    # the Q, R, S form's fields, and the physical ones beside them
    assert main(["solve", "--Q", "1.38", "--R", "0.179", "--S", "22.2", "--json"]) == 0
    assert set(_json(capsys)) <= set(out)
    assert out["status"] == "LANDED"
    assert out["impact_speed_ft_s"] == pytest.approx(0.233 * 24, abs=0.24)  # Table 1
    assert out["compression_time_s"] == pytest.approx(2.10 * 38.5 / 12 / 24, abs=0.03 * 0.134)
    for name in ("impact_speed_m_s", "peak_gauge_pressure_psi", "peak_gauge_pressure_kPa"):
        assert out[name] > 0
    assert main(["lookup", *_DROP1, "--json"]) == 0
    look = _json(capsys)
    source = landing(bag, method="lookup").source.name  # CUBIC today; SOLVED if rough
    assert source in ("CUBIC", "SOLVED")
    assert look["source"] == source
    assert look["useful"] is True
    assert look["N"] == pytest.approx(out["N"], rel=LOOKUP_TOLERANCE["N"])
    assert look["impact_speed_ft_s"] == pytest.approx(
        out["impact_speed_ft_s"], abs=LOOKUP_TOLERANCE["sigma"] * 24
    )
    assert main(["lookup", *_DROP1]) == 0
    text = capsys.readouterr().out
    assert "table lookup" in text
    assert source in text
    for unit in ("g", "ft/s", "m/s", "psi", "kPa", "lbf/in", "kN/m", "ft lbf", "J"):
        assert f" {unit}" in text
    # an SI bag: the same landing
    si = ["--units", "si", "--mass", "272.155422", "--descent-speed", "7.3152", "--height",
          "0.9779", "--diameter", "0.8636", "--orifice-diameter", "0.1143",
          "--orifice-count", "2"]  # fmt: skip
    assert main(["solve", *si, "--json"]) == 0
    assert _json(capsys)["N"] == pytest.approx(out["N"], rel=1e-9)


@pytest.mark.parametrize(
    ("argv", "names"),
    [
        (["solve", "--Q", "1.38", "--R", "0.179", "--S", "22.2", *_DROP1], ["--Q", "--mass"]),
        (["lookup", "--S", "22.2", "--diameter", "34 in"], ["--S", "--diameter"]),
        (["solve", "--mass", "600 lb", "--descent-speed", "24 ft/s"], ["incomplete", "--height"]),
        (["lookup", *_DROP1[:6], "--orifice-area", "30 in^2"], ["incomplete", "--diameter"]),
        (["solve", "--Q", "1.38", "--R", "0.179"], ["--S"]),
        (["lookup"], ["--Q", "--mass"]),
        (["solve", *_DROP1[:-2], "--orifice-count", "0"], ["`orifice_count`", "0"]),
        (["solve", *_DROP1, "--k", "-1"], ["`k`", "-1"]),
    ],
)
def test_physical_bag_errors_are_one_line(capsys, argv, names) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "Traceback" not in err
    assert err.startswith(f"airbag {argv[0]}: error: ")
    for name in names:
        assert name in err


def test_bounce_region_exit_code(capsys) -> None:
    assert solve(0.2, 0.3, 20.0).bounces > 0  # a small orifice: the load rebounds
    assert main(["lookup", "--Q", "0.2", "--R", "0.3", "--S", "20", "--json"]) == 3
    assert _json(capsys)["source"] == "BOUNCES"


def test_info_and_history(capsys, tmp_path) -> None:
    assert main(["info", "--json"]) == 0
    info = _json(capsys)
    assert info["axes"]["S"]["points"] == 25
    ds = open_tables().dataset
    assert info["lookup_nodes"] == {
        "xi": ds.sizes["xi"], "S_line": 33, "k_line": 6, "eta": ds.sizes["eta"]
    }  # fmt: skip
    assert info["fingerprint"] == info["code_fingerprint"] == fingerprint()
    assert info["current"] is True
    # the check counts, against the stored grades
    grade = open_tables().dataset["lookup_grade"].values
    check = info["lookup_check"]
    assert check["cells"] == grade.size
    assert check["checked"] == int(np.count_nonzero(grade != 254))
    assert check["rough"] == int(np.count_nonzero((grade > 5) & (grade != 254)))
    first = open_tables().dataset["interpolation_grade"].values
    assert check["rechecked"] == int(np.count_nonzero((first > 5) & (first <= 250)))
    path = tmp_path / "h.csv"
    assert main(["history", "--Q", "1.38", "--R", "0.179", "--S", "22.2", "--out", str(path)]) == 0
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert float(rows[-1]["y"]) == pytest.approx(0.15, abs=1e-12)
    assert float(rows[-1]["T"]) == pytest.approx(solve(1.38, 0.179, 22.2).T1, abs=1e-12)


def test_export_csv_round_trip(tmp_path, capsys) -> None:
    out = tmp_path / "exp"
    assert (
        main(["export", "--format", "csv", "--out", str(out), "--k", "0.25", "--burst-psi", "5"])
        == 0
    )
    ds = open_tables().dataset.sel(k=0.25, burst_psi=5.0)
    with (out / "cells.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == ds.sizes["Q"] * ds.sizes["R"] * ds.sizes["S"]
    rng = np.random.default_rng(1)
    for row in (rows[i] for i in rng.choice(len(rows), 50, replace=False)):
        cell = ds.sel(Q=float(row["Q"]), R=float(row["R"]), S=float(row["S"]), method="nearest")
        for name in ("N", "sigma", "T1", "residual_energy"):
            v = float(cell[name])
            if np.isfinite(v):
                assert float(row[name]) == pytest.approx(v, rel=1e-8)
            else:
                assert row[name] == "nan"
    charts = sorted(out.glob("chart_*.csv"))
    assert len(charts) == ds.sizes["S"]
    with charts[0].open() as fh:
        block = list(csv.reader(fh))
    assert block[0][0].startswith("N [g]")
    assert len(block[1]) == ds.sizes["R"] + 1
    assert (out / "about.csv").exists()


@pytest.mark.slow  # the whole table as one workbook: about 10 s
def test_export_xlsx_round_trip(tmp_path) -> None:
    openpyxl = pytest.importorskip("openpyxl")
    path = tmp_path / "t.xlsx"
    assert (
        main(["export", "--format", "xlsx", "--out", str(path), "--k", "0", "--burst-psi", "0"])
        == 0
    )
    wb = openpyxl.load_workbook(path, read_only=True)
    assert wb.sheetnames[:2] == ["about", "cells"]
    ds = open_tables().dataset.sel(k=0.0, burst_psi=0.0)
    rows = wb["cells"].iter_rows(min_row=2, max_row=40, values_only=True)
    for row in rows:
        cell = ds.sel(Q=row[0], R=row[1], S=row[2], method="nearest")
        v = float(cell["N"])
        if np.isfinite(v):
            assert row[5] == pytest.approx(v, rel=1e-8)


def test_a_workbook_keeps_text_blanks_non_numbers_and_is_written_whole(tmp_path) -> None:
    openpyxl = pytest.importorskip("openpyxl")
    from airbag_tables.output.exports import _write_xlsx

    path = tmp_path / "w.xlsx"
    long = "S1.2345 k0.125 b10 and a long tail"
    rows = [["=1+1", "http://x", 2.5, float("nan"), np.float32("inf"), None, "3"]]
    _write_xlsx(path, [(long, rows), (long, [[1.0]])])
    wb = openpyxl.load_workbook(path, read_only=True)
    assert [len(n) for n in wb.sheetnames] == [31, 31]  # the format's limit, made unique
    assert wb.sheetnames[0] != wb.sheetnames[1]
    (row,) = wb[wb.sheetnames[0]].iter_rows(values_only=True)
    assert row == ("=1+1", "http://x", 2.5, None, None, None, "3")  # text stays text
    before = path.read_bytes()

    def failing():
        yield "ok", [[1.0]]
        raise RuntimeError("interrupted")

    with pytest.raises(RuntimeError, match="interrupted"):
        _write_xlsx(path, failing())
    assert path.read_bytes() == before  # an interrupted export leaves the old workbook
    assert [p.name for p in tmp_path.iterdir()] == ["w.xlsx"]  # and no partial file


def test_export_rejects_a_value_not_in_the_table(tmp_path, capsys) -> None:
    assert main(["export", "--out", str(tmp_path / "x"), "--k", "0.3"]) == 2
    assert "`k` = 0.3 is not a table value" in capsys.readouterr().err


def test_data_chart(tmp_path, capsys) -> None:
    pytest.importorskip("matplotlib")
    from airbag_tables.output.charts import N_LEVELS, SIGMA_LEVELS, data_chart

    fig = data_chart(open_tables(), 13.3)
    ax = fig.axes[0]
    assert "orifice parameter Q" in ax.get_xlabel()
    assert "bag-height parameter R" in ax.get_ylabel()
    assert ax.get_xscale() == "log"
    levels = [tuple(c.levels) for c in ax.collections if hasattr(c, "levels")]
    assert any(set(lv) <= set(N_LEVELS) and len(lv) > 3 for lv in levels)
    assert any(set(lv) <= set(SIGMA_LEVELS) and len(lv) > 3 for lv in levels)
    out = tmp_path / "c.png"
    assert main(["chart", "data", "--S", "13.3", "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    assert main(["chart", "data", "--S", "13.3", "--out", str(tmp_path / "c.txt")]) == 2
    assert "give a .png or .svg file" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--help"], ["design", "--help"], ["chart", "data", "--help"]])
def test_help_imports_no_numpy_and_lists_the_exit_codes(argv) -> None:
    code = (
        "import sys\n"
        "from airbag_tables.cli import main\n"
        "try:\n"
        f"    main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "heavy = [m for m in ('numpy', 'numba', 'matplotlib') if m in sys.modules]\n"
        "print('HEAVY', heavy)\n"
    )
    out = fresh_python(code)
    assert "HEAVY []" in out
    assert "exit codes:" in out
    assert "  2  bad input" in out
    if argv[0] in ("--help", "design"):
        assert "  4  a design with no acceptable system" in out


def test_exit_codes_are_documented_in_main() -> None:
    from airbag_tables.cli import ExitCode

    assert [int(c) for c in ExitCode] == [0, 2, 3, 4]
    for code in ExitCode:
        assert f"* {int(code)}:" in main.__doc__
