"""The variant options of ``airbag solve`` and ``airbag history`` (issue 14, section 5)."""

from __future__ import annotations

import json

import pytest

from airbag_tables import double_orifice, relief_valve, solve
from airbag_tables.cli import main

from .conftest import fresh_python

DROP1 = ["--Q", "1.38", "--R", "0.179", "--S", "22.2"]


@pytest.mark.parametrize(
    ("argv", "kwargs"),
    [
        (["--discharge", "1.0"], {"discharge": 1.0}),
        (["--residual-stroke", "0"], {"residual_stroke": 0.0}),
        (["--prepressure-psi", "1.0"], {"prepressure_psi": 1.0}),
        (["--double-orifice", "0.5,0.5"], {"vent": double_orifice(0.5, 0.5)}),
        (["--relief-valve", "0.5,3"], {"vent": relief_valve(0.5, 3.0)}),
        (["--parachute-drag"], {"parachute_drag": True}),
    ],
)
def test_solve_and_history_pass_the_variants_to_the_solver(argv, kwargs, capsys) -> None:
    expect = solve(1.38, 0.179, 22.2, **kwargs)
    code = main(["solve", *DROP1, *argv, "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == (0 if expect.success else 3)
    assert out["status"] == expect.status.name
    if expect.success:
        assert out["N"] == pytest.approx(expect.N, rel=1e-12)
        assert out["sigma"] == pytest.approx(expect.sigma, rel=1e-12)
    code = main(["history", *DROP1, *argv, "--json"])
    hist = json.loads(capsys.readouterr().out)
    assert hist["status"] == expect.status.name
    assert code == (0 if expect.success else 3)
    if expect.success:  # the last row is the impact (T1 of a full stroke adds 1e-9 / sigma)
        assert hist["T"][-1] == pytest.approx(expect.T1, abs=1e-8)


def test_solve_prints_the_variants_in_force(capsys) -> None:
    assert main(["solve", *DROP1, "--double-orifice", "0.5,0.6", "--parachute-drag"]) == 0
    out = capsys.readouterr().out
    assert "variants: vent = double orifice 0.5 below y = 0.6, parachute_drag = True" in out


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--discharge", "abc"], ["`--discharge`", "'abc'"]),
        (["--discharge", "1.5"], ["`discharge`", "1.5", "(0, 1.2]"]),
        (["--residual-stroke", "1"], ["`residual_stroke`", "1.0", "[0, 1)"]),
        (["--prepressure-psi", "-1"], ["`prepressure_psi`", "-1.0", ">= 0"]),
        (["--double-orifice", "0.5"], ["`--double-orifice`", "RATIO,HEIGHT", "'0.5'"]),
        (["--double-orifice=-1,0.5"], ["`area_ratio`", "-1"]),
        (["--double-orifice", "0.5,0.1"], ["`at_height`", "0.1", "(residual_stroke = 0.15, 1)"]),
        (["--relief-valve", "3,1"], ["`open_psi`", "3.0", "< `full_psi`"]),
        (["--burst-psi", "1", "--prepressure-psi", "2"], ["`burst_psi`", "2.0", "1.0"]),
        (["--double-orifice", "0.5,0.5", "--relief-valve", "1,2"], ["not both"]),
    ],
)
def test_bad_variant_values_are_one_line_and_exit_2(argv, words, capsys) -> None:
    for command in ("solve", "history"):
        assert main([command, *DROP1, *argv]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1, err
        for w in words:
            assert w in err, (w, err)


def test_variants_with_a_physical_bag_are_refused(capsys) -> None:
    argv = ["solve", "--mass", "2500", "--descent-speed", "28", "--height", "4",
            "--diameter", "3", "--orifice-diameter", "0.5", "--parachute-drag"]  # fmt: skip
    assert main(argv) == 2
    assert "apply to --Q, --R, --S" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["solve", "--help"], ["history", "--help"]])
def test_help_with_the_variants_imports_no_numpy(argv) -> None:
    code = (
        "import sys\n"
        "from airbag_tables.cli import main\n"
        "try:\n"
        f"    main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "print('HEAVY', [m for m in ('numpy', 'numba') if m in sys.modules])\n"
    )
    out = fresh_python(code)
    assert "HEAVY []" in out
    assert "--double-orifice RATIO,HEIGHT" in out
    assert "--relief-valve OPEN,FULL" in out
