"""Cold start: each command in a fresh process, against the import baseline, in one run.

Every command runs as a subprocess (best of several runs, numba's on-disk cache and the
table's packed-array cache warm, except where a command turns the latter off), and its
wall time is divided by that of ``python -c "import numpy, scipy.integrate,
xarray"`` measured in the same run, so machine load cancels out of the ratio. The peak
memory (max RSS) of each process is read from ``wait4``.

Run:  python -m benchmarks.bench_coldstart [--runs 5]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

#: The processes run from this checkout's root, so that ``-m airbag_tables`` and
#: ``-c "import airbag_tables"`` import this checkout's package, not an installed one.
ROOT = Path(__file__).resolve().parents[1]

BASELINE = [sys.executable, "-c", "import numpy, scipy.integrate, xarray"]
CLI = [sys.executable, "-m", "airbag_tables"]
BAG = ["--mass", "2500 lb", "--base-length", "4 ft", "--base-width", "3.5 ft"]
COMMANDS: dict[str, list[str]] = {
    "airbag --help": [*CLI, "--help"],
    "airbag solve --help": [*CLI, "solve", "--help"],
    "airbag lookup --help": [*CLI, "lookup", "--help"],
    "airbag design --help": [*CLI, "design", "--help"],
    "airbag solve": [*CLI, "solve", "--Q", "1.38", "--R", "0.179", "--S", "22.2"],
    "airbag lookup": [*CLI, "lookup", "--Q", "1.2", "--R", "0.2", "--S", "12"],
    "airbag invert": [*CLI, "invert", "--S", "13.3", "--N", "6", "--sigma", "0.3"],
    "airbag design": [
        *CLI,
        "design",
        *BAG,
        "--descent-speed",
        "28 ft/s",
        "--max-retardation",
        "13",
        "--max-impact-speed",
        "8 ft/s",
    ],
    "open_tables + one lookup (Python)": [
        sys.executable,
        "-c",
        "import airbag_tables as ab; ab.open_tables().lookup(1.2, 0.2, 12.0)",
    ],
    # a first open: an empty cache folder, into which the table is packed
    "the same, a first open (empty cache)": [
        sys.executable,
        "-c",
        "import os, tempfile\n"
        "with tempfile.TemporaryDirectory() as d:\n"
        "    os.environ['AIRBAG_TABLES_CACHE'] = d\n"
        "    import airbag_tables as ab\n"
        "    ab.open_tables().lookup(1.2, 0.2, 12.0)",
    ],
    # the table read and packed in every process (a temporary file, removed at once)
    "the same, the packed cache off": [
        sys.executable,
        "-c",
        "import os; os.environ['AIRBAG_TABLES_CACHE'] = 'off'; "
        "import airbag_tables as ab; ab.open_tables().lookup(1.2, 0.2, 12.0)",
    ],
}
#: The issue's targets: seconds, or a ratio to the baseline (string "x").
TARGETS = {
    "airbag --help": "0.3 s",
    "airbag solve --help": "0.3 s",
    "airbag lookup --help": "0.3 s",
    "airbag design --help": "0.3 s",
    "airbag solve": "1.5x",
    "airbag lookup": "1.5x",
    "airbag invert": "1.5x",
    "airbag design": "2 s",
    "open_tables + one lookup (Python)": "250 MB",
    "the same, a first open (empty cache)": "250 MB",
    "the same, the packed cache off": "250 MB",
}


def run(cmd: list[str]) -> tuple[float, float]:
    """Wall time [s] and peak RSS [MB] of one run of ``cmd``."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode not in (0, 4):  # 4: a design with no acceptable system
        msg = f"{' '.join(cmd)} exited with {proc.returncode}"
        raise SystemExit(msg)
    return wall, usage.ru_maxrss / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="runs per command (best is kept)")
    args = parser.parse_args()
    for cmd in [BASELINE, *COMMANDS.values()]:  # warm the disk and numba caches
        run(cmd)
    best = {}
    for _ in range(args.runs):  # interleaved, so that load changes hit every command
        for name, cmd in {"baseline": BASELINE, **COMMANDS}.items():
            wall, rss = run(cmd)
            old = best.get(name, (float("inf"), 0.0))
            best[name] = (min(old[0], wall), max(old[1], rss))
    base = best["baseline"][0]
    print(
        f"best of {args.runs} runs; baseline `{' '.join(BASELINE[1:])}`: {base:.2f} s, "
        f"{best['baseline'][1]:.0f} MB"
    )
    print("| command | seconds | ratio to baseline | peak RSS [MB] | target |")
    print("|---|---|---|---|---|")
    for name in COMMANDS:
        wall, rss = best[name]
        print(f"| `{name}` | {wall:.2f} | {wall / base:.2f}x | {rss:.0f} | {TARGETS[name]} |")


if __name__ == "__main__":
    main()
